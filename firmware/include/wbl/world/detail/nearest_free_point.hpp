#pragma once
// The planar subproblem of base placement at one yaw: the point nearest to p0 in
//     F = sector  minus  the union of the open sets { q : dist(q, polygon_k) < margin_k },
// solved exactly by candidates. A nearest point of F is p0 itself, or lies on F's boundary where either one
// constraint is active (then it is a foot of p0 on one boundary piece: a clamped projection on a segment, the
// radial point or an end of an arc) or two are (then it is an intersection of two pieces of different
// constraints). Every candidate is tested against all constraints; the cheapest feasible one wins.
// Pieces farther from p0 than the best cost so far cannot hold a better candidate and are skipped, so a good
// bound (the previous yaw's answer) makes most calls cheap. Fixed capacity, no allocation, bounded work.
#include <array>

#include "wbl/config.hpp"
#include "wbl/world/detail/planar.hpp"

namespace wbl::world::planar {

/// Constraints of one subproblem (the sector plus up to kObstacleCapacity + 1 polygons with margins).
struct FreePointProblem {
  static constexpr int kPolygonCapacity = kObstacleCapacity + 1;  // obstacles + the robot's own footprint
  Vec2 p0 = Vec2::Zero();
  Sector sector{};
  std::array<const Polygon*, kPolygonCapacity> polygons{};
  std::array<double, kPolygonCapacity> margins{};  ///< [m] >= 0
  int count = 0;
};

struct FreePointWorkspace {
  static constexpr int kPieceCapacity = 4 + FreePointProblem::kPolygonCapacity * 2 * Polygon::kCapacity;
  std::array<Piece, kPieceCapacity> pieces{};
  int count = 0;
  int last_violated = -1;  ///< polygon that rejected the last candidate: tested first next time
};

/// Searches F for a point cheaper than `best2` (squared distance to p0). On success overwrites best/best2 and
/// returns true; otherwise leaves them. `slack` [m] relaxes every constraint (rounding on boundaries).
bool nearest_free_point(const FreePointProblem& problem, double slack, FreePointWorkspace& ws, Vec2& best,
                        double& best2) noexcept;

/// True if q is in the sector and at least margin_k - slack from every polygon.
[[nodiscard]] bool is_free(const FreePointProblem& problem, const Vec2& q, double slack,
                           FreePointWorkspace& ws) noexcept;

}  // namespace wbl::world::planar
