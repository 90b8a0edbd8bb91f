/// The arm-point dampers as HQP rows in the controller: a hand sent into a table top stops at the TCP's security
/// distance above it (rows above the EE task), and without the rows (ControllerConfig::arm_point_rows = false) it
/// goes where the reference says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "closed_loop.hpp"
#include "wbl/control/controller.hpp"

namespace {

using wbl::BaseVec;
using wbl::ReferenceSample;
using wbl::Status;
using wbl::Vec3;
using wbl::control::ControllerConfig;

struct TableRun {
  double min_tcp_height = 1e9;  ///< [m] lowest TCP height over the table top
  double final_tcp_height = 0.0;
  int max_rows = 0;             ///< most arm rows passed to the HQP in one tick
  bool rows_infeasible = false;
};

/// The hand starts 0.15 m above a table top and is asked to go 0.05 m into it (static reference).
TableRun run_hand_into_table(bool arm_point_rows) {
  ControllerConfig cfg;
  cfg.arm_point_rows = arm_point_rows;
  const wbl::JointVec q0 = wbl::test::start_configuration();
  const Vec3 ee0 = wbl::test::ee_pose(q0, cfg).position;
  wbl::world::Obstacle table;
  table.x_min = ee0.x() - 0.2;
  table.x_max = ee0.x() + 0.4;
  table.y_min = ee0.y() - 0.3;
  table.y_max = ee0.y() + 0.3;
  table.top_z = ee0.z() - 0.15;
  table.kind = wbl::world::ObstacleKind::kTable;
  cfg.obstacles.boxes[0] = table;
  cfg.obstacles.count = 1;
  wbl::test::ClosedLoop loop(cfg, q0);
  EXPECT_EQ(loop.configured, Status::kOk);
  EXPECT_EQ(loop.reset, Status::kOk);
  const ReferenceSample ref = wbl::test::static_reference(ee0 - Vec3(0, 0, 0.2), BaseVec::Zero());
  TableRun r;
  for (int k = 0; k < 4000; ++k) {
    EXPECT_EQ(loop.tick(ref), Status::kOk) << "tick " << k;
    const double h = wbl::test::ee_pose(loop.plant.q, cfg).position.z() - table.top_z;
    r.min_tcp_height = std::min(r.min_tcp_height, h);
    r.final_tcp_height = h;
    r.max_rows = std::max(r.max_rows, loop.out.arm_point_rows);
    r.rows_infeasible = r.rows_infeasible || loop.out.hqp_flags.rows_infeasible;
  }
  std::printf("arm rows %s: TCP height over the top min %.4f m, final %.4f m, max rows %d\n",
              arm_point_rows ? "on" : "off", r.min_tcp_height, r.final_tcp_height, r.max_rows);
  return r;
}

TEST(ControllerArmRows, HandSentIntoATableTopStopsAtTheTcpSecurityDistanceAboveIt) {
  const double security = ControllerConfig{}.collision.points[4].security;  // hand TCP
  const TableRun on = run_hand_into_table(true);
  EXPECT_GT(on.max_rows, 0);
  EXPECT_FALSE(on.rows_infeasible);
  EXPECT_GE(on.min_tcp_height, security - 1e-3);
  EXPECT_NEAR(on.final_tcp_height, security, 2e-3);
}

TEST(ControllerArmRows, WithoutTheRowsTheHandFollowsTheReferenceIntoTheTable) {
  const TableRun off = run_hand_into_table(false);
  EXPECT_EQ(off.max_rows, 0);
  EXPECT_LT(off.final_tcp_height, -0.04);
}

}  // namespace
