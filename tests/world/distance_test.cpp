// Signed distances of world/distance.hpp against independent oracles: the support-function (separating direction)
// form of the signed distance between two convex sets, sampled densely over directions and refined, for the
// footprint; the five faces of the box as rectangles for points; one-sided finite differences for the gradients.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

#include "alloc_guard.hpp"
#include "slow_target.hpp"
#include "wbl/world/distance.hpp"

namespace {

using wbl::BaseVec;
using wbl::Vec3;
using wbl::world::Footprint;
using wbl::world::Obstacle;
using wbl::world::ObstacleKind;
using wbl::world::Vec2;
namespace world = wbl::world;

constexpr std::uint64_t kDistanceSeed = 0x5EED'0B57'0001ULL;
constexpr int kOracleCases = wbl::test::kSlowTarget ? 200 : 1000;  // qemu, sanitizers: fewer oracle cases
constexpr int kGradientCases = wbl::test::kSlowTarget ? 4000 : 20000;

struct Corners {
  std::array<Vec2, 4> robot;
  std::array<Vec2, 4> box;
};

Corners corners(const Footprint& f, const BaseVec& pose, const Obstacle& o) {
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  const Vec2 u(c, s), v(-s, c), p(pose[0], pose[1]);
  const double a = 0.5 * f.length, b = 0.5 * f.width;
  return Corners{{p + a * u + b * v, p - a * u + b * v, p - a * u - b * v, p + a * u - b * v},
                 {Vec2(o.x_min, o.y_min), Vec2(o.x_max, o.y_min), Vec2(o.x_max, o.y_max), Vec2(o.x_min, o.y_max)}};
}

// Gap along direction d between the robot (on the +d side) and the obstacle: min_robot d.x - max_box d.x. For two
// convex sets the signed distance is the largest gap over all directions (apart: separating hyperplane theorem;
// overlapping: minus the smallest overlap, the minimum translation distance), attained at the normal.
long double gap(const Corners& k, long double angle) {
  const long double dx = std::cos(angle), dy = std::sin(angle);
  long double lo = 1e300L, hi = -1e300L;
  for (const Vec2& r : k.robot) lo = std::min(lo, dx * r[0] + dy * r[1]);
  for (const Vec2& o : k.box) hi = std::max(hi, dx * o[0] + dy * o[1]);
  return lo - hi;
}

struct OracleAnswer {
  long double distance;
  long double angle;
};

OracleAnswer oracle_distance(const Corners& k) {
  constexpr int kCoarse = 1440;
  std::array<std::pair<long double, int>, kCoarse> g;
  for (int i = 0; i < kCoarse; ++i) g[i] = {gap(k, 2.0L * M_PI * i / kCoarse), i};
  std::partial_sort(g.begin(), g.begin() + 4, g.end(), [](auto& a, auto& b) { return a.first > b.first; });
  OracleAnswer best{-1e300L, 0.0L};
  for (int t = 0; t < 4; ++t) {  // golden-section refinement around the four best coarse directions
    long double lo = 2.0L * M_PI * (g[t].second - 1) / kCoarse, hi = 2.0L * M_PI * (g[t].second + 1) / kCoarse;
    const long double r = 0.6180339887498948482L;
    for (int it = 0; it < 100; ++it) {
      const long double m1 = hi - r * (hi - lo), m2 = lo + r * (hi - lo);
      if (gap(k, m1) > gap(k, m2)) hi = m2; else lo = m1;
    }
    const long double a = 0.5L * (lo + hi);
    if (gap(k, a) > best.distance) best = {gap(k, a), a};
  }
  return best;
}

Obstacle random_box(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> c(-1.0, 1.0), s(0.05, 1.5);
  const double cx = c(rng), cy = c(rng), hx = s(rng), hy = s(rng);
  return Obstacle{cx - hx, cx + hx, cy - hy, cy + hy, 0.723, ObstacleKind::kTable};
}

BaseVec random_pose(std::mt19937_64& rng, double spread) {
  std::uniform_real_distribution<double> p(-spread, spread), y(-4.0, 4.0);
  return BaseVec(p(rng), p(rng), y(rng));
}

// Is q on the boundary of the axis-aligned box (within tol)?
bool on_box_boundary(const Obstacle& o, const Vec2& q, double tol) {
  const bool inside = q[0] >= o.x_min - tol && q[0] <= o.x_max + tol && q[1] >= o.y_min - tol && q[1] <= o.y_max + tol;
  const double edge = std::min({std::fabs(q[0] - o.x_min), std::fabs(q[0] - o.x_max), std::fabs(q[1] - o.y_min),
                                std::fabs(q[1] - o.y_max)});
  return inside && edge <= tol;
}

// q in the footprint rectangle (within tol), and how far from its boundary.
double footprint_depth(const Footprint& f, const BaseVec& pose, const Vec2& q) {
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  const Vec2 d = q - Vec2(pose[0], pose[1]);
  const double u = c * d[0] + s * d[1], v = -s * d[0] + c * d[1];
  return std::max(std::fabs(u) - 0.5 * f.length, std::fabs(v) - 0.5 * f.width);  // <= 0 inside, 0 on boundary
}

TEST(FootprintDistance, MatchesTheSupportFunctionOracleApartAndPenetrating) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kDistanceSeed));
  std::mt19937_64 rng(kDistanceSeed);
  std::uniform_real_distribution<double> side(0.2, 1.2);
  double max_err = 0.0, max_normal_err = 0.0, max_witness_err = 0.0;
  int apart = 0, overlapping = 0;
  for (int k = 0; k < kOracleCases; ++k) {
    const Footprint f{side(rng), side(rng)};
    const Obstacle o = random_box(rng);
    const BaseVec pose = random_pose(rng, 2.5);
    const world::FootprintDistance d = world::footprint_distance(f, pose, o);
    const Corners kc = corners(f, pose, o);
    const OracleAnswer want = oracle_distance(kc);
    const double err = std::fabs(d.distance - static_cast<double>(want.distance));
    max_err = std::max(max_err, err);
    ASSERT_LT(err, 1e-9) << "case " << k << " distance " << d.distance << " oracle "
                         << static_cast<double>(want.distance);
    (d.distance > 0 ? apart : overlapping)++;
    // Witnesses: on_robot - on_obstacle = distance * normal; on_obstacle on the box boundary; on_robot on the
    // footprint's boundary when apart, inside the box when penetrating.
    max_witness_err = std::max(max_witness_err, (d.on_robot - d.on_obstacle - d.distance * d.normal).norm());
    EXPECT_NEAR(d.normal.norm(), 1.0, 1e-12);
    EXPECT_TRUE(on_box_boundary(o, d.on_obstacle, 1e-9)) << "case " << k;
    EXPECT_LE(footprint_depth(f, pose, d.on_robot), 1e-9) << "case " << k;
    if (d.distance > 0) {
      EXPECT_NEAR(footprint_depth(f, pose, d.on_robot), 0.0, 1e-9) << "case " << k;
    }
    // Normal: the oracle's best direction, unless the optimum is flat (parallel faces: a range of directions).
    const Vec2 n_oracle(std::cos(static_cast<double>(want.angle)), std::sin(static_cast<double>(want.angle)));
    const double flat = std::fabs(static_cast<double>(gap(kc, want.angle + 1e-4L) + gap(kc, want.angle - 1e-4L) -
                                                      2 * want.distance));
    if (flat > 1e-10) max_normal_err = std::max(max_normal_err, (d.normal - n_oracle).norm());
  }
  std::printf("%d cases (%d apart, %d overlapping): max |distance error| %.2e m, max normal error %.2e, max "
              "witness residual %.2e m\n", kOracleCases, apart, overlapping, max_err, max_normal_err, max_witness_err);
  EXPECT_GT(apart, kOracleCases / 7);
  EXPECT_GT(overlapping, kOracleCases / 7);
  EXPECT_LT(max_normal_err, 1e-5);
  EXPECT_LT(max_witness_err, 1e-12);
}

