// The simulator alone, driven by simple HAL commands: base tracking and limits, contacts/penetration metric at a
// table, kinematic arm limits, object grasp/release, target sequence, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "wbl/kinematics/panda.hpp"
#include "wbl/sim/simulator.hpp"

namespace wbl::sim {
namespace {

hal::BaseCommand base_cmd(hal::TimeUs t, double vx, double vy, double wz) {
  hal::BaseCommand c{};
  c.timestamp = t;
  c.vx = vx;
  c.vy = vy;
  c.wz = wz;
  return c;
}

/// A scene with just one table whose near face is at x = face.
SimConfig one_table(double face) {
  SimConfig c = SimConfig::defaults();
  c.obstacles = world::ObstacleMap{};
  c.obstacles.boxes[0] = world::Obstacle{face, face + 0.8, -1.0, 1.0, 0.723, world::ObstacleKind::kTable};
  c.obstacles.count = 1;
  return c;
}

TEST(SimConfig, AnInvalidConfigurationNamesTheFieldAtFault) {
  const char* field = "";
  SimConfig c = SimConfig::defaults();
  EXPECT_EQ(c.validate(&field), Status::kOk);
  c.obstacles.boxes[0].x_max = c.obstacles.boxes[0].x_min + 0.5 * SimConfig::kMinObstacleSide;  // thinner than the skins
  EXPECT_EQ(c.validate(&field), Status::kInvalidConfig);
  EXPECT_STREQ(field, "obstacles");
  c = SimConfig::defaults();
  c.base_start[2] = std::nan("");
  EXPECT_EQ(c.validate(&field), Status::kInvalidConfig);
  EXPECT_STREQ(field, "base_start");
  c = SimConfig::defaults();
  c.arm_lag_s = -1.0;
  EXPECT_EQ(c.validate(&field), Status::kInvalidConfig);
  EXPECT_STREQ(field, "arm_lag");
  EXPECT_EQ(c.validate(), Status::kInvalidConfig);  // no field asked for
}

TEST(Simulator, TimeAdvancesInExactIntegerMicroseconds) {
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  for (int k = 0; k < 31000; ++k) s.step();
  EXPECT_EQ(s.clock().now_us(), 31000000u);
  EXPECT_DOUBLE_EQ(s.time_s(), 31.0);
}

TEST(Simulator, BaseFollowsTheShapedBodyTwistAndReportsOdometryInB) {
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  for (int k = 0; k < 2000; ++k) {
    ASSERT_EQ(s.base_io().write(base_cmd(s.clock().now_us(), 0.5, 0.2, 0.3)), Status::kOk);
    s.step();
  }
  hal::BaseState st{};
  ASSERT_EQ(s.base_io().read(st), Status::kOk);
  EXPECT_NEAR(st.vx, 0.5, 1e-4);  // body frame, despite the rotation
  EXPECT_NEAR(st.vy, 0.2, 1e-4);
  EXPECT_NEAR(st.wz, 0.3, 1e-4);
  EXPECT_NEAR(st.yaw, 0.3 * 2.0 - 0.5 * 0.3 * 0.1, 5e-3);  // ramp to 0.3 rad/s over 0.1 s
  EXPECT_EQ(st.valid, 1);
  EXPECT_EQ(s.contacts().begin_contacts, 0u);
}

TEST(Simulator, BaseSpeedNeverExceedsTheShapedLimits) {
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  double vmax = 0.0, wmax = 0.0, amax = 0.0, vprev = 0.0;
  for (int k = 0; k < 1500; ++k) {
    (void)s.base_io().write(base_cmd(s.clock().now_us(), 5.0, 0.0, 9.0));
    s.step();
    const double v = std::hypot(s.base_rates()[0], s.base_rates()[1]);
    vmax = std::max(vmax, v);
    wmax = std::max(wmax, std::abs(s.base_rates()[2]));
    amax = std::max(amax, std::abs(v - vprev) / 1e-3);
    vprev = v;
  }
  std::printf("max speed %.6f m/s, yaw rate %.6f rad/s, accel %.4f m/s^2\n", vmax, wmax, amax);
  EXPECT_LE(vmax, 1.5 + 1e-5);
  EXPECT_LE(wmax, 3.0 + 1e-5);
  EXPECT_LE(amax, 3.0 + 0.05);  // float32 velocity storage
}

TEST(Simulator, DrivingIntoATableStopsAtTheFaceWithContactAndNoDeepPenetration) {
  Simulator s;
  SimConfig c = one_table(2.0);
  ASSERT_EQ(s.configure(c), Status::kOk);
  for (int k = 0; k < 4000; ++k) {
    (void)s.base_io().write(base_cmd(s.clock().now_us(), 1.0, 0.0, 0.0));
    s.step();
  }
  const double front = s.base_pose()[0] + 0.5 * c.base_length;
  std::printf("front %.4f m (face 2.0), contacts %u, min clearance %.5f m, max penetration %.5f m, impulse %.1f N s\n",
              front, s.contacts().begin_contacts, s.contacts().min_clearance, s.contacts().max_penetration,
              s.contacts().max_normal_impulse);
  EXPECT_GE(s.contacts().begin_contacts, 1u);
  EXPECT_NEAR(front, 2.0, 0.012);          // skins compensated: rests at the true face, not 2 cm before it
  EXPECT_LT(s.contacts().max_penetration, 0.012);  // within Box2D's linear slop
  EXPECT_LT(s.contacts().max_normal_impulse, c.base_max_force * 1e-3 * 1.5 + 170.0 * 1.0);  // force-limited push
}

TEST(Simulator, ClearanceMetricEqualsTheTrueGeometricGap) {
  Simulator s;
  ASSERT_EQ(s.configure(one_table(0.70)), Status::kOk);
  // Base at x = 0, half length 0.36: gap = 0.70 - 0.36 (within 0.5 m: the exact b2Distance path).
  EXPECT_NEAR(s.contacts().clearance, 0.70 - 0.36, 2e-6);
}

TEST(Simulator, FarObstaclesUseAConservativeBoundingCircleGap) {
  Simulator s;
  ASSERT_EQ(s.configure(one_table(2.0)), Status::kOk);
  const double exact = 2.0 - 0.36, circle = 2.0 - std::hypot(0.36, 0.29);
  EXPECT_NEAR(s.contacts().clearance, circle, 1e-9);
  EXPECT_LE(s.contacts().clearance, exact);  // a lower bound
}

TEST(Simulator, ClearanceIsNegativeWhenTheBaseStartsInsideATable) {
  Simulator s;
  SimConfig c = one_table(0.30);  // front face of the base is at 0.36: 6 cm overlap
  ASSERT_EQ(s.configure(c), Status::kOk);  // metric evaluated on the initial state (before Box2D pushes it out)
  EXPECT_NEAR(s.contacts().max_penetration, 0.06, 2e-3);
  EXPECT_LT(s.contacts().min_clearance, -0.05);
}

TEST(Simulator, ArmIntegratesCommandedVelocityAndStopsAtThePositionLimit) {
  namespace panda = kinematics::panda;
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  hal::ArmCommand a{};
  for (int j = 0; j < kArmDof; ++j) a.q[j] = panda::kQReady[j];
  for (int k = 0; k < 3000; ++k) {
    a.timestamp = s.clock().now_us();
    a.dq[0] = 2.0;  // within 2.175 rad/s
    a.q[0] += 2.0e-3;
    ASSERT_EQ(s.arm_io().write(a), Status::kOk);
    s.step();
  }
  EXPECT_NEAR(s.arm_q()[0], panda::kQMax[0], 1e-12);
  EXPECT_GT(s.arm_limits().position_clamps, 0u);
  EXPECT_LE(s.arm_limits().max_velocity_ratio, 1.0);
  EXPECT_LE(s.arm_limits().max_position_ratio, 1.0 + 1e-12);
}

TEST(Simulator, ArmHoldsWithoutCommandsAndOnHold) {
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  const ArmVec q0 = s.arm_q();
  for (int k = 0; k < 100; ++k) s.step();
  EXPECT_EQ(s.arm_q(), q0);
  EXPECT_TRUE(s.arm_holding());
}

TEST(Simulator, EeAtTheReadyPoseIsTheHandTcpInW) {
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  // reference values computed with this project's FK and with Orocos KDL: hand TCP (0.306891, 0, 0.486882) in R; R at
  // (0.3875, 0, 0.508) in B.
  EXPECT_NEAR(s.ee_position()[0], 0.306891 + 0.3875, 1e-6);
  EXPECT_NEAR(s.ee_position()[1], 0.0, 1e-9);
  EXPECT_NEAR(s.ee_position()[2], 0.486882 + 0.508, 1e-6);
}

TEST(Simulator, PerceptionReportsTheObjectAtTheStartThenEachMoveAndThePlaceRequestOnceEach) {
  Simulator s;
  ASSERT_EQ(s.configure(SimConfig::defaults()), Status::kOk);
  hal::TargetObservation o{};
  ASSERT_EQ(s.target_input().read(o), Status::kOk);
  EXPECT_EQ(o.sequence, 1u) << "the object where it starts";
  EXPECT_EQ(o.role, static_cast<std::uint8_t>(hal::TargetRole::kObject));
  EXPECT_NEAR(o.x, 3.687, 1e-12);
  EXPECT_EQ(s.target_input().read(o), Status::kNotFound) << "read once";
  s.request_place(Vec3(3.73, 0.97, 0.93), 28'000'000);
  s.move_object(Vec3(1.799, 0.699, 1.017), hal::TargetIntent::kReach, 12'500'000);
  s.step();
  ASSERT_EQ(s.target_input().read(o), Status::kOk);
  EXPECT_EQ(o.role, static_cast<std::uint8_t>(hal::TargetRole::kPlace));
  EXPECT_EQ(o.via_time, 28'000'000u);
  ASSERT_EQ(s.target_input().read(o), Status::kOk);
  EXPECT_EQ(o.sequence, 2u);
  EXPECT_EQ(o.intent, static_cast<std::uint8_t>(hal::TargetIntent::kReach));
  EXPECT_NEAR(o.z, 1.017, 1e-12);
  EXPECT_EQ(s.target_input().read(o), Status::kNotFound);
}

TEST(Simulator, TheGripperTakesTheObjectWhenItClosesNearItAndLetsGoWhereItOpens) {
  Simulator s;
  SimConfig c = SimConfig::defaults();
  c.object_start = Vec3(0.6944 + 0.02, 0.0, 0.995);  // 2 cm from the EE: between the fingers
  ASSERT_EQ(s.configure(c), Status::kOk);
  hal::ArmCommand a{};
  for (int j = 0; j < kArmDof; ++j) a.q[j] = s.arm_q()[j];
  a.gripper = 1;
  // Close, drive the base forward 10 cm at 0.05 m/s (the object follows), open.
  for (int k = 0; k < 4000; ++k) {
    a.timestamp = s.clock().now_us();
    a.gripper = k < 2000 ? 1 : 0;
    (void)s.arm_io().write(a);
    (void)s.base_io().write(base_cmd(s.clock().now_us(), k < 2000 ? 0.05 : 0.0, 0.0, 0.0));
    s.step();
    if (k == 10) {
      EXPECT_TRUE(s.object().grasped);
    }
  }
  EXPECT_GE(s.object().grasp_time, 0.0);
  EXPECT_TRUE(s.object().placed);
  EXPECT_FALSE(s.object().grasped);
  EXPECT_NEAR(s.object().position[0], 0.6944 + 0.02 + 0.10, 3e-3);
}

TEST(Simulator, AClosingGripperFarFromTheObjectTakesNothing) {
  Simulator s;
  SimConfig c = SimConfig::defaults();
  c.object_start = Vec3(0.6944 + 0.05, 0.0, 0.995);  // 5 cm: outside the capture tolerance
  ASSERT_EQ(s.configure(c), Status::kOk);
  hal::ArmCommand a{};
  for (int j = 0; j < kArmDof; ++j) a.q[j] = s.arm_q()[j];
  a.gripper = 1;
  for (int k = 0; k < 100; ++k) {
    a.timestamp = s.clock().now_us();
    (void)s.arm_io().write(a);
    s.step();
  }
  EXPECT_FALSE(s.object().grasped);
  EXPECT_LT(s.object().grasp_time, 0.0);
}

TEST(Simulator, TwoRunsWithTheSameCommandsAreBitIdentical) {
  auto run = [] {
    Simulator s;
    EXPECT_EQ(s.configure(one_table(2.5)), Status::kOk);
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](double d) {
      std::uint64_t b;
      std::memcpy(&b, &d, 8);
      h = (h ^ b) * 1099511628211ull;
    };
    hal::ArmCommand a{};
    for (int j = 0; j < kArmDof; ++j) a.q[j] = s.arm_q()[j];
    for (int k = 0; k < 5000; ++k) {
      const double t = k * 1e-3;
      (void)s.base_io().write(base_cmd(s.clock().now_us(), 0.8 + 0.3 * std::sin(t), 0.2 * std::cos(2 * t), 0.4 * std::sin(t)));
      a.timestamp = s.clock().now_us();
      a.dq[1] = 0.3 * std::cos(t);
      a.q[1] += a.dq[1] * 1e-3;
      (void)s.arm_io().write(a);
      s.step();
      for (int i = 0; i < 3; ++i) mix(s.base_pose()[i]), mix(s.ee_position()[i]);
      mix(s.contacts().clearance);
    }
    return h;
  };
  const std::uint64_t a = run(), b = run();
  std::printf("hash %016llx\n", static_cast<unsigned long long>(a));
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace wbl::sim
