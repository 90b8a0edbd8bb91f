#pragma once
/// @file whole_body.hpp
/// Forward kinematics and the geometric Jacobian of the mobile manipulator: a holonomic base (x, y, yaw in W) that
/// carries a Franka Panda whose link0 frame R sits at (mount.x, mount.y, mount.z) in the base frame B, axes parallel
/// to B. Joint vector q = [x, y, yaw, q1..q7] (config.hpp).
///
/// Jacobian convention (KDL's): rows 0-2 linear velocity of the reference point, rows 3-5 angular velocity, both
/// expressed in W; reference point = the chosen tip (EE = Franka Hand TCP by default). Base columns are the
/// partial derivatives w.r.t. the world-frame base coordinates: d/dx, d/dy, and d/dyaw = rotation about the world
/// z axis through the base origin.
#include <array>
#include <cstdint>

#include <Eigen/Geometry>

#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::kinematics {

using ArmJacobian = Eigen::Matrix<double, kTaskDim, kArmDof>;  ///< 6x7, frame R, tip reference point

/// A rigid transform: x_parent = rotation * x_child + position.
struct Pose {
  Mat3 rotation = Mat3::Identity();
  Vec3 position = Vec3::Zero();  ///< [m]
};

/// Which point of the arm the pose/Jacobian refers to.
enum class Tip : std::uint8_t {
  kFlange = 0,   ///< link8 (flange), Franka FCI docs
  kHandTcp = 1,  ///< Franka Hand TCP: the project EE (Franka FCI docs, Franka Hand)
};

/// Arm mounting on the base: position of R in B [m]; R's axes are parallel to B's.
struct MountConfig {
  double x = 0.3875;  ///< [m] paper §3.2.1
  double y = 0.0;     ///< [m]
  double z = 0.508;   ///< [m] an estimate of the MOCA mount; a configuration value
};

/// Finite and within +-5 m; otherwise kInvalidConfig.
[[nodiscard]] Status validate(const MountConfig& mount) noexcept;

/// Number of frames returned by arm_frames(): link1..link7, flange, hand TCP.
inline constexpr int kArmFrameCount = kArmDof + 2;
using ArmFrames = std::array<Pose, kArmFrameCount>;

/// Poses of link1..link7 (MDH frames i; joint i rotates about frame i's z axis), flange, hand TCP, all in R.
void arm_frames(const ArmVec& q_arm, ArmFrames& frames) noexcept;

/// Tip pose in R.
void arm_pose(const ArmVec& q_arm, Tip tip, Pose& tip_in_r) noexcept;

/// Tip pose in R and the 6x7 geometric Jacobian (frame R, tip reference point).
void arm_pose_jacobian(const ArmVec& q_arm, Tip tip, Pose& tip_in_r, ArmJacobian& jac_r) noexcept;

/// Pose of R (arm base) in W for base pose (x, y, yaw).
void arm_base_pose(const MountConfig& mount, const BaseVec& q_base, Pose& r_in_w) noexcept;

/// Tip pose in W.
void pose(const MountConfig& mount, const JointVec& q, Tip tip, Pose& tip_in_w) noexcept;

/// Tip pose in W and the 6x10 whole-body geometric Jacobian (frame W, tip reference point).
void pose_jacobian(const MountConfig& mount, const JointVec& q, Tip tip, Pose& tip_in_w,
                   WholeBodyJacobian& jac_w) noexcept;

/// Same, and also returns the arm frames in R (as arm_frames()) so that callers needing both (e.g. gravity
/// compensation at the same q) evaluate the chain once.
void pose_jacobian(const MountConfig& mount, const JointVec& q, Tip tip, Pose& tip_in_w, WholeBodyJacobian& jac_w,
                   ArmFrames& arm_frames_r) noexcept;

/// Base twist conversions. World-frame rates [dx, dy, dyaw] <-> body-frame twist [vx, vy, wz] (frame B) at `yaw`.
[[nodiscard]] BaseVec base_rates_from_twist(double yaw, const BaseVec& twist_b) noexcept;
[[nodiscard]] BaseVec base_twist_from_rates(double yaw, const BaseVec& rates_w) noexcept;

}  // namespace wbl::kinematics
