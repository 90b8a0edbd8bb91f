#pragma once
// Planar geometry behind base placement (internal to the world component): convex polygons, their offsets by a
// clearance, boundary pieces (segments and circular arcs) with their intersections, and the annular sector of
// base positions from which the target is in reach. Frame W, metres and radians throughout.
#include <array>
#include <cmath>
#include <cstdint>

#include "wbl/world/distance.hpp"

namespace wbl::world::planar {

inline constexpr double kPi = 3.14159265358979323846;

[[nodiscard]] inline double cross(const Vec2& a, const Vec2& b) noexcept {
  return a.coeff(0) * b.coeff(1) - a.coeff(1) * b.coeff(0);
}
[[nodiscard]] inline Vec2 unit(double angle) noexcept { return Vec2(std::cos(angle), std::sin(angle)); }
/// v turned counter-clockwise by the angle whose cosine and sine are (c, s).
[[nodiscard]] inline Vec2 turned(const Vec2& v, double c, double s) noexcept {
  return Vec2(c * v.coeff(0) - s * v.coeff(1), s * v.coeff(0) + c * v.coeff(1));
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

/// Rectangle with half sides (a, b) along `axis` (unit) and its normal, centred on `centre`.
void make_rectangle(const Vec2& centre, double a, double b, const Vec2& axis, Polygon& out) noexcept;

/// Minkowski sum of an obstacle's footprint and the base footprint with its x axis along `axis` (unit), centred on
/// the origin: the base origin is in it exactly when the footprint overlaps the obstacle, and dist(origin, sum)
/// is the footprint's distance to the obstacle (both rectangles are convex and the footprint is centrally
/// symmetric).
void make_configuration_obstacle(const Obstacle& obstacle, double a, double b, const Vec2& axis, Polygon& out) noexcept;

/// max_i (n[i] . q - offset[i]): the signed distance when q is inside, a lower bound of it outside.
[[nodiscard]] double distance_lower_bound(const Polygon& p, const Vec2& q) noexcept;
/// Exact signed distance (negative inside).
[[nodiscard]] double signed_distance(const Polygon& p, const Vec2& q) noexcept;

/// How far an arc turns from its first to its last direction.
enum class ArcRange : std::uint8_t {
  kUpToPi = 0,  ///< at most half a turn
  kOverPi,      ///< more than half a turn, less than a full one
  kFull,        ///< the whole circle
};

/// A boundary piece: the segment [a, b], or the arc of the circle (centre a, radius) that runs counter-clockwise
/// from direction `from` to direction `to` (unit vectors). lo/hi bound the piece (axis-aligned box).
struct Piece {
  bool arc = false;
  Vec2 a = Vec2::Zero();
  Vec2 b = Vec2::Zero();
  double radius = 0.0;
  Vec2 from = Vec2::UnitX();
  Vec2 to = Vec2::UnitX();
  ArcRange range = ArcRange::kUpToPi;
  Vec2 lo = Vec2::Zero();
  Vec2 hi = Vec2::Zero();
  int owner = 0;        ///< constraint the piece bounds (pieces of one constraint meet only at their ends)
  double reach2 = 0.0;  ///< squared distance of the piece from the query point (set by the solver)
};

[[nodiscard]] Piece make_segment(const Vec2& a, const Vec2& b, int owner) noexcept;
/// Arc from direction `from` counter-clockwise to `to` (unit vectors).
[[nodiscard]] Piece make_arc(const Vec2& centre, double radius, const Vec2& from, const Vec2& to, ArcRange range,
                             int owner) noexcept;
/// Is direction d (any length) within the arc's range? `slack` [rad] widens it at both ends.
[[nodiscard]] bool arc_contains(const Piece& arc, const Vec2& d, double slack) noexcept;
/// Nearest point of the piece to q.
[[nodiscard]] Vec2 closest_point(const Piece& piece, const Vec2& q) noexcept;
/// Points where two pieces meet (0..2), written to out[0..].
[[nodiscard]] int intersect(const Piece& p, const Piece& q, std::array<Vec2, 2>& out) noexcept;

/// Base positions from which the target is in reach at a fixed yaw: centre + rho * u with rho in [r_lo, r_hi] and
/// u in the arc of directions from `from` counter-clockwise to `to` (2 * half radians; half >= pi: all directions).
struct Sector {
  Vec2 centre = Vec2::Zero();
  double r_lo = 0.0;
  double r_hi = 0.0;
  Vec2 from = Vec2::UnitX();
  Vec2 to = Vec2::UnitX();
  double half = kPi;
};

[[nodiscard]] bool contains(const Sector& s, const Vec2& q, double slack) noexcept;
/// True if the whole sector lies inside the polygon (both arcs do: the sector is the union of radial segments
/// between them, and the polygon is convex). Then nothing in the sector is clear of it.
[[nodiscard]] bool inside(const Sector& s, const Polygon& p) noexcept;

}  // namespace wbl::world::planar
