#include "wbl/world/distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace wbl::world {
namespace {

/// The footprint as a rectangle in W: centre, unit axes (u along x_B, v along y_B) and half sides.
struct Rect {
  Vec2 centre;
  Vec2 u;
  Vec2 v;
  double a;  ///< [m] half length along u
  double b;  ///< [m] half width along v
};

[[nodiscard]] Rect footprint_rect(const Footprint& f, const BaseVec& pose) noexcept {
  const double c = std::cos(pose.coeff(2));
  const double s = std::sin(pose.coeff(2));
  return Rect{Vec2(pose.coeff(0), pose.coeff(1)), Vec2(c, s), Vec2(-s, c), 0.5 * f.length, 0.5 * f.width};
}

// d/dyaw of a robot material point q: z x (q - centre).
[[nodiscard]] double yaw_rate_along(const Vec2& normal, const Vec2& q, const Vec2& centre) noexcept {
  const Vec2 r = q - centre;
  return normal.coeff(1) * r.coeff(0) - normal.coeff(0) * r.coeff(1);  // normal . (-r_y, r_x)
}

void finish(const Rect& rect, FootprintDistance& out) noexcept {
  out.gradient << out.normal.coeff(0), out.normal.coeff(1), yaw_rate_along(out.normal, out.on_robot, rect.centre);
}

}  // namespace

namespace {

struct Pair {
  std::array<Vec2, 4> robot;  ///< footprint corners, CCW
  std::array<Vec2, 4> box;    ///< obstacle corners, CCW
  Vec2 lo;
  Vec2 hi;
};

[[nodiscard]] Pair corners(const Rect& r, const Obstacle& o) noexcept {
  return Pair{{r.centre + r.a * r.u - r.b * r.v, r.centre + r.a * r.u + r.b * r.v, r.centre - r.a * r.u + r.b * r.v,
               r.centre - r.a * r.u - r.b * r.v},
              {Vec2(o.x_min, o.y_min), Vec2(o.x_max, o.y_min), Vec2(o.x_max, o.y_max), Vec2(o.x_min, o.y_max)},
              Vec2(o.x_min, o.y_min),
              Vec2(o.x_max, o.y_max)};
}

// Separating-axis test over the four face directions: the largest separation and its witnesses. It is minus the
// penetration depth when the rectangles overlap (<= 0), and a lower bound of the distance when they are apart.
FootprintDistance separating_axis(const Rect& r, const Obstacle& o, const Pair& k) noexcept {
  FootprintDistance out{};
  double best = -1e300;
  // Obstacle faces: separation = (deepest robot corner along the face normal) - face offset.
  const std::array<Vec2, 4> box_normals{Vec2(1.0, 0.0), Vec2(-1.0, 0.0), Vec2(0.0, 1.0), Vec2(0.0, -1.0)};
  const std::array<double, 4> box_offsets{o.x_max, -o.x_min, o.y_max, -o.y_min};
  for (std::size_t f = 0; f < 4; ++f) {
    std::size_t deepest = 0;
    double low = box_normals[f].dot(k.robot[0]);
    for (std::size_t i = 1; i < 4; ++i) {
      const double d = box_normals[f].dot(k.robot[i]);
      if (d < low) {
        low = d;
        deepest = i;
      }
    }
    const double sep = low - box_offsets[f];
    if (sep > best) {
      best = sep;
      out.distance = sep;
      out.normal = box_normals[f];
      out.on_robot = k.robot[deepest];
      out.on_obstacle = k.robot[deepest] - sep * box_normals[f];
    }
  }
  // Robot faces (outward normals +-u, +-v): separation = (deepest box corner along the normal) - half side.
  const std::array<Vec2, 4> robot_normals{r.u, -r.u, r.v, -r.v};
  const std::array<double, 4> robot_half{r.a, r.a, r.b, r.b};
  for (std::size_t f = 0; f < 4; ++f) {
    std::size_t deepest = 0;
    double low = robot_normals[f].dot(k.box[0] - r.centre);
    for (std::size_t i = 1; i < 4; ++i) {
      const double d = robot_normals[f].dot(k.box[i] - r.centre);
      if (d < low) {
        low = d;
        deepest = i;
      }
    }
    const double sep = low - robot_half[f];
    if (sep > best) {
      best = sep;
      out.distance = sep;
      out.normal = -robot_normals[f];
      out.on_obstacle = k.box[deepest];
      out.on_robot = k.box[deepest] - sep * robot_normals[f];
    }
  }
  finish(r, out);
  return out;
}

void vertex_pairs(const Rect& r, const Pair& k, std::array<FootprintDistance, kFootprintVertexPairs>& out) noexcept {
  for (std::size_t i = 0; i < 4; ++i) {  // robot corner to the box (clamp into the box)
    FootprintDistance& f = out[i];
    f.on_robot = k.robot[i];
    f.on_obstacle = k.robot[i].cwiseMax(k.lo).cwiseMin(k.hi);
  }
  for (std::size_t i = 0; i < 4; ++i) {  // box corner to the footprint (clamp in the footprint's axes)
    FootprintDistance& f = out[4 + i];
    const Vec2 rel = k.box[i] - r.centre;
    f.on_obstacle = k.box[i];
    f.on_robot = r.centre + std::clamp(rel.dot(r.u), -r.a, r.a) * r.u + std::clamp(rel.dot(r.v), -r.b, r.b) * r.v;
  }
  for (FootprintDistance& f : out) {
    f.distance = (f.on_robot - f.on_obstacle).norm();  // > 0: the rectangles are apart
    f.normal = (f.on_robot - f.on_obstacle) / f.distance;
    finish(r, f);
  }
}

}  // namespace

