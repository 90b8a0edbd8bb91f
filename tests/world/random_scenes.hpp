#pragma once
// Seeded random scenes for base placement: a room with walls, one to three tables and up to two pillars; mostly
// table-top targets; M-KMP-like preferences near the target. Shared by the placement tests and the cost probe.
#include <cmath>
#include <random>

#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::test {

using world::Obstacle;
using world::ObstacleKind;
using world::ObstacleMap;

inline void add(ObstacleMap& m, const Obstacle& o) { m.boxes[static_cast<std::size_t>(m.count++)] = o; }

// A room with walls, one to three tables and up to two pillars.
inline ObstacleMap random_map(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ObstacleMap m{};
  constexpr double kR = 3.0, kT = 0.2, kH = 2.5;
  add(m, {-kR - kT, kR + kT, -kR - kT, -kR, kH, ObstacleKind::kWall});
  add(m, {-kR - kT, kR + kT, kR, kR + kT, kH, ObstacleKind::kWall});
  add(m, {-kR - kT, -kR, -kR, kR, kH, ObstacleKind::kWall});
  add(m, {kR, kR + kT, -kR, kR, kH, ObstacleKind::kWall});
  const int tables = 1 + static_cast<int>(3 * u(rng)) % 3;
  for (int i = 0; i < tables; ++i) {
    const double cx = -1.5 + 3 * u(rng), cy = -1.5 + 3 * u(rng), hx = 0.25 + 0.6 * u(rng), hy = 0.25 + 0.8 * u(rng);
    add(m, {cx - hx, cx + hx, cy - hy, cy + hy, 0.6 + 0.4 * u(rng), ObstacleKind::kTable});
  }
  const int pillars = static_cast<int>(3 * u(rng)) % 3;
  for (int i = 0; i < pillars; ++i) {
    const double cx = -2 + 4 * u(rng), cy = -2 + 4 * u(rng), h = 0.1 + 0.1 * u(rng);
    add(m, {cx - h, cx + h, cy - h, cy + h, kH, ObstacleKind::kWall});
  }
  return m;
}

// Mostly table-top targets (on or just beside a table, 5-40 cm above its top), else anywhere at 0.3-1.5 m.
inline Vec3 random_target(std::mt19937_64& rng, const ObstacleMap& m) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (u(rng) < 0.7) {
    const Obstacle& t = m.boxes[4];  // the first table
    return Vec3(t.x_min - 0.3 + (t.x_max - t.x_min + 0.6) * u(rng), t.y_min - 0.3 + (t.y_max - t.y_min + 0.6) * u(rng),
                t.top_z + 0.05 + 0.35 * u(rng));
  }
  return Vec3(-2.2 + 4.4 * u(rng), -2.2 + 4.4 * u(rng), 0.3 + 1.2 * u(rng));
}

// An M-KMP-like preference: 0.2-1.2 m from the target, facing it give or take, sometimes any yaw.
inline BaseVec random_preference(std::mt19937_64& rng, const Vec3& target) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 0.5);
  const double a = 2 * M_PI * u(rng), r = 0.2 + u(rng);
  const double yaw = u(rng) < 0.8 ? a + M_PI + n(rng) : 2 * M_PI * u(rng);
  return BaseVec(target.x() + r * std::cos(a), target.y() + r * std::sin(a), yaw);
}

}  // namespace wbl::test
