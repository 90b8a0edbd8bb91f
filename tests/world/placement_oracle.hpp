#pragma once
// Test oracle for base placement: the placement rules written out directly from their definitions (shoulder from
// the project FK, the wrist-centre circle for any hand axis, bearing in R, the footprint's distance to each box),
// without the planar Minkowski polygons or the sector of the implementation, and a brute-force grid search over
// (x, y, yaw) for the nearest pose that passes them.
#include <cmath>
#include <vector>

#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/world/base_placement.hpp"
#include "wbl/world/distance.hpp"

namespace wbl::test {

struct OracleGeometry {
  Vec3 shoulder, link7;
  double wrist_distance, horizontal, rise, bearing;
};

inline OracleGeometry oracle_geometry(const world::BasePlacementConfig& c, const BaseVec& pose, const Vec3& target) {
  namespace panda = kinematics::panda;
  kinematics::Pose r;
  kinematics::arm_base_pose(c.mount, pose, r);
  OracleGeometry g{};
  g.shoulder = r.position + r.rotation * Vec3(0, 0, panda::kMdh[0].d);
  const Vec3 axis = c.hand_rotation.col(2);
  g.link7 = target - (panda::kFlangeD + panda::kHandTcpZ) * axis;
  // Wrist centre: the point of the circle of radius a7 around link7, perpendicular to the hand axis, nearest S.
  const Vec3 d = g.shoulder - g.link7;
  const Vec3 perp = d - d.dot(axis) * axis;
  const Vec3 centre = g.link7 + panda::kMdh[6].a * perp.normalized();
  g.wrist_distance = (g.shoulder - centre).norm();
  g.horizontal = std::hypot(d.x(), d.y());
  g.rise = -d.z();
  const Vec3 in_r = r.rotation.transpose() * (g.link7 - r.position);
  g.bearing = std::atan2(in_r.y(), in_r.x());
  return g;
}

inline bool oracle_target_ok(const world::BasePlacementConfig& c, const world::ObstacleMap& map, const Vec3& t) {
  const double m = c.target_clearance;
  for (int i = 0; i < map.count; ++i) {
    const world::Obstacle& o = map.boxes[i];
    if (t.x() > o.x_min - m && t.x() < o.x_max + m && t.y() > o.y_min - m && t.y() < o.y_max + m &&
        t.z() < o.top_z + m) {
      return false;
    }
  }
  return true;
}

/// All rules at one pose (reach shell as configured, own footprint, clearance), each relaxed by `slack`.
inline bool oracle_feasible(const world::BasePlacementConfig& c, const world::ObstacleMap& map, const BaseVec& pose,
                            const Vec3& target, double slack) {
  if (!oracle_target_ok(c, map, target)) return false;
  const OracleGeometry g = oracle_geometry(c, pose, target);
  const world::ArmReach& a = c.reach;
  if (g.rise < -a.drop_max - slack || g.wrist_distance > a.wrist_max + slack ||
      g.wrist_distance < a.wrist_min - slack || g.horizontal < a.horizontal_min - slack ||
      std::fabs(g.bearing) > a.cone + slack) {
    return false;
  }
  // Target over the robot's own footprint: its footprint coordinates against the rectangle grown by the clearance.
  const double cy = std::cos(pose[2]), sy = std::sin(pose[2]);
  const double dx = target.x() - pose[0], dy = target.y() - pose[1];
  const double u = std::fabs(cy * dx + sy * dy) - 0.5 * c.footprint.length;
  const double v = std::fabs(-sy * dx + cy * dy) - 0.5 * c.footprint.width;
  const double to_base = (u <= 0 && v <= 0) ? std::max(u, v) : std::hypot(std::max(u, 0.0), std::max(v, 0.0));
  if (to_base < c.self_clearance - slack) return false;
  for (int i = 0; i < map.count; ++i) {
    if (world::footprint_distance(c.footprint, pose, map.boxes[i]).distance < c.clearance - slack) return false;
  }
  return true;
}

inline double placement_cost(const world::BasePlacementConfig& c, const BaseVec& pref, const BaseVec& pose) {
  const double dyaw = std::remainder(pose[2] - pref[2], 2 * M_PI);
  return std::sqrt((pose[0] - pref[0]) * (pose[0] - pref[0]) + (pose[1] - pref[1]) * (pose[1] - pref[1]) +
                   c.yaw_weight * c.yaw_weight * dyaw * dyaw);
}

struct OracleSearch {
  bool found = false;
  double cost = 1e300;  ///< [m] metric distance of the best pose from the preference
  BaseVec pose = BaseVec::Zero();
  long evaluated = 0;
};

/// Grid over yaw offsets in [-pi, pi] (step yaw_step, in order of growing |offset|, stopping when the yaw term
/// alone exceeds the best cost found) and positions on the grid through the preference (step xy_step) whose
/// shoulder is within the kinematic bound of link7; then three rounds of refinement grids, each a fifth of the
/// previous steps, around the best. Every candidate is tested with oracle_feasible (slack 0).
inline OracleSearch oracle_search(const world::BasePlacementConfig& c, const world::ObstacleMap& map,
                                  const BaseVec& pref, const Vec3& target, double xy_step, double yaw_step) {
  OracleSearch best;
  if (!oracle_target_ok(c, map, target)) return best;
  const Vec3 link7 = target - (kinematics::panda::kFlangeD + kinematics::panda::kHandTcpZ) * c.hand_rotation.col(2);
  const double radius = kinematics::panda::kMdh[6].a + c.reach.wrist_max + 0.02;  // shoulder to link7, horizontal
  const auto consider = [&](const BaseVec& pose) {
    ++best.evaluated;
    const double cost = placement_cost(c, pref, pose);
    if (cost >= best.cost) return;
    if (oracle_feasible(c, map, pose, target, 0.0)) {
      best = {true, cost, pose, best.evaluated};
    }
  };
  const int n_yaw = static_cast<int>(std::ceil(M_PI / yaw_step));
  for (int k = 0; k <= n_yaw; ++k) {
    if (c.yaw_weight * k * yaw_step >= best.cost) break;
    for (const int sign : {1, -1}) {
      if (k == 0 && sign < 0) continue;
      const double yaw = pref[2] + sign * std::min(M_PI, k * yaw_step);
      const double mx = std::cos(yaw) * c.mount.x - std::sin(yaw) * c.mount.y;
      const double my = std::sin(yaw) * c.mount.x + std::cos(yaw) * c.mount.y;
      // Base positions whose shoulder is within `radius` of link7 horizontally.
      const double cx = link7.x() - mx, cy = link7.y() - my;
      const long i0 = static_cast<long>(std::floor((cx - radius - pref[0]) / xy_step));
      const long i1 = static_cast<long>(std::ceil((cx + radius - pref[0]) / xy_step));
      const long j0 = static_cast<long>(std::floor((cy - radius - pref[1]) / xy_step));
      const long j1 = static_cast<long>(std::ceil((cy + radius - pref[1]) / xy_step));
      for (long i = i0; i <= i1; ++i) {
        for (long j = j0; j <= j1; ++j) {
          const double x = pref[0] + i * xy_step, y = pref[1] + j * xy_step;
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > radius * radius) continue;
          consider(BaseVec(x, y, yaw));
        }
      }
    }
  }
  consider(pref);
  double h = xy_step, a = yaw_step;
  for (int round = 0; round < 3 && best.found; ++round) {
    const BaseVec centre = best.pose;
    for (int i = -5; i <= 5; ++i) {
      for (int j = -5; j <= 5; ++j) {
        for (int k = -5; k <= 5; ++k) {
          consider(BaseVec(centre[0] + 0.2 * h * i, centre[1] + 0.2 * h * j, centre[2] + 0.2 * a * k));
        }
      }
    }
    h *= 0.2;
    a *= 0.2;
  }
  return best;
}

}  // namespace wbl::test
