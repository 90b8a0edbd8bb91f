#pragma once
// Planar geometry behind base placement (internal to the world component): convex polygons, their offsets by a
// clearance, boundary pieces (segments and circular arcs) with their intersections, and the annular sector of
// base positions from which the target is in reach. Frame W, metres and radians throughout.
#include <array>
#include <cmath>

#include "wbl/world/distance.hpp"

namespace wbl::world::planar {

inline constexpr double kPi = 3.14159265358979323846;

[[nodiscard]] inline double cross(const Vec2& a, const Vec2& b) noexcept {
  return a.coeff(0) * b.coeff(1) - a.coeff(1) * b.coeff(0);
}
[[nodiscard]] inline Vec2 unit(double angle) noexcept { return Vec2(std::cos(angle), std::sin(angle)); }
[[nodiscard]] inline double angle_of(const Vec2& v) noexcept { return std::atan2(v.coeff(1), v.coeff(0)); }
/// Angle in [0, 2 pi).
[[nodiscard]] inline double positive_angle(double a) noexcept {
  double r = std::fmod(a, 2.0 * kPi);
  if (r < 0.0) r += 2.0 * kPi;
  return r;
}

/// Convex polygon, vertices counter-clockwise; edge i runs from v[i] to v[i+1] with outward unit normal n[i] and
/// offset[i] = n[i] . v[i], so the polygon is { q : n[i] . q <= offset[i] for all i }.
struct Polygon {
  static constexpr int kCapacity = 8;  // box (+) rectangle: at most 4 + 4 edges
  std::array<Vec2, kCapacity> v{};
  std::array<Vec2, kCapacity> n{};
  std::array<double, kCapacity> offset{};
  int count = 0;
};

/// Rectangle with half sides (a, b) along (cos yaw, sin yaw) and its normal, centred on `centre`.
void make_rectangle(const Vec2& centre, double a, double b, double yaw, Polygon& out) noexcept;

/// Minkowski sum of an obstacle's footprint and the base footprint at `yaw` centred on the origin: the base
/// origin is in it exactly when the footprint overlaps the obstacle, and dist(origin, sum) is the footprint's
/// distance to the obstacle (both rectangles are convex and the footprint is centrally symmetric).
void make_configuration_obstacle(const Obstacle& obstacle, double a, double b, double yaw, Polygon& out) noexcept;

/// max_i (n[i] . q - offset[i]): the signed distance when q is inside, a lower bound of it outside.
[[nodiscard]] double distance_lower_bound(const Polygon& p, const Vec2& q) noexcept;
/// Exact signed distance (negative inside).
[[nodiscard]] double signed_distance(const Polygon& p, const Vec2& q) noexcept;

/// A boundary piece: segment [a, b] or the arc of the circle (centre, radius) from angle `start` through `sweep`
/// counter-clockwise (sweep in [0, 2 pi]).
struct Piece {
  bool arc = false;
  Vec2 a = Vec2::Zero();       ///< segment start / arc centre
  Vec2 b = Vec2::Zero();       ///< segment end
  double radius = 0.0;
  double start = 0.0;
  double sweep = 0.0;
  int owner = 0;               ///< constraint the piece bounds (pieces of one constraint do not intersect usefully)
  double reach2 = 0.0;         ///< squared distance of the piece from the query point (set by the solver)
};

[[nodiscard]] bool arc_contains_angle(const Piece& arc, double angle, double slack) noexcept;
/// Nearest point of the piece to q.
[[nodiscard]] Vec2 closest_point(const Piece& piece, const Vec2& q) noexcept;
/// Points where two pieces meet (0..2), written to out[0..].
[[nodiscard]] int intersect(const Piece& p, const Piece& q, std::array<Vec2, 2>& out) noexcept;

/// Base positions from which the target is in reach at a fixed yaw: centre + rho * unit(phi) with rho in
/// [r_lo, r_hi] and |wrap(phi - mid)| <= half (half >= pi: the whole annulus).
struct Sector {
  Vec2 centre = Vec2::Zero();
  double r_lo = 0.0;
  double r_hi = 0.0;
  double mid = 0.0;
  double half = kPi;
};

[[nodiscard]] bool contains(const Sector& s, const Vec2& q, double slack) noexcept;

}  // namespace wbl::world::planar
