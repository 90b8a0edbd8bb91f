#pragma once
/// @file simulator.hpp
/// The host simulator of the mobile manipulator: a Box2D 2.4.1 top-down world (zero gravity) in which the base is a
/// dynamic body driven by a force-limited velocity controller behind the real base's command shaping, tables and
/// walls are static bodies with contact reporting, and the arm is one of two plants (SimConfig::arm_model):
///  - kinematic (the default): an ideal joint servo that reaches the commanded q* each step within the Panda's
///    velocity and acceleration limits (optional first-order lag); the commanded torques are not used;
///  - dynamic: the torque-driven rigid-body Panda of wbl/sim/arm_dynamics.hpp, driven by the commanded torques
///    (ArmCommand::tau; hold -> the robot's own hold), with friction, torque limits, the mobile base's motion and a
///    payload while the object is grasped (its mass is unknown to the controller).
/// The EE (firmware kinematics) and the target object are tracked in 3-D. Fixed step (1 ms), the simulator owns time
/// (SimClock); same inputs -> bit-identical outputs.
///
/// Per-tick use (what the scenario runner, the CAN gateway emulator and the benchmarks do):
///   sim.base_io().write(cmd_b); sim.arm_io().write(cmd_a);   // any time during the tick
///   sim.step();                                              // advances physics and time by one step
///   sim.base_io().read(state_b); sim.arm_io().read(state_a); sim.target_input().read(obs);
#include <array>
#include <cstdint>
#include <memory>

#include "wbl/hal/interfaces.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/sim/arm_dynamics.hpp"
#include "wbl/sim/base_shaper.hpp"
#include "wbl/sim/observation_queue.hpp"
#include "wbl/sim/sim_clock.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::sim {

/// Which arm plant the simulator runs.
enum class ArmModel : std::uint8_t {
  kKinematic = 0,  ///< ideal position servo (reaches q* within the limits)
  kDynamic = 1,    ///< torque-driven rigid-body chain (wbl/sim/arm_dynamics.hpp)
};

struct SimConfig {
  hal::TimeUs step_us = 1000;              ///< [us] fixed physics/control step
  int velocity_iterations = 8;             ///< Box2D solver iterations (Box2D 2.4 manual)
  int position_iterations = 3;
  // Base
  double base_length = 0.72;               ///< [m] footprint along x_B
  double base_width = 0.58;                ///< [m] footprint along y_B
  double base_mass = 170.0;                ///< [kg]
  double base_max_force = 2000.0;          ///< [N] actuation limit of the velocity controller (clamped impulse)
  double base_max_torque = 300.0;          ///< [N m]
  BaseShaperConfig shaper{};
  BaseVec base_start = BaseVec::Zero();    ///< [m, m, rad] initial base pose in W
  // Arm
  kinematics::MountConfig mount{};
  ArmVec arm_start = ArmVec::Zero();       ///< [rad] initial joints (default: set to panda::kQReady by defaults())
  double arm_lag_s = 0.0;                  ///< [s] first-order lag of the joint servo (0 = reaches q* each step, within limits)
  hal::TimeUs arm_watchdog_us = 100000;    ///< [us] no arm command for this long -> hold
  ArmModel arm_model = ArmModel::kKinematic;
  /// The dynamic arm (arm_model = kDynamic). Its payload (default 0.5 kg at the hand TCP) is carried while the
  /// object is grasped.
  ArmDynamicsConfig arm_dynamics{};
  // Object and gripper
  Vec3 object_start{3.687, 0.423, 0.93};   ///< [m] object reference point in W (pick A, grasp height)
  /// [m] a closing gripper takes the object when the EE is at most this far from the object's reference point
  /// (the Franka Hand's fingers open 80 mm: a few cm of misalignment still grasp)
  double capture_tolerance = 0.03;
  world::ObstacleMap obstacles{};          ///< tables and walls (the skill configuration's map)
  /// [m] the thinnest obstacle side the plant can model: Box2D polygons carry a skin of b2_polygonRadius (10 mm,
  /// box2d/b2_common.h) on every side (Box2D 2.4 manual, "Polygon Shapes"), so a box thinner than two skins has no
  /// inside.
  static constexpr double kMinObstacleSide = 0.02;
  /// kOk, or kInvalidConfig with *field (if given) naming the first field at fault ("obstacles", "base_start", ...).
  [[nodiscard]] Status validate(const char** field = nullptr) const noexcept;
  /// Paper defaults: the paper's lab, arm at the libfranka ready pose, base at the origin.
  [[nodiscard]] static SimConfig defaults() noexcept;
};