FootprintDistance footprint_distance(const Footprint& footprint, const BaseVec& base_pose,
                                     const Obstacle& obstacle) noexcept {
  const Rect r = footprint_rect(footprint, base_pose);
  const Pair k = corners(r, obstacle);
  FootprintDistance sat = separating_axis(r, obstacle, k);
  if (sat.distance <= 0.0) return sat;  // touching or overlapping
  // Apart: the closest pair of two disjoint convex polygons has a vertex of one of them.
  std::array<FootprintDistance, kFootprintVertexPairs> pairs;
  vertex_pairs(r, k, pairs);
  std::size_t best = 0;
  for (std::size_t i = 1; i < pairs.size(); ++i) {
    if (pairs[i].distance < pairs[best].distance) best = i;
  }
  return pairs[best];
}

int footprint_vertex_distances(const Footprint& footprint, const BaseVec& base_pose, const Obstacle& obstacle,
                               std::array<FootprintDistance, kFootprintVertexPairs>& out) noexcept {
  const Rect r = footprint_rect(footprint, base_pose);
  const Pair k = corners(r, obstacle);
  if (separating_axis(r, obstacle, k).distance <= 0.0) return 0;
  vertex_pairs(r, k, out);
  return kFootprintVertexPairs;
}

PointDistance point_distance(const Vec3& p, const Obstacle& box) noexcept {
  PointDistance out{};
  const Vec3 lo(box.x_min, box.y_min, 0.0);
  const Vec3 hi(box.x_max, box.y_max, box.top_z);
  const Vec3 q = p.cwiseMax(lo).cwiseMin(hi);
  const Vec3 gap = p - q;
  const double d2 = gap.squaredNorm();
  if (d2 > 0.0) {
    out.distance = std::sqrt(d2);
    out.normal = gap / out.distance;
    out.on_obstacle = q;
    return out;
  }
  // Inside (or on the surface): the nearest way out through the top or a side.
  const std::array<double, 5> depth{box.top_z - p.coeff(2), p.coeff(0) - box.x_min, box.x_max - p.coeff(0),
                                    p.coeff(1) - box.y_min, box.y_max - p.coeff(1)};
  const std::array<Vec3, 5> way_out{Vec3::UnitZ(), -Vec3::UnitX(), Vec3::UnitX(), -Vec3::UnitY(), Vec3::UnitY()};
  std::size_t k = 0;
  for (std::size_t i = 1; i < depth.size(); ++i) {
    if (depth[i] < depth[k]) k = i;
  }
  out.distance = -depth[k];
  out.normal = way_out[k];
  out.on_obstacle = p + depth[k] * way_out[k];
  return out;
}

}  // namespace wbl::world
