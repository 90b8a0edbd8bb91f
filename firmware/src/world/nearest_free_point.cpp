#include "wbl/world/detail/nearest_free_point.hpp"

#include <algorithm>

#include "wbl/index.hpp"

namespace wbl::world::planar {
namespace {

[[nodiscard]] bool polygon_clear(const Polygon& p, double margin, const Vec2& q, double slack) noexcept {
  const double lb = distance_lower_bound(p, q);
  if (lb >= margin - slack) return true;  // already far enough from one edge line
  if (lb < 0.0) return false;             // inside
  return signed_distance(p, q) >= margin - slack;
}

void add_piece(FreePointWorkspace& ws, const Piece& piece) noexcept {
  if (ws.count < FreePointWorkspace::kPieceCapacity) ws.pieces[to_index(ws.count++)] = piece;
}

void add_sector_pieces(const Sector& s, FreePointWorkspace& ws) noexcept {
  const bool full = s.half >= kPi;
  const ArcRange range = full ? ArcRange::kFull : (s.half <= 0.5 * kPi ? ArcRange::kUpToPi : ArcRange::kOverPi);
  add_piece(ws, make_arc(s.centre, s.r_hi, s.from, s.to, range, 0));
  if (s.r_lo > 0.0) add_piece(ws, make_arc(s.centre, s.r_lo, s.from, s.to, range, 0));
  if (!full) {
    add_piece(ws, make_segment(s.centre + s.r_lo * s.from, s.centre + s.r_hi * s.from, 0));
    add_piece(ws, make_segment(s.centre + s.r_lo * s.to, s.centre + s.r_hi * s.to, 0));
  }
}

// Boundary of { q : dist(q, p) >= margin }: the edges pushed out by the margin and, at each vertex, the arc (less
// than half a turn: the polygon is convex) that joins the two pushed edges; with margin 0 the arcs are points.
void add_polygon_pieces(const Polygon& p, double margin, int owner, FreePointWorkspace& ws) noexcept {
  const auto n = to_index(p.count);
  for (std::size_t k = 0; k < n; ++k) {
    add_piece(ws, make_segment(p.v[k] + margin * p.n[k], p.v[(k + 1) % n] + margin * p.n[k], owner));
    if (margin > 0.0) add_piece(ws, make_arc(p.v[k], margin, p.n[(k + n - 1) % n], p.n[k], ArcRange::kUpToPi, owner));
  }
}

[[nodiscard]] bool boxes_overlap(const Piece& p, const Piece& q) noexcept {
  constexpr double kSlack = 1e-9;  // [m] crossings at a box edge still count
  return p.lo.coeff(0) <= q.hi.coeff(0) + kSlack && q.lo.coeff(0) <= p.hi.coeff(0) + kSlack &&
         p.lo.coeff(1) <= q.hi.coeff(1) + kSlack && q.lo.coeff(1) <= p.hi.coeff(1) + kSlack;
}

}  // namespace

bool is_free(const FreePointProblem& pr, const Vec2& q, double slack, FreePointWorkspace& ws) noexcept {
  if (!contains(pr.sector, q, slack)) return false;
  if (ws.last_violated >= 0 && ws.last_violated < pr.count) {
    const auto k = to_index(ws.last_violated);
    if (!polygon_clear(*pr.polygons[k], pr.margins[k], q, slack)) return false;
  }
  for (int i = 0; i < pr.count; ++i) {
    if (i == ws.last_violated) continue;
    const auto k = to_index(i);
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
  if (found) return true;               // p0 is free: nothing is nearer
  for (int i = 0; i < pr.count; ++i) {  // the whole sector inside one obstacle: nothing is free
    if (inside(pr.sector, *pr.polygons[to_index(i)])) return false;
  }

  ws.count = 0;
  add_sector_pieces(pr.sector, ws);
  // Every free point is in the sector: nothing cheaper than the sector's own distance from p0, and no piece
  // outside the sector's bounding box can carry a free point.
  const int sector_pieces = ws.count;
  double sector2 = contains(pr.sector, pr.p0, 0.0) ? 0.0 : 1e300;
  Vec2 lo = ws.pieces[0].lo;
  Vec2 hi = ws.pieces[0].hi;
  for (int i = 0; i < sector_pieces; ++i) {
    const Piece& piece = ws.pieces[to_index(i)];
    sector2 = std::min(sector2, (closest_point(piece, pr.p0) - pr.p0).squaredNorm());
    lo = lo.cwiseMin(piece.lo);
    hi = hi.cwiseMax(piece.hi);
  }
  if (sector2 >= best2) return false;
  Piece sector_box{};
  sector_box.lo = lo;
  sector_box.hi = hi;
  for (int i = 0; i < pr.count; ++i) {
    const int first = ws.count;
    add_polygon_pieces(*pr.polygons[to_index(i)], pr.margins[to_index(i)], i + 1, ws);
    int kept = first;
    for (int k = first; k < ws.count; ++k) {
      if (boxes_overlap(ws.pieces[to_index(k)], sector_box)) {
        ws.pieces[to_index(kept++)] = ws.pieces[to_index(k)];
      }
    }
    ws.count = kept;
  }
  // One active constraint: feet of p0 on each piece (for arcs also the far radial point and the ends, which can be
  // the nearest point of the piece's feasible part).
  for (int i = 0; i < ws.count; ++i) {
    Piece& piece = ws.pieces[to_index(i)];
    const Vec2 foot = closest_point(piece, pr.p0);
    piece.reach2 = (foot - pr.p0).squaredNorm();
    if (piece.reach2 >= best2) continue;
    consider(foot);
    if (piece.arc) {
      const Vec2 d = pr.p0 - piece.a;
      const double dn = d.norm();
      if (dn > 0.0 && arc_contains(piece, -d, 0.0)) consider(piece.a - (piece.radius / dn) * d);
      consider(piece.a + piece.radius * piece.from);
      consider(piece.a + piece.radius * piece.to);
    } else {
      consider(piece.a);
      consider(piece.b);
    }
  }
  // Two active constraints: crossings of pieces of different constraints, both within reach of the bound.
  std::array<Vec2, 2> pts;
  for (int i = 0; i < ws.count; ++i) {
    const Piece& p = ws.pieces[to_index(i)];
    if (p.reach2 >= best2) continue;
    for (int j = i + 1; j < ws.count; ++j) {
      const Piece& q = ws.pieces[to_index(j)];
      if (q.owner == p.owner || q.reach2 >= best2 || p.reach2 >= best2 || !boxes_overlap(p, q)) continue;
      const int m = intersect(p, q, pts);
      for (int k = 0; k < m; ++k) consider(pts[to_index(k)]);
    }
  }
  return found;
}

}  // namespace wbl::world::planar
