#include "wbl/control/collision_rows.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"
#include "wbl/world/distance.hpp"

namespace wbl::control {
namespace {

constexpr int kOverlapFeature = world::kFootprintVertexPairs;  // separating-axis row while overlapping
constexpr double kTickS = kControlPeriodS;

[[nodiscard]] bool valid(const VelocityDamper& d) noexcept {
  return std::isfinite(d.influence) && std::isfinite(d.security) && std::isfinite(d.gain) && d.security >= 0.0 &&
         d.security < d.influence && d.influence <= 5.0 && d.gain > 0.0 && d.gain <= 10.0 &&
         d.gain * kTickS < d.influence - d.security;
}

/// Arm frame index (kinematics::ArmFrames) of each arm point.
constexpr std::array<int, kCollisionPointCount> kPointFrame{3, 4, 6, kArmDof, kArmDof + 1};

[[nodiscard]] const VelocityDamper& damper(const CollisionRowsConfig& c, CollisionBody body) noexcept {
  return body == CollisionBody::kBase ? c.base : c.points[to_index(body) - 1];
}

}  // namespace

Status validate(const CollisionRowsConfig& c) noexcept {
  if (!ok(world::validate(c.footprint)) || !ok(kinematics::validate(c.mount))) return Status::kInvalidConfig;
  if (!valid(c.base)) return Status::kInvalidConfig;
  for (const VelocityDamper& d : c.points) {
    if (!valid(d)) return Status::kInvalidConfig;
  }
  if (c.base_rows_per_obstacle < 1 || c.base_rows_per_obstacle > world::kFootprintVertexPairs) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

Status CollisionRowBuilder::configure(const CollisionRowsConfig& config) noexcept {
  if (!ok(validate(config))) return Status::kInvalidConfig;
  config_ = config;
  configured_ = true;
  return Status::kOk;
}

void CollisionRowBuilder::offer(const Candidate& c) noexcept {
  // Insertion into the sorted buffer; when full the least urgent of buffer + candidate is dropped.
  if (kept_count_ == kHqpMaxInequalityRows) {
    ++dropped_;
    if (!(c.key < kept_[kHqpMaxInequalityRows - 1].key)) return;
    --kept_count_;
  }
  int i = kept_count_;
  while (i > 0 && c.key < kept_[to_index(i - 1)].key) {
    kept_[to_index(i)] = kept_[to_index(i - 1)];
    --i;
  }
  kept_[to_index(i)] = c;
  ++kept_count_;
}

Status CollisionRowBuilder::build(const JointVec& q, const world::ObstacleMap& map, CollisionRows& rows) noexcept {
  kinematics::ArmFrames frames;
  kinematics::arm_frames(q.tail<kArmDof>(), frames);
  return build(q.head<kBaseDof>(), frames, map, rows);
}

Status CollisionRowBuilder::build(const BaseVec& base_pose, const kinematics::ArmFrames& frames_r,
                                  const world::ObstacleMap& map, CollisionRows& rows) noexcept {
  if (!configured_) return Status::kNotInitialized;
  if (!base_pose.allFinite() || !ok(world::validate(map))) return Status::kInvalidArgument;
  for (const kinematics::Pose& f : frames_r) {
    if (!f.position.allFinite() || !f.rotation.allFinite()) return Status::kInvalidArgument;
  }
  kept_count_ = 0;
  dropped_ = 0;
  kinematics::Pose r_in_w;
  kinematics::arm_base_pose(config_.mount, base_pose, r_in_w);

  // Base footprint: the nearest distinct vertex pairs per obstacle (one separating-axis row when overlapping).
  const VelocityDamper& bd = config_.base;
  const double half_diagonal = 0.5 * std::hypot(config_.footprint.length, config_.footprint.width);
  for (int o = 0; o < map.count; ++o) {
    const world::Obstacle& box = map.boxes[to_index(o)];
    // Cull: the footprint lies within half its diagonal of the base origin.
    const double gx = std::max({box.x_min - base_pose.coeff(0), 0.0, base_pose.coeff(0) - box.x_max});
    const double gy = std::max({box.y_min - base_pose.coeff(1), 0.0, base_pose.coeff(1) - box.y_max});
    if (gx * gx + gy * gy >= (bd.influence + half_diagonal) * (bd.influence + half_diagonal)) continue;
    std::array<world::FootprintDistance, world::kFootprintVertexPairs> pairs;
    if (world::footprint_vertex_distances(config_.footprint, base_pose, box, pairs) == 0) {
      const world::FootprintDistance sat = world::footprint_distance(config_.footprint, base_pose, box);
      offer(Candidate{sat.distance - bd.security, sat.distance, sat.gradient, CollisionBody::kBase,
                      static_cast<std::int8_t>(o), static_cast<std::int8_t>(kOverlapFeature)});
      continue;
    }
    std::array<int, world::kFootprintVertexPairs> chosen{};
    int n = 0;
    for (int pass = 0; pass < config_.base_rows_per_obstacle; ++pass) {
      int best = -1;
      for (int k = 0; k < world::kFootprintVertexPairs; ++k) {
        const world::FootprintDistance& p = pairs[to_index(k)];
        if (!(p.distance < bd.influence)) continue;
        bool duplicate = false;  // the same contact seen from both sides (corner against corner)
        for (int j = 0; j < n; ++j) {
          const world::FootprintDistance& q = pairs[to_index(chosen[to_index(j)])];
          duplicate = duplicate || chosen[to_index(j)] == k ||
                      ((q.on_robot - p.on_robot).squaredNorm() < 1e-18 &&
                       (q.on_obstacle - p.on_obstacle).squaredNorm() < 1e-18);
        }
        if (duplicate) continue;
        if (best < 0 || p.distance < pairs[to_index(best)].distance) best = k;
      }
      if (best < 0) break;
      chosen[to_index(n++)] = best;
      const world::FootprintDistance& p = pairs[to_index(best)];
      offer(Candidate{p.distance - bd.security, p.distance, p.gradient, CollisionBody::kBase,
                      static_cast<std::int8_t>(o), static_cast<std::int8_t>(best)});
    }
  }
  // Arm points against tables (and walls).
  for (int k = 0; config_.arm_points && k < kCollisionPointCount; ++k) {
    const VelocityDamper& pd = config_.points[to_index(k)];
    const auto frame = to_index(kPointFrame[to_index(k)]);
    const Vec3 p = r_in_w.position + r_in_w.rotation * frames_r[frame].position;
    for (int o = 0; o < map.count; ++o) {
      const world::Obstacle& box = map.boxes[to_index(o)];
      if (box.kind == world::ObstacleKind::kWall && !config_.points_vs_walls) continue;
      const world::PointDistance d = world::point_distance(p, box);
      if (!(d.distance < pd.influence)) continue;
      offer(Candidate{d.distance - pd.security, d.distance, d.normal, static_cast<CollisionBody>(k + 1),
                      static_cast<std::int8_t>(o), 0});
    }
  }

  // Rows: C = -(d distance / d q), b = xi (d - d_s) / (d_i - d_s).
  CollisionRows& out = rows;  // every input was checked above: from here on the call succeeds
  out.c.setZero();
  out.d.setZero();
  out.count = kept_count_;
  out.dropped = dropped_;
  const Vec3 base_origin(base_pose.coeff(0), base_pose.coeff(1), 0.0);
  for (int i = 0; i < kept_count_; ++i) {
    const Candidate& c = kept_[to_index(i)];
    const VelocityDamper& dm = damper(config_, c.body);
    auto row = out.c.row(i);
    if (c.body == CollisionBody::kBase) {
      row.head<kBaseDof>() = -c.direction.transpose();
    } else {
      // Point Jacobian of an arm frame's origin, frame W: base translation, base yaw about z through the base
      // origin, and joint j (about frame j's z through its origin) for the joints before the point's frame.
      const int frame = kPointFrame[to_index(static_cast<int>(c.body) - 1)];
      const Vec3 p = r_in_w.position + r_in_w.rotation * frames_r[to_index(frame)].position;
      const Vec3& n = c.direction;
      const Vec3 arm = p - base_origin;
      row.coeffRef(0) = -n.coeff(0);
      row.coeffRef(1) = -n.coeff(1);
      row.coeffRef(2) = -(n.coeff(1) * arm.coeff(0) - n.coeff(0) * arm.coeff(1));  // n . (z x arm)
      const int joints = frame < kArmDof ? frame : kArmDof;
      for (int j = 0; j < joints; ++j) {
        const kinematics::Pose& fj = frames_r[to_index(j)];
        const Vec3 axis = r_in_w.rotation * fj.rotation.col(2);
        const Vec3 origin = r_in_w.position + r_in_w.rotation * fj.position;
        row.coeffRef(kBaseDof + j) = -n.dot(axis.cross(p - origin));
      }
    }
    out.d.coeffRef(i) = dm.gain * (c.distance - dm.security) / (dm.influence - dm.security);
    out.info[to_index(i)] = CollisionRowInfo{c.body, c.obstacle, c.feature, c.distance};
  }
  return Status::kOk;
}

}  // namespace wbl::control
