#include "wbl/world/obstacle_map.hpp"

#include <cmath>

#include "wbl/index.hpp"

namespace wbl::world {
namespace {

[[nodiscard]] bool coordinate(double v) noexcept { return std::isfinite(v) && std::fabs(v) <= 1000.0; }

}  // namespace

Status validate(const ObstacleMap& map) noexcept {
  if (map.count < 0 || map.count > kObstacleCapacity) return Status::kInvalidConfig;
  for (int i = 0; i < map.count; ++i) {
    const Obstacle& b = map.boxes[to_index(i)];
    if (!coordinate(b.x_min) || !coordinate(b.x_max) || !coordinate(b.y_min) || !coordinate(b.y_max)) {
      return Status::kInvalidConfig;
    }
    if (!(b.x_min < b.x_max) || !(b.y_min < b.y_max)) return Status::kInvalidConfig;
    if (!(std::isfinite(b.top_z) && b.top_z > 0.0 && b.top_z <= 100.0)) return Status::kInvalidConfig;
    if (b.kind != ObstacleKind::kTable && b.kind != ObstacleKind::kWall) return Status::kInvalidConfig;
  }
  return Status::kOk;
}

Status validate(const Footprint& f) noexcept {
  const auto side = [](double v) { return std::isfinite(v) && v > 0.0 && v <= 10.0; };
  return side(f.length) && side(f.width) ? Status::kOk : Status::kInvalidConfig;
}

ObstacleMap paper_lab() noexcept {
  ObstacleMap m{};
  m.boxes[to_index(m.count++)] = Obstacle{3.40, 4.20, -0.30, 1.60, 0.723, ObstacleKind::kTable};
  constexpr double kX0 = -1.5, kX1 = 5.5, kY0 = -2.5, kY1 = 3.5, kT = 0.2, kH = 2.5;
  m.boxes[to_index(m.count++)] = Obstacle{kX0 - kT, kX1 + kT, kY0 - kT, kY0, kH, ObstacleKind::kWall};
  m.boxes[to_index(m.count++)] = Obstacle{kX0 - kT, kX1 + kT, kY1, kY1 + kT, kH, ObstacleKind::kWall};
  m.boxes[to_index(m.count++)] = Obstacle{kX0 - kT, kX0, kY0, kY1, kH, ObstacleKind::kWall};
  m.boxes[to_index(m.count++)] = Obstacle{kX1, kX1 + kT, kY0, kY1, kH, ObstacleKind::kWall};
  return m;
}

}  // namespace wbl::world