constexpr double kHc = 1e-6;  // central differences
constexpr double kH1 = 1e-8;  // one-sided quotients (kink detection)

// Central difference; near a kink closer than kHc the shorter step kH1 is the one that sees the smooth side.
template <class F>
double central_error(F f, double x0, double analytic) {
  const double wide = (f(x0 + kHc) - f(x0 - kHc)) / (2 * kHc);
  const double narrow = (f(x0 + kH1) - f(x0 - kH1)) / (2 * kH1);
  return std::min(std::fabs(analytic - wide), std::fabs(analytic - narrow));
}
template <class F>
bool kink(F f, double x0) {
  return std::fabs((f(x0 + kH1) - f(x0)) / kH1 - (f(x0) - f(x0 - kH1)) / kH1) > 1e-6;
}

BaseVec moved(const BaseVec& pose, int j, double x) {
  BaseVec p = pose;
  p[j] = x;
  return p;
}

TEST(FootprintDistance, GradientMatchesFiniteDifferencesAndATiedPairAtKinks) {
  std::mt19937_64 rng(kDistanceSeed + 1);
  std::uniform_real_distribution<double> side(0.2, 1.2);
  double max_err = 0.0;
  int smooth = 0, kinks_apart = 0, kinks_overlapping = 0;
  for (int k = 0; k < kGradientCases; ++k) {
    const Footprint f{side(rng), side(rng)};
    const Obstacle o = random_box(rng);
    BaseVec pose = random_pose(rng, 2.5);
    if (k % 5 == 0) pose[2] = 0.5 * M_PI * (k % 4);  // faces parallel to the box's: ties between corners
    const world::FootprintDistance d = world::footprint_distance(f, pose, o);
    for (int j = 0; j < 3; ++j) {
      const auto dist = [&](double x) { return world::footprint_distance(f, moved(pose, j, x), o).distance; };
      if (!kink(dist, pose[j])) {
        ++smooth;
        const double e = central_error(dist, pose[j], d.gradient[j]);
        max_err = std::max(max_err, e);
        EXPECT_LT(e, 1e-5) << "case " << k << " coordinate " << j;
        continue;
      }
      if (d.distance <= 0) {  // separating-axis tie: the gradient of one tied face (not checked here)
        ++kinks_overlapping;
        continue;
      }
      // Apart: the gradient is the derivative of one of the tied vertex pairs (each smooth on its own).
      ++kinks_apart;
      std::array<world::FootprintDistance, world::kFootprintVertexPairs> pairs;
      ASSERT_EQ(world::footprint_vertex_distances(f, pose, o, pairs), world::kFootprintVertexPairs);
      double e = 1e300;
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        if (pairs[i].distance > d.distance + 1e-12) continue;
        const auto pair_dist = [&](double x) {
          std::array<world::FootprintDistance, world::kFootprintVertexPairs> q;
          (void)world::footprint_vertex_distances(f, moved(pose, j, x), o, q);
          return q[i].distance;
        };
        e = std::min(e, central_error(pair_dist, pose[j], d.gradient[j]));
      }
      max_err = std::max(max_err, e);
      EXPECT_LT(e, 1e-5) << "case " << k << " coordinate " << j;
    }
  }
  std::printf("%d cases x 3 coordinates: %d smooth, %d kinks apart, %d kinks overlapping; max gradient error "
              "%.2e\n", kGradientCases, smooth, kinks_apart, kinks_overlapping, max_err);
  EXPECT_GT(kinks_apart, kGradientCases / 200);  // the tie cases were exercised
}

