#include "wbl/world/base_route.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"

namespace wbl::world {
namespace {

constexpr double kInfinity = 1e300;

// Clips the parameter range [t0, t1] of p(t) = a + t d to the open slab lo < p < hi of one axis; false if empty.
[[nodiscard]] bool clip(double a, double d, double lo, double hi, double& t0, double& t1) noexcept {
  if (d == 0.0) return a > lo && a < hi;
  double ta = (lo - a) / d, tb = (hi - a) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 < t1;
}

// [m] L-infinity distance from p to the rectangle of `box` (0 inside): p lies outside the box grown by r with
// square corners exactly when this is at least r.
[[nodiscard]] double box_distance(const Vec2& p, const Obstacle& box) noexcept {
  const double dx = std::max({box.x_min - p.x(), 0.0, p.x() - box.x_max});
  const double dy = std::max({box.y_min - p.y(), 0.0, p.y() - box.y_max});
  return std::max(dx, dy);
}

// true if the open segment a-b enters `box` grown by r on every side.
[[nodiscard]] bool enters(const Vec2& a, const Vec2& b, const Obstacle& box, double r) noexcept {
  const Vec2 d = b - a;
  double t0 = 0.0, t1 = 1.0;
  return clip(a.x(), d.x(), box.x_min - r, box.x_max + r, t0, t1) &&
         clip(a.y(), d.y(), box.y_min - r, box.y_max + r, t0, t1);
}

}  // namespace

Status BaseRoutePlanner::configure(const BaseRouteConfig& config) noexcept {
  if (validate(config.footprint) != Status::kOk || !std::isfinite(config.clearance) || config.clearance < 0.0 ||
      config.clearance > 2.0) {
    return Status::kInvalidConfig;
  }
  config_ = config;
  const Footprint& f = config.footprint;
  pass_radius_ = 0.5 * std::min(f.length, f.width) + 0.5 * config.clearance;
  corner_radius_ = std::hypot(0.5 * f.length, 0.5 * f.width) + config.clearance;
  configured_ = true;
  return Status::kOk;
}

bool BaseRoutePlanner::clear(const Vec2& a, const Vec2& b, const ObstacleMap& map) const noexcept {
  const int n = std::min(std::max(map.count, 0), kObstacleCapacity);
  for (int i = 0; i < n; ++i) {
    const Obstacle& box = map.boxes[to_index(i)];
    // An end already nearer than pass_radius may not go nearer: the box grows only to just below that end.
    const double r = std::min({pass_radius_, box_distance(a, box), box_distance(b, box)}) - 1e-9;
    if (r < 0.0) return false;  // an end inside the box itself
    if (enters(a, b, box, r)) return false;
  }
  return true;
}

bool BaseRoutePlanner::visible(int a, int b, const ObstacleMap& map) noexcept {
  signed char& v = visible_[to_index(a * kNodeCapacity + b)];
  if (v < 0) {
    v = clear(nodes_[to_index(a)], nodes_[to_index(b)], map) ? 1 : 0;
    visible_[to_index(b * kNodeCapacity + a)] = v;
  }
  return v == 1;
}

Status BaseRoutePlanner::plan(const Vec2& from, const Vec2& to, const ObstacleMap& map, BaseRoute& route) noexcept {
  if (!configured_) return Status::kNotInitialized;
  if (!from.allFinite() || !to.allFinite() || validate(map) != Status::kOk) return Status::kInvalidArgument;
  BaseRoute out{};
  if (clear(from, to, map)) {
    out.length = (to - from).norm();
    route = out;
    return Status::kOk;
  }
  // Nodes: 0 = from, 1 = to, then the corners of every table grown by corner_radius that are themselves clear.
  nodes_[0] = from;
  nodes_[1] = to;
  n_nodes_ = 2;
  for (int i = 0; i < map.count; ++i) {
    const Obstacle& box = map.boxes[to_index(i)];
    if (box.kind != ObstacleKind::kTable) continue;
    const double r = corner_radius_;
    const std::array<Vec2, 4> corners{Vec2(box.x_min - r, box.y_min - r), Vec2(box.x_max + r, box.y_min - r),
                                      Vec2(box.x_max + r, box.y_max + r), Vec2(box.x_min - r, box.y_max + r)};
    for (const Vec2& c : corners) {
      bool free = true;
      for (int j = 0; j < map.count && free; ++j) free = box_distance(c, map.boxes[to_index(j)]) >= pass_radius_;
      if (free) nodes_[to_index(n_nodes_++)] = c;
    }
  }
  std::fill(visible_.begin(), visible_.begin() + n_nodes_ * kNodeCapacity, static_cast<signed char>(-1));
  for (int v = 0; v < n_nodes_; ++v) visible_[to_index(v * kNodeCapacity + v)] = 0;
  // cost_[h][v]: shortest from `from` to v in exactly h edges; h = 0 is `from` itself.
  for (auto& row : cost_) row.fill(kInfinity);
  cost_[0][0] = 0.0;
  for (int h = 1; h <= kHops; ++h) {
    for (int v = 0; v < n_nodes_; ++v) {
      for (int u = 0; u < n_nodes_; ++u) {
        const double cu = cost_[to_index(h - 1)][to_index(u)];
        if (cu >= kInfinity || u == 1) continue;  // no path through `to`
        const double c = cu + (nodes_[to_index(v)] - nodes_[to_index(u)]).norm();
        if (c < cost_[to_index(h)][to_index(v)] && visible(u, v, map)) {
          cost_[to_index(h)][to_index(v)] = c;
          parent_[to_index(h)][to_index(v)] = u;
        }
      }
    }
  }
  int best_h = -1;
  for (int h = 2; h <= kHops; ++h) {  // h = 1 is the straight line, which is blocked
    if (cost_[to_index(h)][1] < kInfinity && (best_h < 0 || cost_[to_index(h)][1] < cost_[to_index(best_h)][1])) {
      best_h = h;
    }
  }
  if (best_h < 0) {
    route = BaseRoute{};
    route.count = -1;
    return Status::kOutOfDomain;
  }
  out.count = best_h - 1;
  out.length = cost_[to_index(best_h)][1];
  int v = 1;
  for (int h = best_h; h >= 2; --h) {
    v = parent_[to_index(h)][to_index(v)];
    out.corners[to_index(h - 2)] = nodes_[to_index(v)];
  }
  route = out;
  return Status::kOk;
}

}  // namespace wbl::world
