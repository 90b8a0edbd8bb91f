#include "wbl/world/detail/planar.hpp"

#include <algorithm>

#include "wbl/index.hpp"

namespace wbl::world::planar {
namespace {

void finish_normals(Polygon& p) noexcept {
  for (int i = 0; i < p.count; ++i) {
    const auto k = to_index(i);
    const Vec2 e = p.v[(k + 1) % to_index(p.count)] - p.v[k];
    p.n[k] = Vec2(e.coeff(1), -e.coeff(0)).normalized();  // CCW: outward = edge turned clockwise
    p.offset[k] = p.n[k].dot(p.v[k]);
  }
}

// Index of the lowest vertex (smallest y, then smallest x): where the Minkowski merge starts.
int lowest(const std::array<Vec2, 4>& v) noexcept {
  int best = 0;
  for (int i = 1; i < 4; ++i) {
    const Vec2& a = v[to_index(i)];
    const Vec2& b = v[to_index(best)];
    if (a.coeff(1) < b.coeff(1) || (a.coeff(1) == b.coeff(1) && a.coeff(0) < b.coeff(0))) best = i;
  }
  return best;
}

void rectangle_corners(const Vec2& centre, double a, double b, const Vec2& u, std::array<Vec2, 4>& c) noexcept {
  const Vec2 w(-u.coeff(1), u.coeff(0));
  c = {centre + a * u - b * w, centre + a * u + b * w, centre - a * u + b * w, centre - a * u - b * w};  // CCW
}

[[nodiscard]] double segment_distance2(const Vec2& a, const Vec2& b, const Vec2& q) noexcept {
  const Vec2 e = b - a;
  const double l2 = e.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((q - a).dot(e) / l2, 0.0, 1.0) : 0.0;
  return (a + t * e - q).squaredNorm();
}

// Points of the circle (c, r) on the segment a + t (b - a), t in [0, 1].
int segment_circle(const Vec2& a, const Vec2& b, const Vec2& c, double r, std::array<Vec2, 2>& out) noexcept {
  const Vec2 e = b - a;
  const Vec2 f = a - c;
  const double qa = e.squaredNorm();
  if (!(qa > 0.0)) return 0;
  const double qb = f.dot(e);
  const double qc = f.squaredNorm() - r * r;
  const double disc = qb * qb - qa * qc;
  if (disc < 0.0) return 0;
  const double root = std::sqrt(disc);
  int n = 0;
  for (const double t : {(-qb - root) / qa, (-qb + root) / qa}) {
    if (t >= 0.0 && t <= 1.0) out[to_index(n++)] = a + t * e;
    if (root == 0.0) break;
  }
  return n;
}

// Largest n . u over the arc's unit directions u.
[[nodiscard]] double arc_support(const Piece& arc, const Vec2& n) noexcept {
  return arc_contains(arc, n, 0.0) ? 1.0 : std::max(n.dot(arc.from), n.dot(arc.to));
}

}  // namespace

void make_rectangle(const Vec2& centre, double a, double b, const Vec2& axis, Polygon& out) noexcept {
  std::array<Vec2, 4> c;
  rectangle_corners(centre, a, b, axis, c);
  out.count = 4;
  for (std::size_t i = 0; i < 4; ++i) out.v[i] = c[i];
  finish_normals(out);
}

void make_configuration_obstacle(const Obstacle& o, double a, double b, const Vec2& axis, Polygon& out) noexcept {
  const std::array<Vec2, 4> box{Vec2(o.x_min, o.y_min), Vec2(o.x_max, o.y_min), Vec2(o.x_max, o.y_max),
                                Vec2(o.x_min, o.y_max)};
  std::array<Vec2, 4> rect;
  rectangle_corners(Vec2::Zero(), a, b, axis, rect);
  // Minkowski sum of two convex polygons: walk both boundaries from their lowest vertices, always along the edge
  // that turns least; parallel edges (relative cross product below 1e-12) are taken together.
  const int i0 = lowest(box);
  const int j0 = lowest(rect);
  int i = 0;
  int j = 0;
  out.count = 0;
  while ((i < 4 || j < 4) && out.count < Polygon::kCapacity) {
    const Vec2& pi = box[to_index((i0 + i) % 4)];
    const Vec2& qj = rect[to_index((j0 + j) % 4)];
    out.v[to_index(out.count++)] = pi + qj;
    const Vec2 ei = box[to_index((i0 + i + 1) % 4)] - pi;
    const Vec2 ej = rect[to_index((j0 + j + 1) % 4)] - qj;
    const double c = cross(ei, ej);
    const bool parallel = std::fabs(c) <= 1e-12 * ei.norm() * ej.norm();
    const bool next_i = i < 4 && (c > 0.0 || parallel || j >= 4);
    const bool next_j = j < 4 && (c < 0.0 || parallel || i >= 4);
    i += next_i ? 1 : 0;
    j += next_j ? 1 : 0;
  }
  finish_normals(out);
}

double distance_lower_bound(const Polygon& p, const Vec2& q) noexcept {
  double m = -1e300;
  for (int i = 0; i < p.count; ++i) {
    const auto k = to_index(i);
    m = std::max(m, p.n[k].dot(q) - p.offset[k]);
  }
  return m;
}

double signed_distance(const Polygon& p, const Vec2& q) noexcept {
  const double lb = distance_lower_bound(p, q);
  if (lb <= 0.0) return lb;  // inside: the nearest edge line is the nearest boundary point
  double d2 = 1e300;
  for (int i = 0; i < p.count; ++i) {
    const auto k = to_index(i);
    if (p.n[k].dot(q) - p.offset[k] <= 0.0) continue;  // the closest point is on an edge q sees from outside
    d2 = std::min(d2, segment_distance2(p.v[k], p.v[(k + 1) % to_index(p.count)], q));
  }
  return std::sqrt(d2);
}

Piece make_segment(const Vec2& a, const Vec2& b, int owner) noexcept {
  Piece p{};
  p.a = a;
  p.b = b;
  p.lo = a.cwiseMin(b);
  p.hi = a.cwiseMax(b);
  p.owner = owner;
  return p;
}

Piece make_arc(const Vec2& centre, double radius, const Vec2& from, const Vec2& to, ArcRange range,
               int owner) noexcept {
  Piece p{};
  p.arc = true;
  p.a = centre;
  p.radius = radius;
  p.from = from;
  p.to = to;
  p.range = range;
  p.owner = owner;
  // Bounding box: the end points and every axis direction the arc passes.
  const Vec2 s = centre + radius * from;
  const Vec2 e = centre + radius * to;
  p.lo = s.cwiseMin(e);
  p.hi = s.cwiseMax(e);
  for (const Vec2& axis : {Vec2(1.0, 0.0), Vec2(-1.0, 0.0), Vec2(0.0, 1.0), Vec2(0.0, -1.0)}) {
    if (arc_contains(p, axis, 0.0)) {
      p.lo = p.lo.cwiseMin(centre + radius * axis);
      p.hi = p.hi.cwiseMax(centre + radius * axis);
    }
  }
  return p;
}

bool arc_contains(const Piece& arc, const Vec2& d, double slack) noexcept {
  if (arc.range == ArcRange::kFull) return true;
  const double eps = slack * d.norm();
  if (arc.range == ArcRange::kUpToPi) return cross(arc.from, d) >= -eps && cross(d, arc.to) >= -eps;
  return !(cross(arc.to, d) > eps && cross(d, arc.from) > eps);  // not strictly inside the (< pi) complement
}

Vec2 closest_point(const Piece& piece, const Vec2& q) noexcept {
  if (!piece.arc) {
    const Vec2 e = piece.b - piece.a;
    const double l2 = e.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((q - piece.a).dot(e) / l2, 0.0, 1.0) : 0.0;
    return piece.a + t * e;
  }
  const Vec2 d = q - piece.a;
  const double dn = d.norm();
  if (dn > 0.0 && arc_contains(piece, d, 0.0)) return piece.a + (piece.radius / dn) * d;
  const Vec2 s = piece.a + piece.radius * piece.from;
  const Vec2 e = piece.a + piece.radius * piece.to;
  return (s - q).squaredNorm() <= (e - q).squaredNorm() ? s : e;
}

int intersect(const Piece& p, const Piece& q, std::array<Vec2, 2>& out) noexcept {
  constexpr double kSlack = 1e-12;  // [rad] on arc ranges: a crossing exactly at an arc's end still counts
  if (!p.arc && !q.arc) {
    const Vec2 r = p.b - p.a;
    const Vec2 s = q.b - q.a;
    const double den = cross(r, s);
    if (den == 0.0) return 0;  // parallel: the nearest point is then a foot or an end, found elsewhere
    const Vec2 w = q.a - p.a;
    const double t = cross(w, s) / den;
    const double u = cross(w, r) / den;
    if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) return 0;
    out[0] = p.a + t * r;
    return 1;
  }
  if (p.arc != q.arc) {
    const Piece& seg = p.arc ? q : p;
    const Piece& arc = p.arc ? p : q;
    std::array<Vec2, 2> pts;
    const int m = segment_circle(seg.a, seg.b, arc.a, arc.radius, pts);
    int n = 0;
    for (int k = 0; k < m; ++k) {
      const Vec2& x = pts[to_index(k)];
      if (arc_contains(arc, x - arc.a, kSlack)) out[to_index(n++)] = x;
    }
    return n;
  }
  // Two arcs: circle-circle intersection, then both angular ranges.
  const Vec2 d = q.a - p.a;
  const double dist = d.norm();
  if (!(dist > 0.0) || dist > p.radius + q.radius || dist < std::fabs(p.radius - q.radius)) return 0;
  const double along = (dist * dist + p.radius * p.radius - q.radius * q.radius) / (2.0 * dist);
  const double h = std::sqrt(std::max(0.0, p.radius * p.radius - along * along));
  const Vec2 base = p.a + (along / dist) * d;
  const Vec2 perp(-d.coeff(1) / dist, d.coeff(0) / dist);
  int n = 0;
  for (const double sgn : {1.0, -1.0}) {
    const Vec2 x = base + sgn * h * perp;
    if (arc_contains(p, x - p.a, kSlack) && arc_contains(q, x - q.a, kSlack)) out[to_index(n++)] = x;
    if (h == 0.0) break;
  }
  return n;
}