TEST(FootprintVertexDistances, MinimumIsTheFootprintDistanceAndEachPairHasItsOwnGradient) {
  std::mt19937_64 rng(kDistanceSeed + 3);
  std::uniform_real_distribution<double> side(0.2, 1.2);
  double max_err = 0.0;
  int apart = 0;
  for (int k = 0; k < kGradientCases / 4; ++k) {
    const Footprint f{side(rng), side(rng)};
    const Obstacle o = random_box(rng);
    const BaseVec pose = random_pose(rng, 3.0);
    std::array<world::FootprintDistance, world::kFootprintVertexPairs> pairs;
    const int n = world::footprint_vertex_distances(f, pose, o, pairs);
    const world::FootprintDistance d = world::footprint_distance(f, pose, o);
    if (d.distance <= 0) {
      EXPECT_EQ(n, 0);
      continue;
    }
    ++apart;
    ASSERT_EQ(n, world::kFootprintVertexPairs);
    double m = 1e300;
    for (const auto& p : pairs) {
      m = std::min(m, p.distance);
      EXPECT_LT((p.on_robot - p.on_obstacle - p.distance * p.normal).norm(), 1e-12);
    }
    EXPECT_EQ(m, d.distance);
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      for (int j = 0; j < 3; ++j) {
        const auto pair_dist = [&](double x) {
          std::array<world::FootprintDistance, world::kFootprintVertexPairs> q;
          (void)world::footprint_vertex_distances(f, moved(pose, j, x), o, q);
          return q[i].distance;
        };
        if (kink(pair_dist, pose[j])) continue;  // a corner exactly at a box corner's projection boundary
        const double e = central_error(pair_dist, pose[j], pairs[i].gradient[j]);
        max_err = std::max(max_err, e);
        EXPECT_LT(e, 1e-5);
      }
    }
  }
  std::printf("%d separated cases x 8 pairs x 3 coordinates: max gradient error %.2e\n", apart, max_err);
  EXPECT_GT(apart, kGradientCases / 10);
}

