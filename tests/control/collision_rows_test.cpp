// Velocity-damper rows against their definitions: each row is minus the rate of its distance (central finite
// differences of the world distance functions along random dq, through the project's FK), the right-hand side is
// the damper formula, the most urgent rows are kept when over capacity, nothing allocates; and closed-loop
// kinematic runs under the rows (a small QP solved by Hildreth's dual coordinate ascent) never cross d_s.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "wbl/control/collision_rows.hpp"
#include "wbl/control/controller.hpp"
#include "wbl/kinematics/mobile_base.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/world/base_placement.hpp"
#include "wbl/world/distance.hpp"

namespace {

using wbl::ArmVec;
using wbl::BaseVec;
using wbl::JointVec;
using wbl::Status;
using wbl::Vec3;
using wbl::control::CollisionBody;
using wbl::control::CollisionRowBuilder;
using wbl::control::CollisionRows;
using wbl::control::CollisionRowsConfig;
using wbl::world::Obstacle;
using wbl::world::ObstacleKind;
using wbl::world::ObstacleMap;
namespace kin = wbl::kinematics;
namespace panda = wbl::kinematics::panda;
namespace world = wbl::world;

constexpr std::uint64_t kSeed = 0x5EED'C011'0001ULL;
constexpr std::array<int, wbl::control::kCollisionPointCount> kFrame{3, 4, 6, 7, 8};

ArmVec random_arm(std::mt19937_64& rng) {
  ArmVec q;
  for (int i = 0; i < wbl::kArmDof; ++i) {
    q[i] = std::uniform_real_distribution<double>(panda::kQMin[i], panda::kQMax[i])(rng);
  }
  return q;
}

Vec3 arm_point(const CollisionRowsConfig& c, const JointVec& q, int frame) {
  kin::ArmFrames f;
  kin::arm_frames(q.tail<wbl::kArmDof>(), f);
  kin::Pose r;
  kin::arm_base_pose(c.mount, q.head<wbl::kBaseDof>(), r);
  return r.position + r.rotation * f[static_cast<std::size_t>(frame)].position;
}

// The distance a row stands for, recomputed from the world distance functions at q.
double row_distance(const CollisionRowsConfig& c, const ObstacleMap& map, const wbl::control::CollisionRowInfo& info,
                    const JointVec& q) {
  const Obstacle& box = map.boxes[static_cast<std::size_t>(info.obstacle)];
  if (info.body == CollisionBody::kBase) {
    if (info.feature == world::kFootprintVertexPairs) {
      return world::footprint_distance(c.footprint, q.head<3>(), box).distance;
    }
    std::array<world::FootprintDistance, world::kFootprintVertexPairs> pairs;
    if (world::footprint_vertex_distances(c.footprint, q.head<3>(), box, pairs) == 0) return NAN;
    return pairs[static_cast<std::size_t>(info.feature)].distance;
  }
  return world::point_distance(arm_point(c, q, kFrame[static_cast<std::size_t>(info.body) - 1]), box).distance;
}

const wbl::control::VelocityDamper& damper_of(const CollisionRowsConfig& c, CollisionBody b) {
  return b == CollisionBody::kBase ? c.base : c.points[static_cast<std::size_t>(b) - 1];
}

// The paper's lab plus two pillars, with the robot somewhere near the table.
ObstacleMap scene() {
  ObstacleMap m = world::paper_lab();
  m.boxes[static_cast<std::size_t>(m.count++)] = Obstacle{2.6, 2.8, -0.6, -0.4, 2.5, ObstacleKind::kWall};
  m.boxes[static_cast<std::size_t>(m.count++)] = Obstacle{3.0, 3.2, 1.8, 2.0, 1.0, ObstacleKind::kTable};
  return m;
}

JointVec random_state_near_table(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  JointVec q;
  q << 2.55 + 0.6 * u(rng), -0.6 + 2.4 * u(rng), -M_PI + 2 * M_PI * u(rng), random_arm(rng);
  return q;
}

// The world geometry's defaults are the controller's: the hand orientation base placement assumes, the footprint.
TEST(CollisionRows, WorldDefaultsAgreeWithTheController) {
  EXPECT_EQ(world::BasePlacementConfig::ready_hand_rotation(), wbl::control::ControllerConfig::default_ee_rotation());
  EXPECT_EQ(CollisionRowsConfig{}.footprint.length, kin::mobile_base::kLength);
  EXPECT_EQ(CollisionRowsConfig{}.footprint.width, kin::mobile_base::kWidth);
  EXPECT_EQ(CollisionRowsConfig{}.mount.x, wbl::control::ControllerConfig{}.mount.x);
  EXPECT_EQ(CollisionRowsConfig{}.mount.z, wbl::control::ControllerConfig{}.mount.z);
}

TEST(CollisionRows, EachRowIsMinusItsDistanceRateAndTheRightHandSideIsTheDamper) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kSeed));
  std::mt19937_64 rng(kSeed);
  std::normal_distribution<double> n(0.0, 1.0);
  CollisionRowsConfig c{};
  c.base.influence = 0.8;  // more base rows per state
  CollisionRowBuilder b;
  ASSERT_EQ(b.configure(c), Status::kOk);
  const ObstacleMap map = scene();
  double max_rate_err = 0.0, max_rhs_err = 0.0;
  int rows_checked = 0, base_rows = 0, arm_rows = 0;
  for (int k = 0; k < 3000; ++k) {
    const JointVec q = random_state_near_table(rng);
    CollisionRows rows;
    ASSERT_EQ(b.build(q, map, rows), Status::kOk);
    for (int i = 0; i < rows.count; ++i) {
      const auto& info = rows.info[static_cast<std::size_t>(i)];
      const double d0 = row_distance(c, map, info, q);
      EXPECT_NEAR(info.distance, d0, 1e-12);
      const auto& dm = damper_of(c, info.body);
      const double rhs = dm.gain * (d0 - dm.security) / (dm.influence - dm.security);
      max_rhs_err = std::max(max_rhs_err, std::fabs(rows.d[i] - rhs));
      EXPECT_LT(d0, dm.influence);
      JointVec dq;
      for (int j = 0; j < wbl::kDof; ++j) dq[j] = n(rng);
      constexpr double h = 1e-7;
      const double rate = (row_distance(c, map, info, q + h * dq) - row_distance(c, map, info, q - h * dq)) / (2 * h);
      const double err = std::fabs(rows.c.row(i).dot(dq) + rate) / dq.norm();
      if (!std::isfinite(rate)) continue;  // the rectangles touch within h: the pair does not exist on one side
      max_rate_err = std::max(max_rate_err, err);
      EXPECT_LT(err, 1e-5) << "state " << k << " row " << i << " body " << static_cast<int>(info.body);
      ++rows_checked;
      (info.body == CollisionBody::kBase ? base_rows : arm_rows)++;
    }
    for (int i = rows.count; i < wbl::kHqpMaxInequalityRows; ++i) EXPECT_EQ(rows.c.row(i).norm(), 0.0);
  }
  std::printf("%d rows (%d base, %d arm) in 3000 states: max |C dq + d_dot| / |dq| = %.2e, max |rhs error| = %.2e "
              "m/s\n", rows_checked, base_rows, arm_rows, max_rate_err, max_rhs_err);
  EXPECT_GT(base_rows, 1000);
  EXPECT_GT(arm_rows, 1000);
  EXPECT_LT(max_rhs_err, 1e-12);
}

