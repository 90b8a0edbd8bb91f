#pragma once
/// @file wall_crossing.hpp
/// Whether a straight line on the floor passes through a wall of the room: a target beyond a wall cannot be
/// reached from inside the room however the base is placed (the placement clears footprints, it does not know
/// which side of a wall the robot is on). Frame W, x-y only; walls are ObstacleKind::kWall boxes.
#include "wbl/world/distance.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::world {

/// true if the segment a-b [m, W] meets the x-y rectangle of any wall of `map` (Liang & Barsky's slab clipping:
/// exact, fixed work per wall). Tables are ignored (the arm reaches over them).
[[nodiscard]] bool crosses_a_wall(const Vec2& a, const Vec2& b, const ObstacleMap& map) noexcept;

}  // namespace wbl::world
