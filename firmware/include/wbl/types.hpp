#pragma once
/// @file types.hpp
/// Fixed-size Eigen aliases built from config.hpp. Firmware uses only these (or other fixed-size types).
#include <Eigen/Core>

#include "wbl/config.hpp"

namespace wbl {

using Vec3 = Eigen::Matrix<double, 3, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix<double, 3, 3>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

using JointVec = Eigen::Matrix<double, kDof, 1>;                  ///< whole body [x, y, yaw, q1..q7]
using ArmVec = Eigen::Matrix<double, kArmDof, 1>;                 ///< [rad], [rad/s] or [Nm], per use
using BaseVec = Eigen::Matrix<double, kBaseDof, 1>;               ///< [x m, y m, yaw rad] (world frame) or its rates
using TaskVec = Eigen::Matrix<double, kTaskDim, 1>;               ///< [linear(3); angular(3)]
using WholeBodyJacobian = Eigen::Matrix<double, kTaskDim, kDof>;  ///< 6x10, world frame, EE reference point

using TkmpOutput = Eigen::Matrix<double, kTkmpOutputDim, 1>;  ///< [p(3) m, v(3) m/s, base x m, y m, yaw rad]
using TkmpCov = Eigen::Matrix<double, kTkmpOutputDim, kTkmpOutputDim>;
using MkmpInput = Eigen::Matrix<double, kMkmpInputDim, 1>;    ///< EE position [m], world frame
using MkmpOutput = Eigen::Matrix<double, kMkmpOutputDim, 1>;  ///< base pose [x m, y m, yaw rad], world frame

/// Index layout of the T-KMP output vector.
namespace tkmp_index {
inline constexpr int kPos = 0;   ///< EE position x, y, z [m]
inline constexpr int kVel = 3;   ///< EE velocity [m/s]
inline constexpr int kBase = 6;  ///< base x [m], y [m], yaw [rad]
}  // namespace tkmp_index

}  // namespace wbl
