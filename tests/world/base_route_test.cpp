// Base routes around the tables (world/base_route.hpp). Oracle: every sequence of at most two corners of the one
// table, each leg checked for clearance by dense sampling (an independent test of the same rule), the shortest clear
// one taken.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "wbl/world/base_route.hpp"

namespace wbl::world {
namespace {

BaseRoutePlanner planner() {
  BaseRoutePlanner p;
  EXPECT_EQ(p.configure(BaseRouteConfig{}), Status::kOk);
  return p;
}

// [m] L-infinity distance from p to the box's rectangle (the planner grows boxes with square corners).
double linf_distance(const Vec2& p, const Obstacle& b) {
  const double dx = std::max({b.x_min - p.x(), 0.0, p.x() - b.x_max});
  const double dy = std::max({b.y_min - p.y(), 0.0, p.y() - b.y_max});
  return std::max(dx, dy);
}

// The rule by sampling: every point of a-b is at least r from every box, r relaxed to the ends' own distances.
bool sampled_clear(const Vec2& a, const Vec2& b, const ObstacleMap& map, double r) {
  for (int i = 0; i < map.count; ++i) {
    const Obstacle& box = map.boxes[static_cast<std::size_t>(i)];
    const double ra = std::min({r, linf_distance(a, box), linf_distance(b, box)});
    const int n = std::max(2, static_cast<int>((b - a).norm() / 1e-3));
    for (int k = 1; k < n; ++k) {
      if (linf_distance(a + (b - a) * (double(k) / n), box) < ra - 1e-6) return false;
    }
  }
  return true;
}

struct OracleRoute {
  double length = 1e300;
  int corners = -1;
};

OracleRoute oracle(const Vec2& from, const Vec2& to, const ObstacleMap& map, double pass, double corner) {
  const Obstacle& t = map.boxes[0];
  std::vector<Vec2> c{{t.x_min - corner, t.y_min - corner},
                      {t.x_max + corner, t.y_min - corner},
                      {t.x_max + corner, t.y_max + corner},
                      {t.x_min - corner, t.y_max + corner}};
  OracleRoute best;
  auto consider = [&](const std::vector<Vec2>& path) {
    double len = 0.0;
    for (std::size_t k = 0; k + 1 < path.size(); ++k) {
      if (!sampled_clear(path[k], path[k + 1], map, pass)) return;
      len += (path[k + 1] - path[k]).norm();
    }
    if (len < best.length - 1e-12) best = OracleRoute{len, static_cast<int>(path.size()) - 2};
  };
  consider({from, to});
  if (best.corners == 0) return best;
  for (const Vec2& a : c) {
    consider({from, a, to});
    for (const Vec2& b : c) {
      if (&a != &b) consider({from, a, b, to});
    }
  }
  return best;
}

TEST(BaseRoute, StraightLineWhenNothingIsInTheWay) {
  BaseRoutePlanner p = planner();
  BaseRoute r;
  ASSERT_EQ(p.plan(Vec2(0.0, 0.0), Vec2(2.9, 0.4), paper_lab(), r), Status::kOk);
  EXPECT_EQ(r.count, 0);
  EXPECT_NEAR(r.length, std::hypot(2.9, 0.4), 1e-12);
}

TEST(BaseRoute, GoesAroundTheTableToItsFarSide) {
  BaseRoutePlanner p = planner();
  const ObstacleMap map = paper_lab();
  BaseRoute r;
  const Vec2 from(2.9, 0.4), to(4.65, 0.6);
  ASSERT_EQ(p.plan(from, to, map, r), Status::kOk);
  ASSERT_EQ(r.count, 2);
  // Around the nearer short end (y = -0.30): both corners below the table.
  EXPECT_LT(r.corners[0].y(), -0.30);
  EXPECT_LT(r.corners[1].y(), -0.30);
  const OracleRoute o = oracle(from, to, map, p.pass_radius(), p.corner_radius());
  EXPECT_EQ(r.count, o.corners);
  EXPECT_NEAR(r.length, o.length, 1e-9);
}

TEST(BaseRoute, LeavesATableItIsPressedAgainst) {
  BaseRoutePlanner p = planner();
  BaseRoute r;
  // Base centre 0.25 m from the table's near edge: nearer than the pass radius.
  ASSERT_LT(0.25, p.pass_radius());
  ASSERT_EQ(p.plan(Vec2(3.15, 0.4), Vec2(4.65, 0.6), paper_lab(), r), Status::kOk);
  EXPECT_EQ(r.count, 2);
}

TEST(BaseRoute, MatchesTheCornerSequenceOracleOnSeededRandomPairs) {
  BaseRoutePlanner p = planner();
  const ObstacleMap map = paper_lab();
  std::mt19937_64 rng(20261225);
  std::uniform_real_distribution<double> ux(-1.0, 5.0), uy(-2.0, 3.0);
  const Obstacle& table = map.boxes[0];
  int routed = 0;
  for (int i = 0; i < 300; ++i) {
    Vec2 a(ux(rng), uy(rng)), b(ux(rng), uy(rng));
    if (linf_distance(a, table) < p.pass_radius() || linf_distance(b, table) < p.pass_radius()) continue;
    BaseRoute r;
    ASSERT_EQ(p.plan(a, b, map, r), Status::kOk) << a.transpose() << " -> " << b.transpose();
    const OracleRoute o = oracle(a, b, map, p.pass_radius(), p.corner_radius());
    ASSERT_GE(o.corners, 0);
    EXPECT_EQ(r.count, o.corners) << a.transpose() << " -> " << b.transpose();
    EXPECT_NEAR(r.length, o.length, 1e-9) << a.transpose() << " -> " << b.transpose();
    routed += r.count > 0 ? 1 : 0;
  }
  EXPECT_GT(routed, 20);  // the sample does exercise routes
}

TEST(BaseRoute, RefusesAPointWalledIn) {
  BaseRoutePlanner p = planner();
  ObstacleMap map = paper_lab();
  // A closed pen of walls around (0, -1.5).
  map.boxes[static_cast<std::size_t>(map.count++)] = Obstacle{-1.0, 1.0, -2.3, -2.1, 2.5, ObstacleKind::kWall};
  map.boxes[static_cast<std::size_t>(map.count++)] = Obstacle{-1.0, 1.0, -0.9, -0.7, 2.5, ObstacleKind::kWall};
  map.boxes[static_cast<std::size_t>(map.count++)] = Obstacle{-1.0, -0.8, -2.3, -0.7, 2.5, ObstacleKind::kWall};
  map.boxes[static_cast<std::size_t>(map.count++)] = Obstacle{0.8, 1.0, -2.3, -0.7, 2.5, ObstacleKind::kWall};
  BaseRoute r;
  EXPECT_EQ(p.plan(Vec2(0.0, 0.5), Vec2(0.0, -1.5), map, r), Status::kOutOfDomain);
  EXPECT_EQ(r.count, -1);
}

TEST(BaseRoute, RejectsBadInputAndAnUnconfiguredPlanner) {
  BaseRoutePlanner fresh;
  BaseRoute r;
  r.count = 7;
  EXPECT_EQ(fresh.plan(Vec2(0, 0), Vec2(1, 1), paper_lab(), r), Status::kNotInitialized);
  BaseRoutePlanner p = planner();
  EXPECT_EQ(p.plan(Vec2(std::nan(""), 0), Vec2(1, 1), paper_lab(), r), Status::kInvalidArgument);
  ObstacleMap bad = paper_lab();
  bad.count = kObstacleCapacity + 1;
  EXPECT_EQ(p.plan(Vec2(0, 0), Vec2(1, 1), bad, r), Status::kInvalidArgument);
  EXPECT_EQ(r.count, 7);  // untouched
  BaseRouteConfig c;
  c.clearance = -0.1;
  EXPECT_EQ(p.configure(c), Status::kInvalidConfig);
  EXPECT_TRUE(p.configured());  // the previous configuration stays
}

}  // namespace
}  // namespace wbl::world
