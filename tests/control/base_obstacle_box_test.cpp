// The base footprint's obstacle dampers as HQP box limits: the tightened box is a sub-box on which every row holds
// (seeded random rows and boxes, checked at every corner), rows that already hold change nothing, arm rows are
// ignored, an unmeetable row collapses to the least approach and says so; and in closed loop a base driven toward a
// table by its reference stops at the damper's security distance (and, without the obstacle map, drives into it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "closed_loop.hpp"
#include "wbl/control/base_obstacle_box.hpp"
#include "wbl/control/controller.hpp"
#include "wbl/world/distance.hpp"

namespace {

using wbl::BaseVec;
using wbl::Vec3;
using wbl::control::CollisionBody;
using wbl::control::CollisionRows;
using wbl::control::tighten_base_box;

BaseVec corner(const BaseVec& lo, const BaseVec& hi, int bits) {
  BaseVec v;
  for (int j = 0; j < 3; ++j) v[j] = (bits >> j) & 1 ? hi[j] : lo[j];
  return v;
}

double max_over_box(const BaseVec& c, const BaseVec& lo, const BaseVec& hi) {
  double m = -1e300;
  for (int b = 0; b < 8; ++b) m = std::max(m, c.dot(corner(lo, hi, b)));
  return m;
}

TEST(TightenBaseBox, EveryCornerOfTheTightenedBoxSatisfiesEveryRowThatCanBeMet) {
  std::mt19937_64 rng(20261224);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int tightened = 0, short_cases = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    BaseVec lo, hi;
    for (int j = 0; j < 3; ++j) {
      const double a = u(rng), w = 0.01 * (1.0 + u(rng));
      lo[j] = a - w;
      hi[j] = a + w;
    }
    const BaseVec lo0 = lo, hi0 = hi;
    CollisionRows rows;
    rows.count = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < rows.count; ++k) {
      rows.c.row(k).setZero();
      for (int j = 0; j < 3; ++j) rows.c(k, j) = (rng() % 5 == 0) ? 0.0 : u(rng);
      rows.d[k] = u(rng);
      rows.info[static_cast<std::size_t>(k)].body = CollisionBody::kBase;
    }
    const auto r = tighten_base_box(rows, lo, hi);
    // A sub-box of the given one, never inverted.
    for (int j = 0; j < 3; ++j) {
      EXPECT_LE(lo0[j], lo[j] + 1e-15);
      EXPECT_LE(hi[j], hi0[j] + 1e-15);
      EXPECT_LE(lo[j], hi[j] + 1e-15);
    }
    tightened += r.rows_applied > 0;
    short_cases += r.short_of_braking;
    if (!r.short_of_braking) {
      for (int k = 0; k < rows.count; ++k) {
        const BaseVec c = rows.c.row(k).head<3>().transpose();
        EXPECT_LE(max_over_box(c, lo, hi), rows.d[k] + 1e-12) << "trial " << trial << " row " << k;
      }
    }
  }
  EXPECT_GT(tightened, 500);   // the rows do bite in this sample
  EXPECT_GT(short_cases, 10);  // and some cannot be met
}

TEST(TightenBaseBox, RowsThatHoldOnTheWholeBoxAndArmRowsLeaveItUnchanged) {
  BaseVec lo(-0.1, -0.1, -0.2), hi(0.1, 0.1, 0.2);
  CollisionRows rows;
  rows.count = 2;
  rows.c.setZero();
  rows.c.row(0).head<3>() << 1.0, 0.0, 0.5;  // worst case 0.2 <= 0.3
  rows.d[0] = 0.3;
  rows.info[0].body = CollisionBody::kBase;
  rows.c.row(1).head<3>() << 1.0, 1.0, 1.0;  // would bite, but it is an arm row
  rows.d[1] = -1.0;
  rows.info[1].body = CollisionBody::kFlange;
  const BaseVec lo0 = lo, hi0 = hi;
  const auto r = tighten_base_box(rows, lo, hi);
  EXPECT_EQ(r.rows_applied, 0);
  EXPECT_FALSE(r.short_of_braking);
  EXPECT_EQ(lo, lo0);
  EXPECT_EQ(hi, hi0);
}

TEST(TightenBaseBox, AnUnmeetableRowCollapsesToTheLeastApproachAndIsReported) {
  BaseVec lo(0.4, -0.1, -0.2), hi(0.5, 0.1, 0.2);  // moving toward +x at 0.4-0.5 m/s
  CollisionRows rows;
  rows.count = 1;
  rows.c.setZero();
  rows.c.row(0).head<3>() << 1.0, 0.0, 0.0;  // allowed approach 0.1 m/s: not reachable this tick
  rows.d[0] = 0.1;
  rows.info[0].body = CollisionBody::kBase;
  const auto r = tighten_base_box(rows, lo, hi);
  EXPECT_TRUE(r.short_of_braking);
  EXPECT_DOUBLE_EQ(lo[0], 0.4);
  EXPECT_DOUBLE_EQ(hi[0], 0.4);  // brake as hard as the box allows
  EXPECT_DOUBLE_EQ(lo[1], -0.1);  // the uninvolved coordinates keep their range
  EXPECT_DOUBLE_EQ(hi[2], 0.2);
}

// The base reference runs 2 m straight into a table whose near face is 1.2 m ahead; the EE reference moves with
// it. Returns the smallest footprint-table distance of the run.
double closest_approach_to_table(bool with_map, bool* braking_short) {
  wbl::control::ControllerConfig cfg;
  wbl::world::Obstacle table{1.2, 2.0, -1.0, 1.0, 0.723, wbl::world::ObstacleKind::kTable};
  if (with_map) {
    cfg.obstacles.boxes[0] = table;
    cfg.obstacles.count = 1;
  }
  wbl::test::ClosedLoop loop(cfg);
  EXPECT_EQ(loop.configured, wbl::Status::kOk);
  EXPECT_EQ(loop.reset, wbl::Status::kOk);
  const Vec3 ee0 = wbl::test::ee_pose(loop.plant.q).position;
  double closest = 1e9;
  *braking_short = false;
  for (int k = 0; k < 8000; ++k) {
    const double t = k * 1e-3, s = std::min(1.0, t / 4.0);  // 0.5 m/s for 4 s, then hold
    wbl::ReferenceSample ref = wbl::test::static_reference(ee0 + Vec3(2.0 * s, 0.0, 0.0), BaseVec(2.0 * s, 0.0, 0.0));
    ref.ee_velocity = Vec3(t < 4.0 ? 0.5 : 0.0, 0.0, 0.0);
    EXPECT_EQ(loop.tick(ref), wbl::Status::kOk);
    *braking_short = *braking_short || loop.out.faults.obstacle_braking_short;
    const BaseVec pose = loop.plant.q.head<3>();
    closest = std::min(closest, wbl::world::footprint_distance(wbl::world::Footprint{}, pose, table).distance);
  }
  return closest;
}

TEST(BaseObstacleLimits, ABaseDrivenIntoATableStopsAtTheSecurityDistance) {
  bool short_with = false, short_without = false;
  const double security = wbl::control::CollisionRowsConfig{}.base.security;
  const double with_map = closest_approach_to_table(true, &short_with);
  EXPECT_GT(with_map, security - 1e-3);
  EXPECT_LT(with_map, security + 0.02);  // and it does go there (the dampers do not stop it early)
  EXPECT_FALSE(short_with);               // 0.5 m/s brakes within the acceleration limit
  const double without_map = closest_approach_to_table(false, &short_without);
  EXPECT_LT(without_map, 0.0);  // the same run without the map drives into the table
}

}  // namespace
