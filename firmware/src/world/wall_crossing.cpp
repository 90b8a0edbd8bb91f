#include "wbl/world/wall_crossing.hpp"

#include <algorithm>

#include "wbl/index.hpp"

namespace wbl::world {
namespace {

// Clips the parameter range [t0, t1] of p(t) = a + t d to the slab lo <= p <= hi of one axis; false if empty.
[[nodiscard]] bool clip(double a, double d, double lo, double hi, double& t0, double& t1) noexcept {
  if (d == 0.0) return a >= lo && a <= hi;
  double ta = (lo - a) / d, tb = (hi - a) / d;
  if (ta > tb) std::swap(ta, tb);
  t0 = std::max(t0, ta);
  t1 = std::min(t1, tb);
  return t0 <= t1;
}

}  // namespace

bool crosses_a_wall(const Vec2& a, const Vec2& b, const ObstacleMap& map) noexcept {
  const Vec2 d = b - a;
  const int n = std::min(std::max(map.count, 0), kObstacleCapacity);
  for (int i = 0; i < n; ++i) {
    const Obstacle& o = map.boxes[to_index(i)];
    if (o.kind != ObstacleKind::kWall) continue;
    double t0 = 0.0, t1 = 1.0;
    if (clip(a.x(), d.x(), o.x_min, o.x_max, t0, t1) && clip(a.y(), d.y(), o.y_min, o.y_max, t0, t1)) return true;
  }
  return false;
}

}  // namespace wbl::world
