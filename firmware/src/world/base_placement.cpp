#include "wbl/world/base_placement.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/world/distance.hpp"

namespace wbl::world {
namespace {

constexpr double kPi = kinematics::panda::kPi;
/// [rad] the hand axis may be this far from straight down (the reach annulus then moves by < 0.3 mm).
constexpr double kHandAxisTolerance = 1e-3;
/// Candidates inside place() get half the tolerance feasible() allows, so rounding differences between the two
/// computations (Minkowski polygon there, rectangle pair here) never turn an answer into a refusal.
constexpr double kSearchSlack = 0.5 * kGeometryTolerance;

[[nodiscard]] bool in_range(double v, double lo, double hi) noexcept { return std::isfinite(v) && v >= lo && v <= hi; }

[[nodiscard]] Vec2 horizontal(const Vec3& v) noexcept { return Vec2(v.coeff(0), v.coeff(1)); }

/// Distance from point q to a footprint of half sides (a, b) at `pose` (negative inside).
[[nodiscard]] double point_to_footprint(const Vec2& q, const BaseVec& pose, double a, double b) noexcept {
  const double c = std::cos(pose.coeff(2));
  const double s = std::sin(pose.coeff(2));
  const Vec2 d = q - Vec2(pose.coeff(0), pose.coeff(1));
  const double u = c * d.coeff(0) + s * d.coeff(1);
  const double v = -s * d.coeff(0) + c * d.coeff(1);
  const double du = std::fabs(u) - a;
  const double dv = std::fabs(v) - b;
  if (du <= 0.0 && dv <= 0.0) return std::max(du, dv);
  return std::hypot(std::max(du, 0.0), std::max(dv, 0.0));
}

/// Lower bound of the distance from q to box (+) disc(radius): cheap cull before building a Minkowski polygon.
[[nodiscard]] double box_disc_lower_bound(const Obstacle& o, double radius, const Vec2& q) noexcept {
  const double dx = std::max({o.x_min - q.coeff(0), 0.0, q.coeff(0) - o.x_max});
  const double dy = std::max({o.y_min - q.coeff(1), 0.0, q.coeff(1) - o.y_max});
  return std::hypot(dx, dy) - radius;
}

}  // namespace

Mat3 BasePlacementConfig::ready_hand_rotation() noexcept {
  kinematics::Pose tcp;
  kinematics::arm_pose(Eigen::Map<const ArmVec>(kinematics::panda::kQReady.data()), kinematics::Tip::kHandTcp, tcp);
  return tcp.rotation;  // base yaw 0: R's axes are W's
}

Status BasePlacement::configure(const BasePlacementConfig& c) noexcept {
  if (!ok(validate(c.footprint)) || !ok(kinematics::validate(c.mount)) || !ok(validate(c.reach))) {
    return Status::kInvalidConfig;
  }
  if (!c.hand_rotation.allFinite()) return Status::kInvalidConfig;
  if (!((c.hand_rotation.transpose() * c.hand_rotation - Mat3::Identity()).cwiseAbs().maxCoeff() <= 1e-9) ||
      !(c.hand_rotation.determinant() > 0.0)) {
    return Status::kInvalidConfig;
  }
  if (!(-c.hand_rotation.coeff(2, 2) >= std::cos(kHandAxisTolerance))) return Status::kInvalidConfig;
  if (!in_range(c.clearance, 0.0, 2.0) || !in_range(c.target_clearance, 0.0, 1.0) ||
      !in_range(c.self_clearance, 0.0, 1.0)) {
    return Status::kInvalidConfig;
  }
  if (!in_range(c.yaw_weight, 1e-9, 100.0) || !in_range(c.yaw_step, 1e-4, kPi / 4)) return Status::kInvalidConfig;
  if (c.max_yaw_steps < 1 || c.max_yaw_steps > 100000 || c.refine_steps < 0 || c.refine_steps > 40) {
    return Status::kInvalidConfig;
  }
  config_ = c;
  configured_ = true;
  cone_cos_ = std::cos(c.reach.cone);
  cone_sin_ = std::sin(c.reach.cone);
  // With a cone of at most 90 deg every reachable link7 is at least mount.x ahead of the base origin; if that
  // clears the footprint's front by self_clearance (plus the hand-axis tilt), the own-footprint rule never binds.
  const double tilt = kHandLength * std::sin(kHandAxisTolerance);
  self_constraint_ = !(c.reach.cone <= 0.5 * kPi && c.mount.x - tilt >= 0.5 * c.footprint.length + c.self_clearance);
  return Status::kOk;
}

PlacementReason BasePlacement::target_reason(const Vec3& t, const ObstacleMap& map, int& obstacle) const noexcept {
  const double m = config_.target_clearance;
  obstacle = -1;
  for (int i = 0; i < map.count; ++i) {
    const Obstacle& o = map.boxes[to_index(i)];
    const bool over =
        t.coeff(0) > o.x_min - m && t.coeff(0) < o.x_max + m && t.coeff(1) > o.y_min - m && t.coeff(1) < o.y_max + m;
    if (over && t.coeff(2) < o.top_z + m) {
      obstacle = i;
      return o.kind == ObstacleKind::kTable ? PlacementReason::kTargetBelowTableTop
                                            : PlacementReason::kTargetInObstacle;
    }
  }
  // The shell in terms of link7's horizontal distance rho from the shoulder axis at this rise:
  // wrist distance^2 = (rho - kWristOffset)^2 + rise^2, so rho in [rho_lo, rho_hi].
  const ArmReach& reach = config_.reach;
  const Vec3 link7 = t - kHandLength * config_.hand_rotation.col(2);
  const double rise = link7.coeff(2) - (config_.mount.z + kShoulderHeight);
  const PlacementReason out_of_shell = rise > 0.0 ? PlacementReason::kTargetTooHigh : PlacementReason::kTargetTooLow;
  if (rise < -reach.drop_max || rise * rise >= reach.wrist_max * reach.wrist_max) return out_of_shell;
  const double rho_hi = kWristOffset + std::sqrt(reach.wrist_max * reach.wrist_max - rise * rise);
  const double rho_lo = std::max(
      reach.horizontal_min, kWristOffset + std::sqrt(std::max(0.0, reach.wrist_min * reach.wrist_min - rise * rise)));
  if (rho_lo > rho_hi) return out_of_shell;
  return PlacementReason::kNone;
}

Status BasePlacement::feasible(const BaseVec& pose, const Vec3& target, const ObstacleMap& map,
                               PlacementResult& result) const noexcept {
  if (!configured_) return Status::kNotInitialized;
  if (!pose.allFinite() || !target.allFinite() || !ok(validate(map))) return Status::kInvalidArgument;
  PlacementResult r{};
  r.pose = pose;
  r.reach = reach_geometry(config_.mount, pose, target, config_.hand_rotation.col(2));
  r.clearance = 1e300;
  for (int i = 0; i < map.count; ++i) {
    const double d = footprint_distance(config_.footprint, pose, map.boxes[to_index(i)]).distance;
    if (d < r.clearance) {
      r.clearance = d;
      r.obstacle = i;
    }
  }
  const int nearest = r.obstacle;
  r.obstacle = -1;
  r.reason = target_reason(target, map, r.obstacle);
  if (r.reason == PlacementReason::kNone) {
    const ReachVerdict v = reach_verdict(config_.reach, r.reach);
    if (v == ReachVerdict::kTooLow) {
      r.reason = PlacementReason::kTargetTooLow;
    } else if (v == ReachVerdict::kTooFar) {
      r.reason = PlacementReason::kOutOfReach;
    } else if (v == ReachVerdict::kTooNear) {
      r.reason = PlacementReason::kTooNear;
    } else if (v == ReachVerdict::kNotInFront) {
      r.reason = PlacementReason::kNotInFront;
    } else if (point_to_footprint(horizontal(target), pose, 0.5 * config_.footprint.length,
                                  0.5 * config_.footprint.width) < config_.self_clearance - kGeometryTolerance) {
      r.reason = PlacementReason::kTargetOverBase;
    } else if (r.clearance < config_.clearance - kGeometryTolerance) {
      r.reason = PlacementReason::kFootprintCollision;
      r.obstacle = nearest;
    }
  }
  result = r;
  return r.reason == PlacementReason::kNone ? Status::kOk : Status::kOutOfDomain;
}

bool BasePlacement::solve_at_yaw(double yaw, const Vec3& link7, const Vec3& target, const ObstacleMap& map,
                                 double bound2, Vec2& best, double& best2) noexcept {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  const Vec2 heading(c, s);
  const kinematics::MountConfig& m = config_.mount;
  planar::FreePointProblem& pr = problem_;
  pr.p0 = p0_;
  pr.sector.centre = horizontal(link7) - Vec2(c * m.x - s * m.y, s * m.x + c * m.y);
  pr.sector.r_lo = rho_lo_;
  pr.sector.r_hi = rho_hi_;
  // Base positions lie behind link7 as seen along the heading, within the cone either side.
  pr.sector.from = planar::turned(-heading, cone_cos_, -cone_sin_);
  pr.sector.to = planar::turned(-heading, cone_cos_, cone_sin_);
  pr.sector.half = config_.reach.cone;
  // The sector alone already costs at least its radial gap from p0.
  const double d0 = (p0_ - pr.sector.centre).norm();
  const double gap = std::max({0.0, d0 - rho_hi_, rho_lo_ - d0});
  if (gap * gap >= bound2) return false;

  const double a = 0.5 * config_.footprint.length;
  const double b = 0.5 * config_.footprint.width;
  const double half_diagonal = std::hypot(a, b);
  const double reach_bound = std::sqrt(bound2);
  pr.count = 0;
  for (int i = 0; i < map.count; ++i) {
    const Obstacle& o = map.boxes[to_index(i)];
    // Only obstacles whose grown region meets both the sector's disc and the disc of cheaper positions matter.
    const double grown = half_diagonal + config_.clearance;
    if (box_disc_lower_bound(o, grown, pr.sector.centre) >= rho_hi_) continue;
    if (box_disc_lower_bound(o, grown, p0_) >= reach_bound) continue;
    planar::Polygon& poly = polygons_[to_index(pr.count)];
    planar::make_configuration_obstacle(o, a, b, heading, poly);
    if (planar::distance_lower_bound(poly, pr.sector.centre) >= rho_hi_ + config_.clearance) continue;
    if (planar::distance_lower_bound(poly, p0_) >= reach_bound + config_.clearance) continue;
    pr.polygons[to_index(pr.count)] = &poly;
    pr.margins[to_index(pr.count)] = config_.clearance;
    ++pr.count;
  }
  if (self_constraint_) {
    planar::Polygon& poly = polygons_[to_index(pr.count)];
    planar::make_rectangle(horizontal(target), a, b, heading, poly);
    pr.polygons[to_index(pr.count)] = &poly;
    pr.margins[to_index(pr.count)] = config_.self_clearance;
    ++pr.count;
  }
  best2 = bound2;
  return planar::nearest_free_point(pr, kSearchSlack, ws_, best, best2);
}

Status BasePlacement::place(const BaseVec& preference, const Vec3& target, const ObstacleMap& map,
                            PlacementResult& result) noexcept {
  if (!configured_) return Status::kNotInitialized;
  if (!preference.allFinite() || !target.allFinite() || !ok(validate(map))) return Status::kInvalidArgument;
  PlacementResult r{};
  r.pose = preference;
  r.reason = target_reason(target, map, r.obstacle);
  if (r.reason != PlacementReason::kNone) {
    result = r;
    return Status::kOutOfDomain;
  }
  const ArmReach& reach = config_.reach;
  const Vec3 link7 = target - kHandLength * config_.hand_rotation.col(2);
  const double rise = link7.coeff(2) - (config_.mount.z + kShoulderHeight);
  rho_hi_ = kWristOffset + std::sqrt(reach.wrist_max * reach.wrist_max - rise * rise);
  rho_lo_ = std::max(reach.horizontal_min,
                     kWristOffset + std::sqrt(std::max(0.0, reach.wrist_min * reach.wrist_min - rise * rise)));

  // Yaw grid outward from the preference: the yaw term alone bounds what any farther yaw can achieve.
  p0_ = Vec2(preference.coeff(0), preference.coeff(1));
  const double w = config_.yaw_weight;
  const double step = config_.yaw_step;
  const int steps = std::min(config_.max_yaw_steps, static_cast<int>(std::floor(kPi / step + 1e-9)));
  double best2 = 1e300;
  double best_offset = 0.0;
  Vec2 best_xy = p0_;
  bool found = false;
  const auto try_offset = [&](double offset) {
    const double yaw_term = (w * offset) * (w * offset);
    if (yaw_term >= best2) return;
    Vec2 xy;
    double xy2 = 0.0;
    ++r.planar_solves;
    if (solve_at_yaw(preference.coeff(2) + offset, link7, target, map, best2 - yaw_term, xy, xy2)) {
      best2 = xy2 + yaw_term;
      best_offset = offset;
      best_xy = xy;
      found = true;
    }
  };
  for (int k = 0; k <= steps; ++k) {
    const double offset = k * step;
    if ((w * offset) * (w * offset) >= best2) break;
    try_offset(offset);
    if (k > 0) try_offset(-offset);
  }
  // Refine around the best grid yaw by halving steps (keeps the best, so never worse than the grid).
  double h = 0.5 * step;
  for (int i = 0; found && best2 > 0.0 && i < config_.refine_steps; ++i, h *= 0.5) {
    const double centre = best_offset;
    for (const double offset : {centre + h, centre - h}) {
      if (std::fabs(offset) <= kPi) try_offset(offset);
    }
  }
  if (!found) {
    r.reason = PlacementReason::kNoClearPose;
    result = r;
    return Status::kOutOfDomain;
  }
  r.pose << best_xy.coeff(0), best_xy.coeff(1), preference.coeff(2) + best_offset;
  r.distance = std::sqrt(best2);
  r.reach = reach_geometry(config_.mount, r.pose, target, config_.hand_rotation.col(2));
  r.clearance = 1e300;
  for (int i = 0; i < map.count; ++i) {
    r.clearance = std::min(r.clearance, footprint_distance(config_.footprint, r.pose, map.boxes[to_index(i)]).distance);
  }
  result = r;
  return Status::kOk;
}

}  // namespace wbl::world
