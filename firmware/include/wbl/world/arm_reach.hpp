#pragma once
/// @file arm_reach.hpp
/// Where the Panda's hand TCP can be put, with the project's fixed down-pointing hand, from a given base pose: a
/// shell around the shoulder that a geometric test can check in a few flops.
///
/// Geometry (Panda modified-DH table, kinematics/panda.hpp). The shoulder S is the joint 1/2 axes' crossing,
/// 0.333 m above the arm base R. The wrist centre C (joint 5/6 axes' crossing, link5's origin) is at most
///     kWristReachBound = |(0.316, 0.0825)| + |(0.384, 0.0825)| = 0.71935 m
/// from S (upper arm S -> elbow plus forearm elbow -> C, stretched at the elbow-flip angle q4 = -0.467 rad).
/// Link7's origin L lies 0.088 m from C perpendicular to the hand axis, and the TCP 0.107 + 0.1034 = 0.2104 m from
/// L along it. With the hand axis fixed (pointing down, the controller's ee_rotation), L is fixed by the target
/// and C lies on the horizontal circle of radius 0.088 m around L; the joint-7 angle picks the point, and the best
/// one is on the shoulder's side. The reach test is therefore on
///     wrist distance  r = |S - C|,  C = L - 0.088 m * (unit horizontal vector from S to L),
/// with r <= 0.71935 m a bound no configuration exceeds. (Check against the datasheet's 855 mm reach: the flange is
/// at most 0.71935 + |(0.088, 0.107)| = 0.8579 m from S, with both wrist offsets pointing outward.)
///
/// The shell accepted here (defaults) is an inner approximation of the reachable set, so that an accepted target is
/// reached with every joint inside its limits at the fixed hand orientation (shown by an IK test over seeded random
/// accepted pairs): r <= 0.70 m (2 cm below the bound: joint-limit corners of the workspace and the joint-7 range,
/// which can keep C up to 0.25 rad off the shoulder's side), r >= 0.20 m, L at most 0.40 m below the shoulder (the
/// reachable set thins out below about 0.5 m with the hand pointing down), L at least 0.25 m from the shoulder's
/// vertical axis (the hand would sweep the arm's own base), and the target's bearing in R within +-90 deg.
#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::world {

/// [m] shoulder height above the arm base R (joint 1 offset d1).
inline constexpr double kShoulderHeight = kinematics::panda::kMdh[0].d;
/// [m] link7's origin from the wrist centre, perpendicular to the hand axis (joint 7 offset a7).
inline constexpr double kWristOffset = kinematics::panda::kMdh[6].a;
/// [m] hand TCP to link7's origin along the hand axis (flange offset + Franka Hand TCP offset).
inline constexpr double kHandLength = kinematics::panda::kFlangeD + kinematics::panda::kHandTcpZ;
/// [m] greatest shoulder to wrist-centre distance of any Panda configuration (see the file comment).
inline constexpr double kWristReachBound = 0.7193542034041307;
/// [m] and [rad]: slack of every shell and clearance comparison, so that a pose on a boundary (base placement
/// returns such poses) tests as inside despite rounding.
inline constexpr double kGeometryTolerance = 1e-9;

/// The accepted reach shell. Validated once (validate()).
struct ArmReach {
  double wrist_max = 0.70;           ///< [m] r <= wrist_max, in (wrist_min, kWristReachBound]
  double wrist_min = 0.20;           ///< [m] r >= wrist_min, > 0
  double horizontal_min = 0.25;      ///< [m] L from the shoulder's vertical axis, >= kWristOffset
  double drop_max = 0.40;            ///< [m] L at most this far below the shoulder, in [0, kWristReachBound]
  double cone = 1.5707963267948966;  ///< [rad] |bearing of the target in R| <= cone, in (0, pi]
};

/// kInvalidConfig unless all finite and within the ranges above.
[[nodiscard]] Status validate(const ArmReach& reach) noexcept;

/// Why a target is outside the shell from a given base pose.
enum class ReachVerdict : std::uint8_t {
  kInside = 0,
  kTooFar,      ///< r > wrist_max
  kTooNear,     ///< r < wrist_min, or L closer than horizontal_min to the shoulder's vertical axis
  kTooLow,      ///< L more than drop_max below the shoulder
  kNotInFront,  ///< bearing outside the cone
};

/// The reach quantities of one (base pose, target) pair, all in W unless stated.
struct ReachGeometry {
  Vec3 shoulder = Vec3::Zero();  ///< [m] S
  Vec3 link7 = Vec3::Zero();     ///< [m] L, link7's origin for the target at the fixed hand orientation
  double rise = 0.0;             ///< [m] L_z - S_z (independent of the base pose)
  double horizontal = 0.0;       ///< [m] horizontal |L - S|
  double wrist_distance = 0.0;   ///< [m] r = |S - C| (see the file comment)
  double bearing = 0.0;          ///< [rad] direction of L from S in R, in [-pi, pi] (0 = straight ahead)
};

/// @param hand_axis unit z axis of the hand TCP in W (pointing down for the project's ee_rotation)
[[nodiscard]] ReachGeometry reach_geometry(const kinematics::MountConfig& mount, const BaseVec& base_pose,
                                           const Vec3& target, const Vec3& hand_axis) noexcept;

/// The shell test of validate()d `reach` on `geometry`, each bound relaxed by kGeometryTolerance. kTooLow is
/// reported first (it does not depend on the base pose), then kTooFar, kTooNear, kNotInFront.
[[nodiscard]] ReachVerdict reach_verdict(const ArmReach& reach, const ReachGeometry& geometry) noexcept;

[[nodiscard]] constexpr const char* to_string(ReachVerdict v) noexcept {
  switch (v) {
    case ReachVerdict::kInside: return "inside the reach shell";
    case ReachVerdict::kTooFar: return "out of reach";
    case ReachVerdict::kTooNear: return "too close to the shoulder";
    case ReachVerdict::kTooLow: return "too far below the shoulder";
    case ReachVerdict::kNotInFront: return "not in front of the arm";
  }
  return "unknown";
}

}  // namespace wbl::world
