#pragma once
/// @file distance.hpp
/// Signed distances between the robot and the static obstacles of an ObstacleMap, with the witness points, the
/// contact normal and the gradient a velocity damper needs (Faverjon & Tournassoud, ICRA 1987: the distance rate is
/// the normal times the velocity of the robot's witness point).
///
/// Sign convention for both queries: distance > 0 apart, < 0 penetrating (minus the penetration depth, i.e. the
/// length of the shortest translation that separates), and
///     on_robot - on_obstacle = distance * normal,   |normal| = 1, normal pointing from the obstacle to the robot.
/// Where the closest pair is unique the gradient is exact (Danskin's theorem); on ties (parallel faces, a vertex
/// equidistant from two edges) it is the gradient of one of the tied pairs.
///
/// Pure functions, no allocation, fixed work. Inputs are not validated (the map and the footprint are validated
/// once with the configuration); non-finite inputs give non-finite outputs.
#include <array>

#include <Eigen/Core>

#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::world {

using Vec2 = Eigen::Matrix<double, 2, 1>;

/// Base footprint (rectangle at the base pose) against an obstacle's footprint (its x-y rectangle; obstacles are
/// prisms standing on the floor, and the base is lower than any of them). Frame W.
struct FootprintDistance {
  double distance = 0.0;            ///< [m] signed, see the file comment
  Vec2 on_robot = Vec2::Zero();     ///< [m] W: closest (or deepest) point of the footprint
  Vec2 on_obstacle = Vec2::Zero();  ///< [m] W: closest point of the obstacle's boundary
  Vec2 normal = Vec2::UnitX();      ///< [-] W, unit, from the obstacle to the robot
  /// d distance / d (x [m], y [m], yaw [rad]) of the base pose: [normal; normal . (z x (on_robot - base))].
  BaseVec gradient = BaseVec::Zero();
};

/// Exact for two rectangles: the separating-axis test over the four face directions gives the penetration depth
/// when they overlap; when apart, the distance is the smallest of the vertex-to-rectangle distances (a closest
/// pair of two disjoint convex polygons always has a vertex of one of them).
/// @param footprint rectangle centred on the base origin, sides along B
/// @param base_pose [x m, y m, yaw rad] of B in W
[[nodiscard]] FootprintDistance footprint_distance(const Footprint& footprint, const BaseVec& base_pose,
                                                   const Obstacle& obstacle) noexcept;

/// Number of vertex pairs of two rectangles: each footprint corner against the obstacle and each obstacle corner
/// against the footprint.
inline constexpr int kFootprintVertexPairs = 8;

/// The eight vertex pairs of two rectangles that are apart, each with its own closest points, normal and gradient
/// (entries 0-3: footprint corners against the obstacle, 4-7: obstacle corners against the footprint).
/// footprint_distance() is their minimum; the minimum has a kink where two pairs tie (a footprint face parallel to
/// an obstacle face: both corners equally near), while each pair is smooth, so a set of them gives a velocity damper
/// one row per approaching corner. Returns 8, or 0 (out untouched) if the rectangles touch or overlap.
[[nodiscard]] int footprint_vertex_distances(const Footprint& footprint, const BaseVec& base_pose,
                                             const Obstacle& obstacle,
                                             std::array<FootprintDistance, kFootprintVertexPairs>& out) noexcept;

/// A point of the arm against an obstacle's solid box [x_min, x_max] x [y_min, y_max] x [0, top_z]. Frame W.
struct PointDistance {
  double distance = 0.0;            ///< [m] signed, see the file comment
  Vec3 on_obstacle = Vec3::Zero();  ///< [m] W: closest point of the box surface
  Vec3 normal = Vec3::UnitZ();      ///< [-] W, unit, from the box to the point; also d distance / d point
};

/// Outside the box: the Euclidean distance to it, i.e. the height above the top while over the footprint, the
/// horizontal distance to the footprint while below the top, and the distance to the top edge when both are
/// positive (so a hand passing over a table's edge above its top is not blocked). Inside: minus the depth to the
/// nearest of the top and the four sides (the floor is no way out).
[[nodiscard]] PointDistance point_distance(const Vec3& point, const Obstacle& obstacle) noexcept;

}  // namespace wbl::world
