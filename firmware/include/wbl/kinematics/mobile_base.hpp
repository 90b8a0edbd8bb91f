#pragma once
/// @file mobile_base.hpp
/// Holonomic base (Robotnik SUMMIT-XL STEEL, mecanum) limits used by the controller's box constraints
/// (Robotnik summit_xl_controller, limitCommand: 1.5 m/s, 3 rad/s, 3 m/s^2, 3 rad/s^2).
#include <array>

#include "wbl/config.hpp"

namespace wbl::kinematics::mobile_base {

using BaseArray = std::array<double, kBaseDof>;

/// Velocity limits per axis [m/s, m/s, rad/s] of [dx, dy, dyaw] (world-frame rates).
/// Applied per axis of the world-frame rates: the body-frame norm |(vx, vy)| is then <= 1.5*sqrt(2) m/s; a
/// norm-consistent box is obtained by setting both linear entries to 1.5/sqrt(2) in the controller config.
inline constexpr BaseArray kVelMax{1.5, 1.5, 3.0};
/// Acceleration limits per axis [m/s^2, m/s^2, rad/s^2].
inline constexpr BaseArray kAccMax{3.0, 3.0, 3.0};

/// Footprint [m] (length x, width y) and mass [kg] (for the simulator; not used by the controller).
inline constexpr double kLength = 0.72;
inline constexpr double kWidth = 0.58;
inline constexpr double kMass = 170.0;

}  // namespace wbl::kinematics::mobile_base
