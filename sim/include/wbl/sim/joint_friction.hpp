#pragma once
/// @file joint_friction.hpp
/// Joint friction of the simulated Panda, link side (between the joint torque sensor and the link: it opposes the
/// commanded torque, tau_sensor = M ddq + C dq + g + tau_f).
///
/// Model: the identified friction of Gaz et al. 2019 (IEEE RA-L 4(4):4147-4154, §IV, friction model and the
/// identified phi values as published in marcocognetti/FrankaEmikaPandaDynModel,
/// matlab/dyn_model_panda/get_FrictionTorque.m, matrix `fp` rows 1, 3, 4) plus a linear viscous term:
///   tau_f,j = phi1_j / (1 + exp(-phi2_j (dq_j + phi3_j))) - phi1_j / (1 + exp(-phi2_j phi3_j)) + viscous_j dq_j.
/// The sigmoid is a smoothed Coulomb friction: it tends to phi1 (1 - s0) for dq >> 1/phi2 and to -phi1 s0 for
/// dq << -1/phi2 (s0 = 1 / (1 + exp(-phi2 phi3)), about 0.25-0.3 Nm on joints 1-3), is zero at rest and has the
/// slope phi1 phi2 s0 (1 - s0) (0.7-1.8 Nm s/rad) around dq = 0, which acts as viscous damping at low speed. Gaz et
/// al. identified no separate high-speed viscous term (their model saturates), so `viscous` defaults to 0.
#include "wbl/types.hpp"

namespace wbl::sim {

struct JointFriction {
  ArmVec phi1 = ArmVec::Zero();     ///< [Nm] sigmoid amplitude
  ArmVec phi2 = ArmVec::Zero();     ///< [s/rad] sigmoid steepness
  ArmVec phi3 = ArmVec::Zero();     ///< [rad/s] sigmoid offset
  ArmVec viscous = ArmVec::Zero();  ///< [Nm s/rad]

  /// Gaz et al. 2019 identified values, no extra viscous term.
  [[nodiscard]] static JointFriction gaz2019() noexcept;
  /// No friction (energy tests).
  [[nodiscard]] static JointFriction none() noexcept { return JointFriction{}; }
  /// All finite, phi1, phi2 and viscous >= 0.
  [[nodiscard]] bool valid() const noexcept;
};

/// The constant term phi1 / (1 + exp(-phi2 phi3)) per joint [Nm] (precomputed by callers that evaluate often).
[[nodiscard]] ArmVec friction_at_rest(const JointFriction& friction) noexcept;

/// tau_f(dq) [Nm] as above, with the constant term from friction_at_rest().
void friction_torque(const JointFriction& friction, const ArmVec& at_rest, const ArmVec& dq, ArmVec& tau_f) noexcept;

/// Same, computing the constant term.
void friction_torque(const JointFriction& friction, const ArmVec& dq, ArmVec& tau_f) noexcept;

}  // namespace wbl::sim
