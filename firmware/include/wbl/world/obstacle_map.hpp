#pragma once
/// @file obstacle_map.hpp
/// The static world the skill knows about: axis-aligned boxes in W (tables that carry objects, walls that bound the
/// room), and the robot geometry that must stay clear of them (the base footprint). Firmware configuration data,
/// loaded with the skill configuration and validated once; the simulator builds its scene from the same map, so the
/// controller and the plant agree on where the table is.
#include <array>
#include <cstdint>

#include "wbl/config.hpp"
#include "wbl/status.hpp"

namespace wbl::world {

enum class ObstacleKind : std::uint8_t {
  kTable = 0,  ///< carries objects; the hand may be above its top, never below it while over its footprint
  kWall = 1,   ///< bounds the room; nothing of the robot may enter it
};

/// Axis-aligned box, frame W. The box occupies [x_min, x_max] x [y_min, y_max] x [0, top_z].
struct Obstacle {
  double x_min = 0.0, x_max = 0.0;  ///< [m]
  double y_min = 0.0, y_max = 0.0;  ///< [m]
  double top_z = 0.0;               ///< [m] height of the top surface (tables 0.723 m in the paper's lab)
  ObstacleKind kind = ObstacleKind::kTable;
};

struct ObstacleMap {
  std::array<Obstacle, kObstacleCapacity> boxes{};
  int count = 0;  ///< valid entries, 0 <= count <= kObstacleCapacity
};

/// Rectangular base footprint centred on the base origin, axes along B (x forward).
struct Footprint {
  double length = 0.72;  ///< [m] along x_B (Robotnik SUMMIT-XL STEEL)
  double width = 0.58;   ///< [m] along y_B
};

/// kInvalidConfig unless: 0 <= count <= capacity, every coordinate finite and within +-1000 m, x_min < x_max,
/// y_min < y_max, 0 < top_z <= 100 m, kind one of the enumerators.
[[nodiscard]] Status validate(const ObstacleMap& map) noexcept;
/// kInvalidConfig unless both sides are finite and in (0, 10] m.
[[nodiscard]] Status validate(const Footprint& footprint) noexcept;

/// The lab of the paper's experiments (§3.1, Fig. 2): one table x in [3.40, 4.20] m, y in [-0.30, 1.60] m, top at
/// 0.723 m (the demonstrated pick A and place B stand on it); walls of a room x in [-1.5, 5.5] m, y in [-2.5, 3.5] m,
/// 0.2 m thick, 2.5 m high.
[[nodiscard]] ObstacleMap paper_lab() noexcept;

}  // namespace wbl::world
