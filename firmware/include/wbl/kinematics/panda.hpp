#pragma once
/// @file panda.hpp
/// Franka Emika Panda (FER) kinematic data and joint-space limits as constexpr tables
/// (sources: Franka FCI docs "Robot and interface specifications",
/// frankaemika/franka_description). Panda values, not FR3 (they differ; Franka FCI docs).
#include <array>

#include "wbl/config.hpp"

namespace wbl::kinematics::panda {

/// One modified-DH (Craig) row: T_{i-1,i} = RotX(alpha) * TransX(a) * RotZ(theta_i) * TransZ(d).
/// alpha is one of {0, +-pi/2} for the Panda, so cos/sin are stored exactly (no 6e-17 residue from cos(pi/2)).
struct MdhRow {
  double a;          ///< [m]
  double d;          ///< [m]
  double cos_alpha;  ///< cos(alpha_{i-1}) (exact)
  double sin_alpha;  ///< sin(alpha_{i-1}) (exact)
  double alpha;      ///< [rad] (for oracles that want the angle)
};

inline constexpr double kPi = 3.14159265358979323846;

/// Rows for joints 1..7 (Franka FCI docs).
inline constexpr std::array<MdhRow, kArmDof> kMdh{{
    {0.0, 0.333, 1.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, -1.0, -kPi / 2},
    {0.0, 0.316, 0.0, 1.0, kPi / 2},
    {0.0825, 0.0, 0.0, 1.0, kPi / 2},
    {-0.0825, 0.384, 0.0, -1.0, -kPi / 2},
    {0.0, 0.0, 0.0, 1.0, kPi / 2},
    {0.088, 0.0, 0.0, 1.0, kPi / 2},
}};

/// Flange (link8) = frame 7 * TransZ(kFlangeD) (Franka FCI docs, last row: a = 0, alpha = 0, theta = 0).
inline constexpr double kFlangeD = 0.107;  ///< [m]

/// Franka Hand TCP = flange * RotZ(kHandYaw) * TransZ(kHandTcpZ) (franka_description franka_hand_arguments.xacro:
/// rpy_ee = (0, 0, -pi/4), tcp_xyz = (0, 0, 0.1034)). This is the project's EE.
inline constexpr double kHandYaw = -kPi / 4;  ///< [rad]
inline constexpr double kHandTcpZ = 0.1034;   ///< [m]

using ArmArray = std::array<double, kArmDof>;

/// Joint position limits [rad] (FD "Limits for Panda").
inline constexpr ArmArray kQMin{-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
inline constexpr ArmArray kQMax{2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
/// Joint velocity limits [rad/s] (symmetric).
inline constexpr ArmArray kDqMax{2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100};
/// Joint acceleration limits [rad/s^2] (symmetric).
inline constexpr ArmArray kDdqMax{15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
/// Joint jerk limits [rad/s^3] (symmetric).
inline constexpr ArmArray kDddqMax{7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0};
/// Joint torque limits [Nm] (symmetric).
inline constexpr ArmArray kTauMax{87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0};
/// Torque rate limit [Nm/s] (all joints).
inline constexpr double kDtauMax = 1000.0;
/// Cartesian EE translation speed limit [m/s] (FCI "Limits for Panda": p_dot max 1.7 m/s).
inline constexpr double kCartesianSpeedMax = 1.7;

/// libfranka "ready" pose, the project's q_a,init (libfranka examples).
inline constexpr ArmArray kQReady{0.0, -kPi / 4, 0.0, -3 * kPi / 4, 0.0, kPi / 2, kPi / 4};

}  // namespace wbl::kinematics::panda
