#pragma once
/// @file joint_box.hpp
/// The merged per-joint box of the HQP (paper §2.3): velocity, acceleration (relative to the previous dq*) and, for
/// the arm, position over one step. When the limits contradict each other the box is resolved by priority —
/// acceleration (what the drive can physically do this tick) > velocity > position — to the single nearest feasible
/// value of the higher-priority set, and the conflict is reported.
#include "wbl/types.hpp"

namespace wbl::control {

/// One joint's limits for the next step.
struct JointBoxInput {
  double dq_prev;             ///< dq* of the previous tick
  double dq_min, dq_max;      ///< velocity limits
  double ddq_min, ddq_max;    ///< acceleration limits (ddq_min < 0 < ddq_max)
  bool has_position = false;  ///< arm joints: position limits apply
  double q_star = 0.0;        ///< integrated position q*
  double q_min = 0.0, q_max = 0.0;
  bool brake_aware = true;  ///< also keep dq dt + dq^2 / (2 ddq) within the distance to the limit
};

struct JointBox {
  double lo;
  double hi;
  bool conflict;  ///< some limit could not be met; [lo, hi] collapsed to the nearest feasible value
};

/// Computes the box for one joint over one step of length dt.
[[nodiscard]] JointBox joint_box(const JointBoxInput& in, double dt) noexcept;

/// Fastest speed toward a point at distance d [rad | m] from which the joint, after this step of length dt [s], can
/// still stop at the point decelerating at `decel` > 0 [rad/s^2 | m/s^2]: the largest v with v dt + v^2 / (2 decel)
/// <= d, i.e. -decel dt + sqrt(decel^2 dt^2 + 2 decel d). About d / dt for d << decel dt^2 and sqrt(2 decel d) for
/// d >> decel dt^2. For d <= 0 (at or past the point): d / dt (the one-step value, moving back).
[[nodiscard]] double brake_speed(double d, double decel, double dt) noexcept;

}  // namespace wbl::control
