#pragma once
/// @file level2_target.hpp
/// The velocity target of one level-2 coordinate (a base pose coordinate or an arm joint) from its position error
/// e = goal - q* (paper §2.3, eq. 7).
///
/// Eq. 7, divided by dt, asks every control period for e / dt: the velocity that covers the whole remaining error in
/// one period. Under the acceleration box that is a bang-bang command: the coordinate arrives at speed and
/// overshoots. With the EE held by level 1 the base and the arm share the EE's nullspace, so they keep trading places
/// around the level-2 compromise instead of settling (a limit cycle in base yaw; see the controller's file comment).
///
/// The brake-aware target asks for a first-order approach with gain K, capped by the fastest speed from which the
/// coordinate can still stop at its goal within its acceleration limit:
///     v = v_goal + sign(e) min(K |e|, brake_speed(|e|, decel, dt)),
/// v_goal being the goal's own rate (the base reference's; 0 for the arm posture). With K << 1/dt the approach is
/// linear wherever K^2 |e| <= decel (|e| <= 2 decel / K^2 on the braking curve), and a target that is the same
/// linear gain on every coordinate keeps the rest point of eq. 7 (the minimiser of eq. 6 on the EE's nullspace)
/// while the nullspace error decays as exp(-K t) without overshoot.
#include "wbl/types.hpp"

namespace wbl::control {

/// sign(e) min(gain |e|, brake_speed(|e|, decel, dt)): the brake-aware part of the target, without v_goal.
/// gain [1/s] > 0, decel [rad/s^2 | m/s^2] > 0 (the deceleration toward the goal), dt [s] > 0. 0 for e = 0.
[[nodiscard]] double brake_aware_rate(double error, double gain, double decel, double dt) noexcept;

}  // namespace wbl::control