// Oracle for points: the box's top and four sides as 3-D rectangles (the floor is no way out).
double point_oracle(const Vec3& p, const Obstacle& o, Vec3& normal) {
  struct Face {
    Vec3 centre, n, u, v;
    double hu, hv;
  };
  const double cx = 0.5 * (o.x_min + o.x_max), cy = 0.5 * (o.y_min + o.y_max), hx = 0.5 * (o.x_max - o.x_min),
               hy = 0.5 * (o.y_max - o.y_min), hz = 0.5 * o.top_z;
  const std::array<Face, 5> faces{{{Vec3(cx, cy, o.top_z), Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), hx, hy},
                                   {Vec3(o.x_min, cy, hz), -Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), hy, hz},
                                   {Vec3(o.x_max, cy, hz), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ(), hy, hz},
                                   {Vec3(cx, o.y_min, hz), -Vec3::UnitY(), Vec3::UnitX(), Vec3::UnitZ(), hx, hz},
                                   {Vec3(cx, o.y_max, hz), Vec3::UnitY(), Vec3::UnitX(), Vec3::UnitZ(), hx, hz}}};
  const bool inside = p[0] >= o.x_min && p[0] <= o.x_max && p[1] >= o.y_min && p[1] <= o.y_max && p[2] <= o.top_z;
  double best = 1e300;
  for (const Face& f : faces) {
    const Vec3 d = p - f.centre;
    const double du = std::clamp(d.dot(f.u), -f.hu, f.hu), dv = std::clamp(d.dot(f.v), -f.hv, f.hv);
    const Vec3 q = f.centre + du * f.u + dv * f.v;
    const double dist = (p - q).norm();
    if (dist < best) {
      best = dist;
      normal = inside ? f.n : Vec3((p - q) / dist);
    }
  }
  return inside ? -best : best;
}

TEST(PointDistance, MatchesTheFiveFaceOracleAndItsGradient) {
  std::mt19937_64 rng(kDistanceSeed + 2);
  std::uniform_real_distribution<double> u(-2.0, 2.0), z(0.0, 1.5);
  double max_err = 0.0, max_grad = 0.0;
  int inside = 0, kinks = 0;
  for (int k = 0; k < 50000; ++k) {
    const Obstacle o = random_box(rng);
    const Vec3 p(u(rng), u(rng), z(rng));
    const world::PointDistance d = world::point_distance(p, o);
    Vec3 n = Vec3::Zero();
    const double want = point_oracle(p, o, n);
    max_err = std::max(max_err, std::fabs(d.distance - want));
    ASSERT_NEAR(d.distance, want, 1e-12) << "case " << k;
    EXPECT_LT((p - d.on_obstacle - d.distance * d.normal).norm(), 1e-12);
    if (want > 1e-6 || want < -1e-6) {
      EXPECT_LT((d.normal - n).norm(), 1e-9) << "case " << k;
    }
    if (d.distance < 0) ++inside;
    for (int j = 0; j < 3; ++j) {
      const auto dist = [&](double x) {
        Vec3 q = p;
        q[j] = x;
        return world::point_distance(q, o).distance;
      };
      if (kink(dist, p[j])) {
        ++kinks;
        continue;
      }
      const double e = central_error(dist, p[j], d.normal[j]);
      max_grad = std::max(max_grad, e);
      EXPECT_LT(e, 1e-6);
    }
  }
  std::printf("50000 points (%d inside): max |distance error| %.2e m, max gradient error %.2e (%d kinks)\n", inside,
              max_err, max_grad, kinks);
  EXPECT_GT(inside, 2000);
}

TEST(PointDistance, IsTheHeightAboveTheTopOverTheFootprintAndPassesOverTheEdge) {
  const Obstacle table{3.40, 4.20, -0.30, 1.60, 0.723, ObstacleKind::kTable};
  EXPECT_NEAR(world::point_distance(Vec3(3.8, 0.5, 0.93), table).distance, 0.93 - 0.723, 1e-15);
  EXPECT_NEAR(world::point_distance(Vec3(3.3, 0.5, 0.5), table).distance, 0.1, 1e-15);  // beside, below the top
  // Above the top level just outside the edge: distance to the edge, never less than the height above the top.
  const world::PointDistance e = world::point_distance(Vec3(3.39, 0.5, 0.823), table);
  EXPECT_NEAR(e.distance, std::hypot(0.01, 0.1), 1e-15);
  EXPECT_NEAR(world::point_distance(Vec3(3.8, 0.5, 0.70), table).distance, 0.70 - 0.723, 1e-15);  // in the top
}

TEST(Distances, DoNotAllocate) {
  const Footprint f{};
  const Obstacle o{3.40, 4.20, -0.30, 1.60, 0.723, ObstacleKind::kTable};
  double sum = 0.0;
  wbl::test::AllocGuard guard;
  for (int k = 0; k < 1000; ++k) {
    sum += world::footprint_distance(f, BaseVec(3.0 + 1e-3 * k, 0.2, 0.01 * k), o).distance;
    sum += world::point_distance(Vec3(3.0 + 1e-3 * k, 0.5, 0.8), o).distance;
  }
  guard.disarm();
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

}  // namespace