/// Contact / clearance bookkeeping between the base and the static obstacles.
struct ContactStats {
  std::uint32_t begin_contacts = 0;   ///< b2ContactListener::BeginContact calls (base vs obstacle)
  std::uint32_t touching_ticks = 0;   ///< ticks with at least one touching contact
  double clearance = 0.0;             ///< [m] current min distance base footprint -> obstacle (true geometry, < 0 = penetration)
  double min_clearance = 1e9;         ///< [m] minimum over the run
  double max_penetration = 0.0;       ///< [m] max(0, -clearance) over the run
  double max_normal_impulse = 0.0;    ///< [N s] largest contact normal impulse in one step
};

/// Target object (the bottle) in 3-D.
struct ObjectState {
  Vec3 position = Vec3::Zero();       ///< [m] reference point, frame W
  std::uint32_t sequence = 0;         ///< increments when the human moves the object
  bool grasped = false;
  bool placed = false;                ///< released by the gripper at least once after a grasp
  double grasp_time = -1.0;           ///< [s] time of the (last) grasp, -1 = none
  Vec3 grasp_ee_velocity = Vec3::Zero();  ///< [m/s] EE velocity at the grasp instant, frame W
  double release_time = -1.0;         ///< [s]
  Vec3 release_position = Vec3::Zero();  ///< [m] W, where the (last) release left it (a person may move it later)
};

/// Arm limit bookkeeping (of the plant: what the arm actually did). The kinematic arm clamps velocity and
/// acceleration; the dynamic arm does not (its limits are the torque limits and the hard position stops), so there
/// velocity_clamps / accel_clamps count the ticks on which some joint was beyond the Panda's limit.
struct ArmLimitStats {
  std::uint32_t position_clamps = 0;  ///< ticks on which a joint was held at its position limit
  std::uint32_t velocity_clamps = 0;
  std::uint32_t accel_clamps = 0;
  double max_position_ratio = 0.0;    ///< max over joints/time of the used fraction of the half range from centre (1 = at limit)
  double max_velocity_ratio = 0.0;    ///< max |dq| / dq_max
  // Torque use: what the dynamic arm applied (after its clamp); the kinematic arm: the commanded torque.
  std::uint32_t ticks = 0;                    ///< steps counted
  std::uint32_t torque_saturated_ticks = 0;   ///< dynamic arm: ticks on which the plant clamped a torque
  ArmVec max_abs_tau = ArmVec::Zero();        ///< [Nm] per joint
  ArmVec sum_sq_tau = ArmVec::Zero();         ///< [Nm^2] per joint, sum over ticks (RMS = sqrt(sum / ticks))
};

class Simulator;

/// hal::BaseIo of the simulator: commands go to the shaper, odometry comes from the Box2D body.
class SimBaseIo final : public hal::BaseIo {
 public:
  explicit SimBaseIo(Simulator& s) noexcept : sim_(s) {}
  Status read(hal::BaseState& out) noexcept override;
  Status write(const hal::BaseCommand& cmd) noexcept override;
 private:
  Simulator& sim_;
};

/// hal::ArmIo of the simulator (kinematic arm).
class SimArmIo final : public hal::ArmIo {
 public:
  explicit SimArmIo(Simulator& s) noexcept : sim_(s) {}
  Status read(hal::ArmState& out) noexcept override;
  Status write(const hal::ArmCommand& cmd) noexcept override;
 private:
  Simulator& sim_;
};

/// hal::TargetInput of the simulator: perception and the person. Each observation the scenario's person makes (the
/// object at t = 0, every move, the place point) is queued and read once, oldest first; the object's `sequence`
/// increments when the person moves it (not when the robot carries it).
class SimTargetInput final : public hal::TargetInput {
 public:
  explicit SimTargetInput(Simulator& s) noexcept : sim_(s) {}
  Status read(hal::TargetObservation& out) noexcept override;
 private:
  Simulator& sim_;
};

class Simulator {
 public:
  Simulator();
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Builds the Box2D world (allocates: call before the loop). Resets time to 0.
  [[nodiscard]] Status configure(const SimConfig& cfg);
  /// Back to the initial state (rebuilds the world so runs are bit-identical).
  [[nodiscard]] Status reset();

  /// One fixed step: shaping -> base velocity law -> Box2D step -> contacts; arm integration; EE/object update;
  /// time advances by step_us.
  void step() noexcept;

  // ---- HAL ----------------------------------------------------------------------------------------------------
  [[nodiscard]] SimClock& clock() noexcept { return clock_; }
  [[nodiscard]] SimBaseIo& base_io() noexcept { return base_io_; }
  [[nodiscard]] SimArmIo& arm_io() noexcept { return arm_io_; }
  [[nodiscard]] SimTargetInput& target_input() noexcept { return target_in_; }

