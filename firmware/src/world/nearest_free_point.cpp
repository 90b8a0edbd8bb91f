#include "wbl/world/detail/nearest_free_point.hpp"

#include <algorithm>

namespace wbl::world::planar {
namespace {

[[nodiscard]] bool polygon_clear(const Polygon& p, double margin, const Vec2& q, double slack) noexcept {
  const double lb = distance_lower_bound(p, q);
  if (lb >= margin - slack) return true;  // already far enough from one edge line
  if (lb < 0.0) return false;             // inside
  return signed_distance(p, q) >= margin - slack;
}

void add_piece(FreePointWorkspace& ws, const Piece& piece) noexcept {
  if (ws.count < FreePointWorkspace::kPieceCapacity) ws.pieces[static_cast<std::size_t>(ws.count++)] = piece;
}

void add_sector_pieces(const Sector& s, FreePointWorkspace& ws) noexcept {
  Piece arc{};
  arc.arc = true;
  arc.a = s.centre;
  arc.owner = 0;
  const bool full = s.half >= kPi;
  arc.start = full ? 0.0 : s.mid - s.half;
  arc.sweep = full ? 2.0 * kPi : 2.0 * s.half;
  arc.radius = s.r_hi;
  add_piece(ws, arc);
  if (s.r_lo > 0.0) {
    arc.radius = s.r_lo;
    add_piece(ws, arc);
  }
  if (!full) {
    for (const double phi : {s.mid - s.half, s.mid + s.half}) {
      Piece seg{};
      seg.owner = 0;
      seg.a = s.centre + s.r_lo * unit(phi);
      seg.b = s.centre + s.r_hi * unit(phi);
      add_piece(ws, seg);
    }
  }
}

// Boundary of { q : dist(q, p) >= margin }: the edges pushed out by the margin and, at each vertex, the arc that
// joins the two pushed edges (a point when margin = 0, then left out).
void add_polygon_pieces(const Polygon& p, double margin, int owner, FreePointWorkspace& ws) noexcept {
  const auto n = static_cast<std::size_t>(p.count);
  for (std::size_t k = 0; k < n; ++k) {
    Piece seg{};
    seg.owner = owner;
    seg.a = p.v[k] + margin * p.n[k];
    seg.b = p.v[(k + 1) % n] + margin * p.n[k];
    add_piece(ws, seg);
    if (margin > 0.0) {
      const Vec2& before = p.n[(k + n - 1) % n];
      Piece arc{};
      arc.arc = true;
      arc.owner = owner;
      arc.a = p.v[k];
      arc.radius = margin;
      arc.start = angle_of(before);
      arc.sweep = std::max(0.0, std::atan2(cross(before, p.n[k]), before.dot(p.n[k])));
      add_piece(ws, arc);
    }
  }
}

}  // namespace

bool is_free(const FreePointProblem& pr, const Vec2& q, double slack, FreePointWorkspace& ws) noexcept {
  if (!contains(pr.sector, q, slack)) return false;
  if (ws.last_violated >= 0 && ws.last_violated < pr.count) {
    const auto k = static_cast<std::size_t>(ws.last_violated);
    if (!polygon_clear(*pr.polygons[k], pr.margins[k], q, slack)) return false;
  }
  for (int i = 0; i < pr.count; ++i) {
    if (i == ws.last_violated) continue;
    const auto k = static_cast<std::size_t>(i);
    if (!polygon_clear(*pr.polygons[k], pr.margins[k], q, slack)) {
      ws.last_violated = i;
      return false;
    }
  }
  return true;
}

bool nearest_free_point(const FreePointProblem& pr, double slack, FreePointWorkspace& ws, Vec2& best,
                        double& best2) noexcept {
  bool found = false;
  const auto consider = [&](const Vec2& q) {
    const double c = (q - pr.p0).squaredNorm();
    if (c < best2 && is_free(pr, q, slack, ws)) {
      best = q;
      best2 = c;
      found = true;
    }
  };
  consider(pr.p0);
  if (found) return true;  // p0 is free: nothing is nearer

  ws.count = 0;
  add_sector_pieces(pr.sector, ws);
  for (int i = 0; i < pr.count; ++i) {
    add_polygon_pieces(*pr.polygons[static_cast<std::size_t>(i)], pr.margins[static_cast<std::size_t>(i)], i + 1, ws);
  }
  // One active constraint: feet of p0 on each piece (for arcs also the far radial point and the ends, which can be
  // the nearest point of the piece's feasible part).
  for (int i = 0; i < ws.count; ++i) {
    Piece& piece = ws.pieces[static_cast<std::size_t>(i)];
    const Vec2 foot = closest_point(piece, pr.p0);
    piece.reach2 = (foot - pr.p0).squaredNorm();
    if (piece.reach2 >= best2) continue;
    consider(foot);
    if (piece.arc) {
      const Vec2 d = pr.p0 - piece.a;
      const double dn = d.norm();
      if (dn > 0.0 && arc_contains_angle(piece, angle_of(-d), 0.0)) consider(piece.a - (piece.radius / dn) * d);
      consider(piece.a + piece.radius * unit(piece.start));
      consider(piece.a + piece.radius * unit(piece.start + piece.sweep));
    } else {
      consider(piece.a);
      consider(piece.b);
    }
  }
  // Two active constraints: crossings of pieces of different constraints, both within reach of the bound.
  std::array<Vec2, 2> pts;
  for (int i = 0; i < ws.count; ++i) {
    const Piece& p = ws.pieces[static_cast<std::size_t>(i)];
    if (p.reach2 >= best2) continue;
    for (int j = i + 1; j < ws.count; ++j) {
      const Piece& q = ws.pieces[static_cast<std::size_t>(j)];
      if (q.owner == p.owner || q.reach2 >= best2 || p.reach2 >= best2) continue;
      const int m = intersect(p, q, pts);
      for (int k = 0; k < m; ++k) consider(pts[static_cast<std::size_t>(k)]);
    }
  }
  return found;
}

}  // namespace wbl::world::planar