bool contains(const Sector& s, const Vec2& q, double slack) noexcept {
  const Vec2 d = q - s.centre;
  const double rho = d.norm();
  if (rho > s.r_hi + slack || rho < s.r_lo - slack) return false;
  if (s.half >= kPi) return true;
  if (rho <= slack) return s.r_lo <= slack;
  Piece range{};
  range.arc = true;
  range.from = s.from;
  range.to = s.to;
  range.range = s.half <= 0.5 * kPi ? ArcRange::kUpToPi : ArcRange::kOverPi;
  return arc_contains(range, d, slack / rho);
}

bool inside(const Sector& s, const Polygon& p) noexcept {
  Piece range{};
  range.arc = true;
  range.from = s.from;
  range.to = s.to;
  range.range = s.half >= kPi ? ArcRange::kFull : (s.half <= 0.5 * kPi ? ArcRange::kUpToPi : ArcRange::kOverPi);
  for (int i = 0; i < p.count; ++i) {
    const auto k = to_index(i);
    const double base = p.n[k].dot(s.centre) - p.offset[k];
    const double support = arc_support(range, p.n[k]);
    if (base + s.r_hi * support > 0.0) return false;  // the outer arc leaves the edge's half-plane
    const double inner = s.r_lo > 0.0 ? base + s.r_lo * support : base;
    if (inner > 0.0) return false;
  }
  return true;
}

}  // namespace wbl::world::planar
