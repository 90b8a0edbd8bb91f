#include "wbl/world/arm_reach.hpp"

#include <cmath>

namespace wbl::world {
namespace {

constexpr double kPi = kinematics::panda::kPi;

[[nodiscard]] bool in_range(double v, double lo, double hi) noexcept { return std::isfinite(v) && v >= lo && v <= hi; }

[[nodiscard]] double wrap(double a) noexcept { return std::remainder(a, 2.0 * kPi); }

}  // namespace

Status validate(const ArmReach& r) noexcept {
  if (!in_range(r.wrist_min, 1e-3, kWristReachBound)) return Status::kInvalidConfig;
  if (!in_range(r.wrist_max, r.wrist_min, kWristReachBound) || !(r.wrist_max > r.wrist_min)) {
    return Status::kInvalidConfig;
  }
  if (!in_range(r.horizontal_min, kWristOffset, 2.0)) return Status::kInvalidConfig;
  if (!in_range(r.drop_max, 0.0, kWristReachBound)) return Status::kInvalidConfig;
  if (!in_range(r.cone, 1e-3, kPi)) return Status::kInvalidConfig;
  return Status::kOk;
}

ReachGeometry reach_geometry(const kinematics::MountConfig& mount, const BaseVec& base_pose, const Vec3& target,
                             const Vec3& hand_axis) noexcept {
  ReachGeometry g{};
  const double yaw = base_pose.coeff(2);
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  g.shoulder << base_pose.coeff(0) + c * mount.x - s * mount.y, base_pose.coeff(1) + s * mount.x + c * mount.y,
      mount.z + kShoulderHeight;
  g.link7 = target - kHandLength * hand_axis;
  const double hx = g.link7.coeff(0) - g.shoulder.coeff(0);
  const double hy = g.link7.coeff(1) - g.shoulder.coeff(1);
  g.rise = g.link7.coeff(2) - g.shoulder.coeff(2);
  g.horizontal = std::hypot(hx, hy);
  // The wrist centre sits kWristOffset before L on the shoulder's side, at L's height (hand axis vertical).
  g.wrist_distance = std::hypot(g.horizontal - kWristOffset, g.rise);
  g.bearing = wrap(std::atan2(hy, hx) - yaw);
  return g;
}

ReachVerdict reach_verdict(const ArmReach& reach, const ReachGeometry& g) noexcept {
  constexpr double kTol = kGeometryTolerance;
  if (g.rise < -reach.drop_max - kTol) return ReachVerdict::kTooLow;
  if (g.wrist_distance > reach.wrist_max + kTol) return ReachVerdict::kTooFar;
  if (g.wrist_distance < reach.wrist_min - kTol || g.horizontal < reach.horizontal_min - kTol) {
    return ReachVerdict::kTooNear;
  }
  if (std::fabs(g.bearing) > reach.cone + kTol) return ReachVerdict::kNotInFront;
  return ReachVerdict::kInside;
}

}  // namespace wbl::world