TEST(CollisionRows, KeepsTheMostUrgentRowsInOrderAndCountsTheRest) {
  // Sixteen pillars in a ring around the base, a table under the hand: far more candidates than rows.
  CollisionRowsConfig c{};
  c.base_rows_per_obstacle = 1;  // one row per obstacle: the brute force below enumerates the same candidates
  c.base.influence = 1.0;
  CollisionRowBuilder b;
  ASSERT_EQ(b.configure(c), Status::kOk);
  ObstacleMap map{};
  map.boxes[static_cast<std::size_t>(map.count++)] = Obstacle{0.55, 1.2, -0.4, 0.4, 0.5, ObstacleKind::kTable};
  for (int i = 0; i < 15; ++i) {
    const double a = 2 * M_PI * i / 15, r = 0.9 + 0.02 * i;
    map.boxes[static_cast<std::size_t>(map.count++)] =
        Obstacle{r * std::cos(a) - 0.05, r * std::cos(a) + 0.05, r * std::sin(a) - 0.05, r * std::sin(a) + 0.05, 2.5,
                 ObstacleKind::kWall};
  }
  JointVec q;
  q << 0.0, 0.0, 0.0, Eigen::Map<const ArmVec>(panda::kQReady.data());
  CollisionRows rows;
  ASSERT_EQ(b.build(q, map, rows), Status::kOk);
  // Brute force: every (body, obstacle) within influence, key d - d_s.
  std::vector<double> keys;
  for (int o = 0; o < map.count; ++o) {
    const Obstacle& box = map.boxes[static_cast<std::size_t>(o)];
    const double d = world::footprint_distance(c.footprint, q.head<3>(), box).distance;
    if (d < c.base.influence) keys.push_back(d - c.base.security);
    for (int p = 0; p < wbl::control::kCollisionPointCount; ++p) {
      const auto& dm = c.points[static_cast<std::size_t>(p)];
      const double dp = world::point_distance(arm_point(c, q, kFrame[static_cast<std::size_t>(p)]), box).distance;
      if (dp < dm.influence) keys.push_back(dp - dm.security);
    }
  }
  std::sort(keys.begin(), keys.end());
  std::printf("%zu candidate rows, %d kept, %d dropped\n", keys.size(), rows.count, rows.dropped);
  ASSERT_GT(keys.size(), static_cast<std::size_t>(wbl::kHqpMaxInequalityRows));
  EXPECT_EQ(rows.count, wbl::kHqpMaxInequalityRows);
  EXPECT_EQ(rows.dropped, static_cast<int>(keys.size()) - wbl::kHqpMaxInequalityRows);
  for (int i = 0; i < rows.count; ++i) {
    const auto& info = rows.info[static_cast<std::size_t>(i)];
    EXPECT_NEAR(info.distance - damper_of(c, info.body).security, keys[static_cast<std::size_t>(i)], 1e-12) << i;
  }
}

