#pragma once
/// @file arm_dynamics.hpp
/// The torque-driven Panda: the simulated arm as a rigid-body chain (Gaz et al. 2019 links, Franka Hand, an optional
/// payload) driven by the commanded link-side joint torques, with joint friction, the Panda torque limits, hard joint
/// position stops and the robot's own hold. Forward dynamics by the articulated-body algorithm
/// (wbl/sim/rigid_body_chain.hpp), integrated by semi-implicit Euler (dq += ddq h, then q += dq h) on `substeps`
/// sub-steps per period. The commanded torque is held over the period (zero-order hold, as a 1 kHz torque
/// interface); friction, the hold law and the base motion are evaluated on every sub-step.
///
/// Fixed-size state, no heap after configure(), a fixed number of operations per step.
#include <cstdint>

#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/sim/joint_friction.hpp"
#include "wbl/sim/panda_inertial.hpp"
#include "wbl/sim/rigid_body_chain.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::sim {

struct ArmDynamicsConfig {
  dynamics::BodyMass hand = dynamics::GravityModel::hand_load();  ///< the firmware's hand load (flange frame)
  Payload payload{};                    ///< carried while attached (set_payload_attached), unknown to the controller
  JointFriction friction = JointFriction::gaz2019();
  ArmVec tau_max = default_tau_max();   ///< [Nm] |applied torque| clamp (Panda limits), > 0
  /// Hold law (ArmCommand::hold, watchdog, no command yet): tau = hold_kp (q_hold - q) - hold_kd dq + g(q), with the
  /// plant's own gravity g (payload included); q_hold latched when the hold starts. Defaults: the joint impedance
  /// gains of libfranka's examples/joint_impedance_control.cpp (k_gains, d_gains).
  ArmVec hold_kp = default_hold_kp();   ///< [Nm/rad] >= 0
  ArmVec hold_kd = default_hold_kd();   ///< [Nm s/rad] >= 0
  double gravity = 9.81;                ///< [m/s^2] along -z of the arm base frame R (the base is planar), >= 0
  /// Integration sub-steps per step(), [1, 64]. 2 (0.5 ms at the 1 ms simulator step) keeps the hold law (joint 7:
  /// hold_kd h / I_7 = 15 * 0.5e-3 / 0.0065 = 1.15 < 2) and the friction slope stable under explicit evaluation.
  int substeps = 2;
  /// Hard stops at the Panda joint limits: a plastic impact removes the velocity into the stop (a real Panda would
  /// stop with a reflex before; the stop keeps the simulation physical if a controller drives a joint there).
  bool position_limits = true;
  bool base_coupling = true;            ///< the mobile base's motion (BaseMotion) acts on the arm

  [[nodiscard]] Status validate() const noexcept;
  [[nodiscard]] static ArmVec default_tau_max() noexcept;
  [[nodiscard]] static ArmVec default_hold_kp() noexcept;
  [[nodiscard]] static ArmVec default_hold_kd() noexcept;
};

/// What the plant did during the last step().
struct ArmDynamicsEvents {
  bool torque_saturated = false;  ///< some |tau| was clamped to tau_max on some sub-step
  bool position_stop = false;     ///< some joint was at a hard stop
};

/// Motion of the arm base frame R, mounted at `mount` on the planar base, in R's coordinates, for the base pose
/// (x, y, yaw in W), its world-frame rates and their time derivatives.
[[nodiscard]] BaseMotion arm_base_motion(const kinematics::MountConfig& mount, const BaseVec& pose,
                                         const BaseVec& rates, const BaseVec& accelerations) noexcept;

class ArmDynamics {
 public:
  /// Validates and stores `cfg`, builds both chain models (with and without payload). kInvalidConfig: unchanged.
  [[nodiscard]] Status configure(const ArmDynamicsConfig& cfg) noexcept;
  /// State := (q, dq), payload detached, hold target := q. kInvalidArgument if non-finite (unchanged).
  [[nodiscard]] Status reset(const ArmVec& q, const ArmVec& dq) noexcept;

  /// Attach / detach the payload (the gripper closes on / releases the object). The joint velocities are kept.
  void set_payload_attached(bool attached) noexcept;

  /// Advances by dt [s]: applies `tau` [Nm] (ignored when `hold`), `base` = motion of the arm base frame R during
  /// the step (in R coordinates; used when base_coupling).
  void step(const ArmVec& tau, bool hold, const BaseMotion& base, double dt) noexcept;

  [[nodiscard]] const ArmVec& q() const noexcept { return q_; }
  [[nodiscard]] const ArmVec& dq() const noexcept { return dq_; }
  [[nodiscard]] const ArmVec& ddq() const noexcept { return ddq_; }          ///< [rad/s^2] last sub-step
  [[nodiscard]] const ArmVec& applied_tau() const noexcept { return tau_applied_; }  ///< [Nm] last sub-step, clamped
  [[nodiscard]] const ArmVec& friction_tau() const noexcept { return tau_friction_; }  ///< [Nm] last sub-step
  [[nodiscard]] const ArmDynamicsEvents& events() const noexcept { return events_; }
  [[nodiscard]] bool payload_attached() const noexcept { return payload_attached_; }
  [[nodiscard]] const ArmDynamicsConfig& config() const noexcept { return cfg_; }
  /// The chain currently simulated (with the payload if attached).
  [[nodiscard]] const ChainModel& model() const noexcept { return payload_attached_ ? with_payload_ : without_payload_; }
  /// Kinetic + potential energy [J] of the current state (fixed base; potential zero at R's origin).
  [[nodiscard]] double energy() noexcept;

 private:
  void stop_at_limits(const ChainModel& m) noexcept;

  ArmDynamicsConfig cfg_{};
  bool configured_ = false;
  ChainModel without_payload_{};
  ChainModel with_payload_{};
  bool payload_attached_ = false;
  ChainWorkspace ws_{};
  ArmVec q_ = ArmVec::Zero();
  ArmVec dq_ = ArmVec::Zero();
  ArmVec ddq_ = ArmVec::Zero();
  ArmVec q_hold_ = ArmVec::Zero();
  bool holding_ = false;
  ArmVec tau_applied_ = ArmVec::Zero();
  ArmVec tau_friction_ = ArmVec::Zero();
  ArmVec friction_at_rest_ = ArmVec::Zero();
  ArmVec q_min_ = ArmVec::Zero();
  ArmVec q_max_ = ArmVec::Zero();
  ArmDynamicsEvents events_{};
};

}  // namespace wbl::sim