  // ---- Scenario hooks (the person) ----------------------------------------------------------------------------
  /// The person moves the object to p (frame W; taken out of the hand if held), asking the robot to reach or pick
  /// it (by via_time [us], 0 = whenever the skill chooses): one observation is queued.
  void move_object(const Vec3& p, hal::TargetIntent intent = hal::TargetIntent::kDefault,
                   hal::TimeUs via_time = 0) noexcept;
  /// The person asks for the object to be put at p (frame W) [by via_time]: one place observation is queued.
  void request_place(const Vec3& p, hal::TimeUs via_time = 0) noexcept;

  // ---- Ground truth ---------------------------------------------------------------------------------------------
  [[nodiscard]] const SimConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] double time_s() const noexcept { return clock_.now_s(); }
  [[nodiscard]] const BaseVec& base_pose() const noexcept { return base_pose_; }     ///< [m, m, rad] W
  [[nodiscard]] const BaseVec& base_rates() const noexcept { return base_rates_; }   ///< [m/s, m/s, rad/s] W
  [[nodiscard]] const BaseTwist& base_setpoint() const noexcept { return shaper_.output(); }
  [[nodiscard]] const BaseShaperFaults& shaper_faults() const noexcept { return shaper_.faults(); }
  [[nodiscard]] const ArmVec& arm_q() const noexcept { return q_; }
  [[nodiscard]] const ArmVec& arm_dq() const noexcept { return dq_; }
  [[nodiscard]] const Vec3& ee_position() const noexcept { return ee_p_; }   ///< [m] W
  [[nodiscard]] const Vec3& ee_velocity() const noexcept { return ee_v_; }   ///< [m/s] W (finite difference)
  [[nodiscard]] const Mat3& ee_rotation() const noexcept { return ee_r_; }   ///< W
  [[nodiscard]] const ObjectState& object() const noexcept { return obj_; }
  [[nodiscard]] const ContactStats& contacts() const noexcept { return contacts_; }
  [[nodiscard]] const ArmLimitStats& arm_limits() const noexcept { return arm_limits_; }
  /// [m] min over tables of (EE height - table top) while the EE is above the table's footprint (1e9 = never).
  [[nodiscard]] double min_ee_table_height() const noexcept { return min_ee_table_height_; }
  [[nodiscard]] bool arm_holding() const noexcept { return arm_hold_; }
  [[nodiscard]] bool gripper_closed() const noexcept { return gripper_closed_; }
  /// The dynamic arm plant (state meaningful when config().arm_model == kDynamic).
  [[nodiscard]] const ArmDynamics& arm_dynamics() const noexcept { return arm_dyn_; }

 private:
  friend class SimBaseIo;
  friend class SimArmIo;
  friend class SimTargetInput;
  struct Physics;  // Box2D world, bodies, listener (kept out of this header)

  void update_contacts() noexcept;
  static void prime_contact_pool(Physics& ph) noexcept;
  void step_arm(double dt) noexcept;
  void step_arm_dynamic(double dt) noexcept;
  [[nodiscard]] BaseMotion arm_base_motion(double dt) const noexcept;
  void count_torque(const ArmVec& tau) noexcept;
  void update_ee(double dt) noexcept;
  void update_object() noexcept;

  SimConfig cfg_{};
  bool configured_ = false;
  SimClock clock_{};
  SimBaseIo base_io_{*this};
  SimArmIo arm_io_{*this};
  SimTargetInput target_in_{*this};
  BaseShaper shaper_{};
  std::unique_ptr<Physics> phys_;

  BaseVec base_pose_ = BaseVec::Zero();
  BaseVec base_rates_ = BaseVec::Zero();
  BaseVec prev_base_rates_ = BaseVec::Zero();  ///< before the last physics step (the dynamic arm's base motion)
  ArmDynamics arm_dyn_{};
  hal::ArmCommand arm_cmd_{};
  bool have_arm_cmd_ = false;
  hal::TimeUs arm_cmd_us_ = 0;
  bool arm_hold_ = true;
  ArmVec q_ = ArmVec::Zero();
  ArmVec dq_ = ArmVec::Zero();
  Vec3 ee_p_ = Vec3::Zero();
  Vec3 ee_v_ = Vec3::Zero();
  Mat3 ee_r_ = Mat3::Identity();
  bool ee_init_ = false;
  ObjectState obj_{};
  Vec3 grasp_offset_ = Vec3::Zero();
  bool gripper_closed_ = false;
  std::uint32_t place_sequence_ = 0;
  ObservationQueue observations_{};
  ContactStats contacts_{};
  ArmLimitStats arm_limits_{};
  double min_ee_table_height_ = 1e9;
};

}  // namespace wbl::sim