TEST(CollisionRows, ValidationErrorsAndNoAllocation) {
  CollisionRowBuilder b;
  CollisionRows rows;
  rows.count = 7;
  JointVec q = JointVec::Zero();
  EXPECT_EQ(b.build(q, world::paper_lab(), rows), Status::kNotInitialized);
  CollisionRowsConfig c{};
  EXPECT_EQ(wbl::control::validate(c), Status::kOk);
  c.points[4].security = c.points[4].influence;
  EXPECT_EQ(b.configure(c), Status::kInvalidConfig);
  c = CollisionRowsConfig{};
  c.base.gain = 0.0;
  EXPECT_EQ(b.configure(c), Status::kInvalidConfig);
  c = CollisionRowsConfig{};
  c.base.gain = 10.0;
  c.base.influence = 0.055;  // 10 m/s * 1 ms = 1 cm > d_i - d_s: one tick could cross d_s
  EXPECT_EQ(b.configure(c), Status::kInvalidConfig);
  c = CollisionRowsConfig{};
  c.base_rows_per_obstacle = 9;
  EXPECT_EQ(b.configure(c), Status::kInvalidConfig);
  ASSERT_EQ(b.configure(CollisionRowsConfig{}), Status::kOk);
  q[0] = NAN;
  EXPECT_EQ(b.build(q, world::paper_lab(), rows), Status::kInvalidArgument);
  EXPECT_EQ(rows.count, 7);
  // Steady state: no heap.
  std::mt19937_64 rng(kSeed + 1);
  std::vector<JointVec> states;
  for (int k = 0; k < 200; ++k) states.push_back(random_state_near_table(rng));
  const ObstacleMap map = scene();
  int total = 0;
  wbl::test::AllocGuard guard;
  for (const JointVec& s : states) {
    if (b.build(s, map, rows) == Status::kOk) total += rows.count;
  }
  guard.disarm();
  EXPECT_GT(total, 100);
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

// min 1/2 |x - v|^2 s.t. C x <= d (rows 0..count-1): Hildreth's dual coordinate ascent, run to convergence.
JointVec project(const CollisionRows& rows, const JointVec& v) {
  JointVec x = v;
  std::array<double, wbl::kHqpMaxInequalityRows> lambda{};
  for (int sweep = 0; sweep < 20000; ++sweep) {
    double change = 0.0;
    for (int i = 0; i < rows.count; ++i) {
      const auto a = rows.c.row(i);
      const double a2 = a.squaredNorm();
      if (a2 == 0.0) continue;
      const double next = std::max(0.0, lambda[i] + (a.dot(x) - rows.d[i]) / a2);
      x -= (next - lambda[i]) * a.transpose();
      change = std::max(change, std::fabs(next - lambda[i]));
      lambda[i] = next;
    }
    if (change < 1e-14) break;
  }
  return x;
}

double table_clearance(const CollisionRowsConfig& c, const ObstacleMap& map, const JointVec& q, int point) {
  return world::point_distance(arm_point(c, q, kFrame[static_cast<std::size_t>(point)]), map.boxes[0]).distance -
         c.points[static_cast<std::size_t>(point)].security;
}

// The hand is driven at up to 2 m/s toward a goal 10 cm inside the paper's table (whole-body damped least squares
// on the TCP position, hand orientation held). Under the rows no arm point goes below its d_s and the TCP settles
// onto it; without them the TCP goes through the top.
TEST(CollisionRowsClosedLoop, HandDrivenDownAtTwoMetresPerSecondStopsAtTheSecurityDistance) {
  CollisionRowsConfig c{};
  CollisionRowBuilder b;
  ASSERT_EQ(b.configure(c), Status::kOk);
  const ObstacleMap map = world::paper_lab();
  for (const bool with_rows : {true, false}) {
    JointVec q;
    q << 2.75, 0.5, 0.0, Eigen::Map<const ArmVec>(panda::kQReady.data());  // TCP at (3.44, 0.5, 0.995)
    double worst[5] = {1e9, 1e9, 1e9, 1e9, 1e9};
    CollisionRows rows;
    int max_rows = 0;
    kin::Pose start;
    kin::pose(c.mount, q, kin::Tip::kHandTcp, start);
    const Vec3 goal(start.position.x(), start.position.y(), map.boxes[0].top_z - 0.1);
    for (int tick = 0; tick < 1500; ++tick) {
      kin::Pose tcp;
      wbl::WholeBodyJacobian j;
      kin::pose_jacobian(c.mount, q, kin::Tip::kHandTcp, tcp, j);
      Vec3 vel = 20.0 * (goal - tcp.position);
      if (vel.norm() > 2.0) vel *= 2.0 / vel.norm();
      const Eigen::AngleAxisd tilt(wbl::Mat3(start.rotation * tcp.rotation.transpose()));
      wbl::Vec6 v;
      v << vel, 4.0 * tilt.angle() * tilt.axis();
      const JointVec dq_des = j.transpose() * (j * j.transpose() + 1e-4 * wbl::Mat6::Identity()).ldlt().solve(v);
      JointVec dq = dq_des;
      if (with_rows) {
        ASSERT_EQ(b.build(q, map, rows), Status::kOk);
        max_rows = std::max(max_rows, rows.count);
        dq = project(rows, dq_des);
      }
      q += wbl::kControlPeriodS * dq;
      for (int p = 0; p < 5; ++p) worst[p] = std::min(worst[p], table_clearance(c, map, q, p));
    }
    const double final_tcp = table_clearance(c, map, q, 4);
    std::printf("%s rows: lowest clearance above d_s [m]: elbow %.5f wrist %.5f link7 %.5f flange %.5f TCP %.5f; "
                "TCP ends %.5f above d_s (up to %d rows)\n", with_rows ? "with" : "without", worst[0], worst[1],
                worst[2], worst[3], worst[4], final_tcp, max_rows);
    if (with_rows) {
      for (double w : worst) EXPECT_GT(w, -1e-4);
      EXPECT_LT(final_tcp, 2e-3);  // it got there: the damper slows, it does not stop early
    } else {
      EXPECT_LT(worst[4], -c.points[4].security);  // below the table top
    }
  }
}

// The base is driven into the table at 1 m/s while turning at 0.8 rad/s: the footprint never comes closer than d_s.
TEST(CollisionRowsClosedLoop, BaseDrivenIntoTheTableWhileTurningKeepsTheSecurityDistance) {
  CollisionRowsConfig c{};
  CollisionRowBuilder b;
  ASSERT_EQ(b.configure(c), Status::kOk);
  const ObstacleMap map = world::paper_lab();
  JointVec q;
  q << 2.2, 0.5, 0.0, Eigen::Map<const ArmVec>(panda::kQReady.data());
  JointVec dq_des = JointVec::Zero();
  dq_des[0] = 1.0;
  dq_des[2] = 0.8;
  double worst = 1e9;
  CollisionRows rows;
  for (int tick = 0; tick < 3000; ++tick) {
    ASSERT_EQ(b.build(q, map, rows), Status::kOk);
    q += wbl::kControlPeriodS * project(rows, dq_des);
    worst = std::min(worst, world::footprint_distance(c.footprint, q.head<3>(), map.boxes[0]).distance);
  }
  const double final_d = world::footprint_distance(c.footprint, q.head<3>(), map.boxes[0]).distance;
  std::printf("base: lowest footprint distance %.5f m (d_s %.3f m), final %.5f m, final yaw %.2f rad\n", worst,
              c.base.security, final_d, q[2]);
  EXPECT_GT(worst, c.base.security - 1e-4);
  EXPECT_LT(final_d, c.base.security + 0.01);
}

}  // namespace
