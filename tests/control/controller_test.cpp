// The 1 kHz controller step in closed loop with a velocity-perfect kinematic plant (the test integrates dq* itself):
// tracking, task priority, the paper's with/without base-tracking ablation, limits every tick, bad input, bad
// configurations, no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include "alloc_guard.hpp"
#include "closed_loop.hpp"
#include "wbl/control/controller.hpp"
#include "wbl/control/rotation.hpp"
#include "wbl/kinematics/panda.hpp"

namespace {

using wbl::ArmVec;
using wbl::BaseVec;
using wbl::JointVec;
using wbl::ReferenceSample;
using wbl::Status;
using wbl::Vec3;
using wbl::control::Controller;
using wbl::control::ControllerConfig;
using wbl::control::ControllerOutput;
using wbl::control::Mode;
using wbl::test::KinematicPlant;
namespace kin = wbl::kinematics;

constexpr std::uint64_t kControllerSeed = 0x5EED'C7A1'0200ULL;
constexpr double kDt = wbl::kControlPeriodS;

using wbl::test::static_reference;

// Configured + reset controller on a plant at `q0`.
struct Loop : wbl::test::ClosedLoop {
  explicit Loop(const ControllerConfig& cfg = {}, const JointVec& q0 = wbl::test::start_configuration())
      : ClosedLoop(cfg, q0) {
    EXPECT_EQ(configured, Status::kOk);
    EXPECT_EQ(reset, Status::kOk);
  }
};

double ee_orientation_error(const JointVec& q) {
  const ControllerConfig c;
  const kin::Pose p = wbl::test::ee_pose(q);
  return wbl::control::rotation_log(c.ee_rotation * p.rotation.transpose()).norm();
}

// ---- tracking ------------------------------------------------------------------------------------------------------

TEST(Controller, TracksStaticEeTargetFromNearbyStartToSubMillimetre) {
  Loop loop;
  const Vec3 target = wbl::test::ee_pose(loop.plant.q).position + Vec3(0.06, -0.04, 0.05);
  const ReferenceSample ref = static_reference(target, BaseVec::Zero());
  for (int k = 0; k < 5000; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk) << "tick " << k;
  const double pos_err = (wbl::test::ee_pose(loop.plant.q).position - target).norm();
  std::printf("after 5 s: |EE error| = %.2e m, orientation error = %.2e rad, hqp iterations (last) = %d\n", pos_err,
              ee_orientation_error(loop.plant.q), loop.out.hqp_iterations);
  EXPECT_LT(pos_err, 1e-4);
  EXPECT_LT(ee_orientation_error(loop.plant.q), 1e-4);
  EXPECT_EQ(loop.out.mode, Mode::kTracking);
  EXPECT_EQ(loop.out.status, Status::kOk);
  EXPECT_FALSE(loop.out.faults.any());
}

TEST(Controller, FollowsMovingEeReferenceWhileBaseWalks) {
  // EE moves 1 m forward in 5 s (smooth profile) and the base reference walks along: the EE follows within the
  // CLIK's velocity lag (eq. 5 with Kv = 1 halves the velocity feed-forward: lag ~ v / Kp).
  Loop loop;
  const Vec3 p0 = wbl::test::ee_pose(loop.plant.q).position;
  double max_err_late = 0.0;
  for (int k = 0; k < 7000; ++k) {
    const double t = k * kDt;
    const double s = std::min(t / 5.0, 1.0);
    const double pos = 1.0 * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
    const double vel = (t < 5.0) ? 1.0 / 5.0 * (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) : 0.0;
    ReferenceSample ref = static_reference(p0 + Vec3(pos, 0.0, 0.0), BaseVec(pos, 0.0, 0.0));
    ref.ee_velocity = Vec3(vel, 0.0, 0.0);
    ASSERT_EQ(loop.tick(ref), Status::kOk);
    if (t > 6.5) max_err_late = std::max(max_err_late, (wbl::test::ee_pose(loop.plant.q).position - ref.ee_position).norm());
  }
  std::printf("moving reference: final |EE error| %.2e m, base x %.4f m\n", max_err_late, loop.plant.q[0]);
  EXPECT_LT(max_err_late, 5e-3);
  EXPECT_NEAR(loop.plant.q[0], 1.0, 0.02);
}

TEST(Controller, RawEq5KvTermAlternatesOnAVelocityPerfectPlantAndTheFilterRemovesIt) {
  // Why ee_velocity_filter_tau exists (a documented deviation): with xd_a = J dq_measured = J dq*_prev, eq. 5 with
  // Kv = 1 reads u_k = c - u_{k-1} (pole at z = -1). The command then alternates every tick, bounded only by the
  // acceleration limits. The default low-pass (10 ms) moves the pole to z ~ 0.8.
  auto run = [](double tau) {
    ControllerConfig cfg;
    cfg.ee_velocity_filter_tau = tau;
    Loop loop(cfg);
    const ReferenceSample ref = static_reference(wbl::test::ee_pose(loop.plant.q).position + Vec3(0.05, 0, 0),
                                                 BaseVec::Zero());
    JointVec prev = JointVec::Zero(), prev2 = JointVec::Zero();
    double second_difference = 0.0;
    for (int k = 0; k < 2000; ++k) {
      EXPECT_EQ(loop.tick(ref), Status::kOk);
      if (k > 1000) second_difference = std::max(second_difference, (loop.out.dq - 2 * prev + prev2).cwiseAbs().maxCoeff());
      prev2 = prev;
      prev = loop.out.dq;
    }
    return second_difference;
  };
  const double raw = run(0.0);
  const double filtered = run(0.01);
  std::printf("max |dq_k - 2 dq_k-1 + dq_k-2| after 1 s: raw eq. 5 %.2e, filtered %.2e rad/s\n", raw, filtered);
  EXPECT_GT(raw, 1e-2);
  EXPECT_LT(filtered, 1e-5);
}

TEST(Controller, VelocityFeedForwardRemovesTheConstantSpeedLagOfEq5) {
  // A reference moving at 0.1 m/s in x: with the paper's eq. 5 alone (ff = 0) the EE trails it by v/Kp = 2.5 cm;
  // the default feed-forward (ff = 1) tracks it without the lag.
  auto lag = [](double ff) {
    ControllerConfig cfg;
    cfg.clik_velocity_feedforward = ff;
    Loop loop(cfg);
    const Vec3 start = wbl::test::ee_pose(loop.plant.q).position;
    double err = 0.0;
    for (int k = 0; k < 3000; ++k) {
      ReferenceSample ref = static_reference(start + Vec3(0.1 * k * kDt, 0, 0), BaseVec::Zero());
      ref.ee_velocity = Vec3(0.1, 0, 0);
      EXPECT_EQ(loop.tick(ref), Status::kOk);
      err = (wbl::test::ee_pose(loop.plant.q).position - ref.ee_position).norm();
    }
    return err;
  };
  const double paper = lag(0.0);
  const double with_ff = lag(1.0);
  std::printf("EE lag behind a 0.1 m/s reference after 3 s: eq. 5 %.4f m, with feed-forward %.2e m\n", paper, with_ff);
  EXPECT_NEAR(paper, 0.1 / 4.0, 3e-3);
  EXPECT_LT(with_ff, 1e-3);
}

// ---- task priority and the ablation ---------------------------------------------------------------------------------

TEST(Controller, Level1HasPriorityEeErrorIsTheSameWithAndWithoutBaseTracking) {
  // A small (reachable) EE correction while the base reference asks the base to move and turn: level 1 is met exactly
  // every tick in both cases, so the EE error history is the same; only the base/arm split differs.
  ControllerConfig with_cfg;
  ControllerConfig without_cfg;
  without_cfg.base_tracking = false;
  Loop with(with_cfg), without(without_cfg);
  // The base reference ramps in smoothly so that the base's motion (which the arm must compensate within its own
  // acceleration limits) never makes level 1 unreachable.
  const Vec3 target = wbl::test::ee_pose(with.plant.q).position + Vec3(0.0005, 0.0003, -0.0002);
  double max_diff = 0.0, max_resid = 0.0, max_err = 0.0;
  int worst_tick = -1;
  for (int k = 0; k < 4000; ++k) {
    const double s = std::min(k * kDt / 3.0, 1.0);
    const double blend = 10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5);
    const ReferenceSample ref = static_reference(target, blend * BaseVec(0.1, 0.05, 0.3));
    ASSERT_EQ(with.tick(ref), Status::kOk);
    ASSERT_EQ(without.tick(ref), Status::kOk);
    const double r = std::max(with.out.level1_residual, without.out.level1_residual);
    if (r > max_resid) {
      max_resid = r;
      worst_tick = k;
    }
    max_diff = std::max(max_diff, (with.out.task_error - without.out.task_error).cwiseAbs().maxCoeff());
    max_err = std::max(max_err, with.out.task_error.cwiseAbs().maxCoeff());
  }
  std::printf("max level-1 residual %.2e (tick %d), max |e| %.1e, max |e_with - e_without| = %.2e, yaw with %.4f "
              "without %.2e, base x with %.4f without %.4f\n",
              max_resid, worst_tick, max_err, max_diff, with.plant.q[2], without.plant.q[2], with.plant.q[0],
              without.plant.q[0]);
  EXPECT_LT(max_resid, 1e-20);  // squared norm: level 1 met at every tick in both runs
  EXPECT_LT(max_diff, 1e-3 * max_err);  // the same EE error history (to integration round-off)
  EXPECT_GT(std::fabs(with.plant.q[2] - without.plant.q[2]), 0.05);  // ... while the base did something different
}

TEST(Controller, WithoutBaseTrackingYawStaysConstantWithItFollowsTheYawReference) {
  // The paper's ablation (§3.3.1): the EE moves forward and sideways; the base reference turns to 0.5 rad.
  ControllerConfig without_cfg;
  without_cfg.base_tracking = false;
  Loop with, without(without_cfg);
  const Vec3 p0 = wbl::test::ee_pose(with.plant.q).position;
  double max_yaw_without = 0.0;
  for (int k = 0; k < 8000; ++k) {
    const double s = std::min(k * kDt / 6.0, 1.0);
    const double blend = 10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5);
    const ReferenceSample ref = static_reference(p0 + blend * Vec3(0.8, 0.3, 0.1), BaseVec(0.6 * blend, 0.2 * blend,
                                                                                            0.5 * blend));
    ASSERT_EQ(with.tick(ref), Status::kOk);
    ASSERT_EQ(without.tick(ref), Status::kOk);
    max_yaw_without = std::max(max_yaw_without, std::fabs(without.plant.q[2]));
  }
  const double ee_err_with = (wbl::test::ee_pose(with.plant.q).position - (p0 + Vec3(0.8, 0.3, 0.1))).norm();
  const double ee_err_without = (wbl::test::ee_pose(without.plant.q).position - (p0 + Vec3(0.8, 0.3, 0.1))).norm();
  std::printf("yaw with %.4f rad (ref 0.5), max |yaw| without %.2e rad, EE error with %.1e without %.1e m\n",
              with.plant.q[2], max_yaw_without, ee_err_with, ee_err_without);
  // Level 2 trades base-yaw error against arm-posture error with equal weights (eq. 7) while level 1 holds the EE
  // orientation fixed, so the base turns part of the way (the paper's base RMSE is 0.26 rad for the same reason).
  EXPECT_LT(max_yaw_without, 1e-6);
  EXPECT_GT(with.plant.q[2], 0.25);
  EXPECT_LT(with.plant.q[2], 0.5 + 1e-9);
  EXPECT_LT(ee_err_with, 1e-3);
  EXPECT_LT(ee_err_without, 1e-3);
}

TEST(Controller, HigherBaseTrackingWeightBringsTheBaseCloserToItsReferenceAtTheSameEeError) {
  // Level 2 is a weighted least-squares compromise between H_b and H_a; level 1 does not see the weight. (With the
  // paper's one-step targets, eq. 7, this loop does not settle at the Panda's acceleration limits: the base and the
  // arm keep trading places in the nullspace of the pinned EE; level2_target_test.cpp. The default brake-aware
  // targets settle at the compromise.)
  auto run = [](double w, double& base_err, double& ee_err) {
    ControllerConfig cfg;
    cfg.base_tracking_weight = w;
    Loop loop(cfg);
    const Vec3 target = wbl::test::ee_pose(loop.plant.q).position + Vec3(0.2, 0.1, 0.0);
    for (int k = 0; k < 8000; ++k) EXPECT_EQ(loop.tick(static_reference(target, BaseVec(0.2, 0.1, 0.5))), Status::kOk);
    base_err = (loop.plant.q.head<3>() - BaseVec(0.2, 0.1, 0.5)).norm();
    std::printf("weight %.0f: base (%.3f %.3f %.3f)\n", w, loop.plant.q[0], loop.plant.q[1], loop.plant.q[2]);
    ee_err = (wbl::test::ee_pose(loop.plant.q).position - target).norm();
  };
  double base1 = 0, base3 = 0, err1 = 1, err3 = 1;
  run(1.0, base1, err1);
  run(3.0, base3, err3);
  std::printf("|base - ref|: weight 1 -> %.3f, weight 3 -> %.3f; EE error %.1e / %.1e m\n", base1, base3, err1, err3);
  EXPECT_LT(base3, 0.8 * base1);
  EXPECT_LT(err1, 1e-4);
  EXPECT_LT(err3, 1e-4);
}

// ---- limits -----------------------------------------------------------------------------------------------------

struct LimitStats {
  double vel = 0.0, acc = 0.0, pos = 0.0, base_speed = 0.0;  // worst excess over the limit (<= 0 means respected)
  int conflicts = 0, saturated_ticks = 0, max_iterations = 0;
};

void check_limits(const ControllerConfig& c, const JointVec& dq_prev, const ControllerOutput& out, LimitStats& s) {
  const auto& l = c.limits;
  for (int i = 0; i < wbl::kDof; ++i) {
    s.vel = std::max({s.vel, out.dq[i] - l.dq_max[i], l.dq_min[i] - out.dq[i]});
    const double acc = (out.dq[i] - dq_prev[i]) / c.dt;
    // relative slack: dq is O(1) and the acceleration is a difference of two of them divided by dt.
    s.acc = std::max({s.acc, acc - l.ddq_max[i], l.ddq_min[i] - acc});
  }
  for (int i = 0; i < wbl::kArmDof; ++i) {
    const double q = out.q[wbl::kBaseDof + i];
    s.pos = std::max({s.pos, q - l.q_max[i], l.q_min[i] - q});
  }
  s.base_speed = std::max(s.base_speed, std::hypot(out.base.vx, out.base.vy) - 1.5);
  s.conflicts += out.faults.limits_conflict ? 1 : 0;
  s.saturated_ticks += out.hqp_flags.level_unreachable ? 1 : 0;
  s.max_iterations = std::max(s.max_iterations, out.hqp_iterations);
}

TEST(Controller, LimitsRespectedEveryTickInRandomClosedLoopRun) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kControllerSeed));
  std::mt19937_64 rng(kControllerSeed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  LimitStats s;
  int ticks = 0;
  for (int episode = 0; episode < 6; ++episode) {
    // Random start inside the limits (away from them by 0.2 rad), random far targets switched every 0.4 s: the
    // stack saturates velocity/acceleration limits and drives joints into their position limits.
    JointVec q0 = wbl::test::start_configuration();
    for (int i = 0; i < wbl::kArmDof; ++i) {
      const double lo = kin::panda::kQMin[static_cast<std::size_t>(i)] + 0.2;
      const double hi = kin::panda::kQMax[static_cast<std::size_t>(i)] - 0.2;
      q0[wbl::kBaseDof + i] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
    }
    ControllerConfig cfg;
    cfg.base_tracking = (episode % 2) == 0;
    Loop loop(cfg, q0);
    ReferenceSample ref;
    for (int k = 0; k < 4000; ++k, ++ticks) {
      if (k % 400 == 0) {
        ref = static_reference(Vec3(0.6 * u(rng), 0.6 * u(rng), 0.6 + 0.5 * u(rng)) +
                                   Vec3(loop.plant.q[0], loop.plant.q[1], 0.0),
                               BaseVec(loop.plant.q[0] + 0.5 * u(rng), loop.plant.q[1] + 0.5 * u(rng), 2.0 * u(rng)));
        ref.ee_velocity = Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
      }
      const JointVec dq_prev = loop.ctrl.dq_star();
      ASSERT_EQ(loop.tick(ref), Status::kOk) << "episode " << episode << " tick " << k;
      ASSERT_TRUE(loop.out.dq.allFinite());
      check_limits(loop.ctrl.config(), dq_prev, loop.out, s);
    }
  }
  std::printf("%d ticks: worst excess vel %.1e, acc %.1e, pos %.1e, base speed %.1e; conflicts %d, level-1 "
              "unreachable on %d ticks, max HQP iterations %d\n",
              ticks, s.vel, s.acc, s.pos, s.base_speed, s.conflicts, s.saturated_ticks, s.max_iterations);
  EXPECT_LE(s.vel, 1e-12);
  EXPECT_LE(s.acc, 1e-9);
  EXPECT_LE(s.pos, 1e-12);
  EXPECT_LE(s.base_speed, 1e-12);
  EXPECT_EQ(s.conflicts, 0);           // brake-aware position bound: the box never becomes empty
  EXPECT_GT(s.saturated_ticks, 1000);  // the run really exercised the saturated regime
}

// ---- infeasible box -------------------------------------------------------------------------------------------------

TEST(Controller, InfeasibleBoxGivesNearestFeasibleCommandAndIsFlagged) {
  // Paper's one-step position bound only: joint 1 (limits narrowed to +-0.05 rad) rushes at its limit because the EE
  // is pulled sideways with the base pinned; the joint cannot brake within one tick -> empty box. The controller
  // keeps the acceleration limit (priority), flags the conflict, and the overshoot is the braking distance.
  ControllerConfig cfg;
  cfg.brake_aware_position_limits = false;
  cfg.limits.dq_max.head<3>().setConstant(1e-4);
  cfg.limits.dq_min.head<3>().setConstant(-1e-4);
  cfg.limits.q_min[0] = -0.05;
  cfg.limits.q_max[0] = 0.05;
  Loop loop(cfg);
  const Vec3 far = wbl::test::ee_pose(loop.plant.q).position + Vec3(0.0, 0.4, 0.0);
  int conflicts = 0;
  LimitStats s;
  for (int k = 0; k < 3000; ++k) {
    const JointVec dq_prev = loop.ctrl.dq_star();
    ASSERT_EQ(loop.tick(static_reference(far, BaseVec::Zero())), Status::kOk);
    conflicts += loop.out.faults.limits_conflict ? 1 : 0;
    ASSERT_EQ(loop.out.mode, Mode::kTracking);
    check_limits(cfg, dq_prev, loop.out, s);
  }
  std::printf("one-step bound: %d conflict ticks, worst position overshoot %.2e rad, acc excess %.1e\n", conflicts,
              s.pos, s.acc);
  EXPECT_GT(conflicts, 0);
  EXPECT_LE(s.acc, 1e-9);  // the acceleration limit held throughout
  EXPECT_LE(s.vel, 1e-12);
  // The overshoot is bounded by the braking distance from full speed at the acceleration limit (joint 1:
  // 2.175^2 / (2 * 15) = 0.158 rad): exactly what the brake-aware bound below avoids.
  EXPECT_GT(s.pos, 0.0);
  EXPECT_LT(s.pos, 2.175 * 2.175 / (2 * 15.0));

  // Same scenario with the default brake-aware bound: no conflict, no overshoot.
  ControllerConfig safe_cfg = cfg;
  safe_cfg.brake_aware_position_limits = true;
  Loop safe(safe_cfg);
  LimitStats s2;
  for (int k = 0; k < 3000; ++k) {
    const JointVec dq_prev = safe.ctrl.dq_star();
    ASSERT_EQ(safe.tick(static_reference(far, BaseVec::Zero())), Status::kOk);
    check_limits(safe_cfg, dq_prev, safe.out, s2);
  }
  EXPECT_EQ(s2.conflicts, 0);
  EXPECT_LE(s2.pos, 1e-12);
}

// ---- impedance and base command ------------------------------------------------------------------------------------

TEST(Controller, ArmTorqueIsEq8ImpedancePlusGravityAndBaseGetsBodyTwist) {
  Loop loop;
  const Vec3 target = wbl::test::ee_pose(loop.plant.q).position + Vec3(0.05, 0.0, 0.0);
  for (int k = 0; k < 50; ++k) ASSERT_EQ(loop.tick(static_reference(target, BaseVec(0.2, 0.1, 0.3))), Status::kOk);
  // Measured state away from q*: the plant lags by 0.01 rad and moves at other speeds; the base is turned.
  loop.plant.q.tail<7>() = loop.ctrl.q_star().tail<7>() - ArmVec::Constant(0.01);
  loop.plant.q[2] = loop.ctrl.q_star()[2] + 0.01;
  loop.plant.dq.tail<7>() = ArmVec::LinSpaced(-0.2, 0.2);
  const wbl::control::ControllerInput in = loop.plant.input(static_reference(target, BaseVec(0.2, 0.1, 0.3)));
  ASSERT_EQ(loop.ctrl.step(in, loop.out), Status::kOk);
  const ControllerConfig& c = loop.ctrl.config();
  const ArmVec q = Eigen::Map<const ArmVec>(in.arm.q.data());
  const ArmVec dq = Eigen::Map<const ArmVec>(in.arm.dq.data());
  ArmVec g;
  wbl::dynamics::gravity_torque(c.gravity, q, g);
  const ArmVec expected = 8.0 * (loop.out.dq.tail<7>() - dq) + 20.0 * (loop.out.q.tail<7>() - q) + g;
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(loop.out.arm.tau[static_cast<std::size_t>(i)], expected[i], 1e-12);
    EXPECT_EQ(loop.out.arm.q[static_cast<std::size_t>(i)], loop.out.q[3 + i]);
    EXPECT_EQ(loop.out.arm.dq[static_cast<std::size_t>(i)], loop.out.dq[3 + i]);
  }
  EXPECT_EQ(loop.out.arm.hold, 0);
  // Base: dq_b* are world-frame rates; the command is the body twist at the measured yaw.
  const double yaw = in.base.yaw;
  EXPECT_NEAR(loop.out.base.vx, std::cos(yaw) * loop.out.dq[0] + std::sin(yaw) * loop.out.dq[1], 1e-15);
  EXPECT_NEAR(loop.out.base.vy, -std::sin(yaw) * loop.out.dq[0] + std::cos(yaw) * loop.out.dq[1], 1e-15);
  EXPECT_EQ(loop.out.base.wz, loop.out.dq[2]);
  EXPECT_EQ(loop.out.base.stop, 0);
  EXPECT_EQ(loop.out.base.timestamp, in.now);
}

TEST(Controller, ResynchronizesQStarWhenTheMeasuredStateDiverges) {
  Loop loop;
  const ReferenceSample ref = static_reference(wbl::test::ee_pose(loop.plant.q).position, BaseVec::Zero());
  for (int k = 0; k < 10; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  EXPECT_FALSE(loop.out.faults.resynchronized);
  loop.plant.q[wbl::kBaseDof + 1] += 0.3;  // an external push on joint 2 beyond resync_arm = 0.2 rad
  ASSERT_EQ(loop.tick(ref), Status::kOk);
  EXPECT_TRUE(loop.out.faults.resynchronized);
  // q* restarted from the measured state (then integrated one step).
  EXPECT_NEAR(loop.out.q[wbl::kBaseDof + 1], loop.plant.q[wbl::kBaseDof + 1], 0.01);
}

// ---- bad input --------------------------------------------------------------------------------------------------

void expect_safe_command(const ControllerOutput& out, const ArmVec& hold, const ControllerConfig& c) {
  EXPECT_EQ(out.mode, Mode::kSafeStop);
  EXPECT_NE(out.status, Status::kOk);
  EXPECT_TRUE(out.faults.safe_stop());
  EXPECT_EQ(out.base.stop, 1);
  EXPECT_EQ(out.base.vx, 0.0);
  EXPECT_EQ(out.base.vy, 0.0);
  EXPECT_EQ(out.base.wz, 0.0);
  EXPECT_EQ(out.arm.hold, 1);
  EXPECT_TRUE(out.dq.isZero(0.0));
  ArmVec g;
  wbl::dynamics::gravity_torque(c.gravity, hold, g);
  for (int i = 0; i < 7; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_EQ(out.arm.q[k], hold[i]);
    EXPECT_EQ(out.arm.dq[k], 0.0);
    EXPECT_EQ(out.arm.tau[k], g[i]);  // gravity only
  }
}

TEST(Controller, NanOrInfStateGivesSafeCommandAndFault) {
  Loop loop;
  const ReferenceSample ref = static_reference(wbl::test::ee_pose(loop.plant.q).position + Vec3(0.05, 0, 0),
                                               BaseVec(0.1, 0, 0));
  for (int k = 0; k < 20; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  ASSERT_EQ(loop.ctrl.step(loop.plant.input(ref), loop.out), Status::kOk);  // last good measurement = plant.q
  const ArmVec last_good = loop.plant.q.tail<7>();

  auto in = loop.plant.input(ref);
  in.arm.q[3] = NAN;
  EXPECT_EQ(loop.ctrl.step(in, loop.out), Status::kInvalidArgument);
  EXPECT_TRUE(loop.out.faults.state_non_finite);
  expect_safe_command(loop.out, last_good, loop.ctrl.config());  // hold at the last good measurement

  in = loop.plant.input(ref);
  in.base.vx = INFINITY;
  EXPECT_EQ(loop.ctrl.step(in, loop.out), Status::kInvalidArgument);
  EXPECT_TRUE(loop.out.faults.state_non_finite);
  expect_safe_command(loop.out, last_good, loop.ctrl.config());  // arm measurement fine: hold where it is

  in = loop.plant.input(ref);
  in.arm.dq[6] = -INFINITY;
  EXPECT_EQ(loop.ctrl.step(in, loop.out), Status::kInvalidArgument);
  EXPECT_TRUE(loop.out.faults.state_non_finite);
  expect_safe_command(loop.out, last_good, loop.ctrl.config());
}

TEST(Controller, NanReferenceGivesSafeCommandAndFault) {
  Loop loop;
  ReferenceSample ref = static_reference(wbl::test::ee_pose(loop.plant.q).position, BaseVec::Zero());
  for (int k = 0; k < 5; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  for (int field = 0; field < 4; ++field) {
    ReferenceSample bad = ref;
    if (field == 0) bad.ee_position.y() = NAN;
    if (field == 1) bad.ee_velocity.z() = INFINITY;
    if (field == 2) bad.base_pose[2] = NAN;
    if (field == 3) bad.t = NAN;
    EXPECT_EQ(loop.ctrl.step(loop.plant.input(bad), loop.out), Status::kInvalidArgument);
    EXPECT_TRUE(loop.out.faults.reference_non_finite);
    EXPECT_FALSE(loop.out.faults.state_non_finite);
    expect_safe_command(loop.out, loop.plant.q.tail<7>(), loop.ctrl.config());
  }
}

// A room around the start (EE at about (0.69, 0, 1.0) m, base at the origin), frame W.
ControllerConfig room_config() {
  ControllerConfig c;
  c.workspace.x_min = -1.0;
  c.workspace.x_max = 2.0;
  c.workspace.y_min = -1.0;
  c.workspace.y_max = 1.0;
  c.workspace.ee_z_min = 0.0;
  c.workspace.ee_z_max = 1.5;
  return c;
}

TEST(Controller, AReferenceOutsideTheWorkspaceGivesASafeStopWithTheWorkspaceFault) {
  Loop loop(room_config());
  const Vec3 p0 = wbl::test::ee_pose(loop.plant.q).position;
  ASSERT_TRUE(wbl::control::contains_ee(loop.ctrl.config().workspace, p0));
  const ReferenceSample ref = static_reference(p0 + Vec3(0.05, 0, 0), BaseVec(0.1, 0, 0));
  for (int k = 0; k < 50; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  ASSERT_GT(loop.ctrl.dq_star().norm(), 0.01);  // moving toward the reference
  struct Case {
    const char* what;
    ReferenceSample ref;
  };
  ReferenceSample ee_x = ref, ee_z = ref, base_y = ref;
  ee_x.ee_position.x() = 2.0 + 1e-9;  // just beyond x_max
  ee_z.ee_position.z() = 1.6;         // above ee_z_max
  base_y.base_pose[1] = -1.2;         // base beyond y_min, EE inside
  for (const Case& c : {Case{"EE x", ee_x}, Case{"EE z", ee_z}, Case{"base y", base_y}}) {
    EXPECT_EQ(loop.ctrl.step(loop.plant.input(c.ref), loop.out), Status::kInvalidArgument) << c.what;
    EXPECT_TRUE(loop.out.faults.reference_outside_workspace) << c.what;
    EXPECT_TRUE(loop.out.faults.safe_stop()) << c.what;
    EXPECT_TRUE(loop.out.faults.any()) << c.what;
    EXPECT_FALSE(loop.out.faults.reference_non_finite) << c.what;
    EXPECT_EQ(loop.out.status, Status::kInvalidArgument) << c.what;
    expect_safe_command(loop.out, loop.plant.q.tail<7>(), loop.ctrl.config());  // base stop, arm hold, gravity
  }
  // On the faces: inside (inclusive), tracking.
  ReferenceSample face = ref;
  face.base_pose[1] = -1.0;
  EXPECT_EQ(loop.ctrl.step(loop.plant.input(face), loop.out), Status::kOk);
  EXPECT_FALSE(loop.out.faults.reference_outside_workspace);
  EXPECT_EQ(loop.out.mode, Mode::kTracking);
  // A NaN reference is reference_non_finite alone, not also "outside".
  ReferenceSample nan_ref = ref;
  nan_ref.ee_position.x() = NAN;
  EXPECT_EQ(loop.ctrl.step(loop.plant.input(nan_ref), loop.out), Status::kInvalidArgument);
  EXPECT_TRUE(loop.out.faults.reference_non_finite);
  EXPECT_FALSE(loop.out.faults.reference_outside_workspace);
}

TEST(Controller, TrackingResumesFromTheMeasuredStateWhenTheReferenceComesBackInsideTheWorkspace) {
  Loop loop(room_config());
  const Vec3 target = wbl::test::ee_pose(loop.plant.q).position + Vec3(0.1, 0, 0);
  const ReferenceSample ref = static_reference(target, BaseVec(0.2, 0, 0));
  for (int k = 0; k < 200; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  ASSERT_GT(loop.ctrl.dq_star().norm(), 0.05);  // moving
  ReferenceSample away = ref;
  away.ee_position.x() = 5.0;  // a reference leading out of the room
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(loop.tick(away), Status::kInvalidArgument);
    EXPECT_TRUE(loop.out.faults.reference_outside_workspace);
    EXPECT_TRUE(loop.out.dq.isZero(0.0)) << "the safe stop commands rest";
  }
  EXPECT_TRUE(loop.ctrl.dq_star().isZero(0.0));
  // Back inside: q* restarts from the measured state at rest (as after every safe stop).
  ASSERT_EQ(loop.tick(ref), Status::kOk);
  EXPECT_FALSE(loop.out.faults.reference_outside_workspace);
  EXPECT_TRUE(loop.out.faults.resynchronized);
  EXPECT_EQ(loop.out.mode, Mode::kTracking);
  EXPECT_EQ(loop.out.base.stop, 0);
  EXPECT_EQ(loop.out.arm.hold, 0);
  const auto& l = loop.ctrl.config().limits;
  for (int i = 0; i < wbl::kDof; ++i) EXPECT_LE(std::fabs(loop.out.dq[i]), l.ddq_max[i] * kDt + 1e-12);
  // And it tracks the reference again.
  for (int k = 0; k < 4000; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  EXPECT_LT((wbl::test::ee_pose(loop.plant.q).position - target).norm(), 1e-3);
  EXPECT_FALSE(loop.out.faults.safe_stop());
}

TEST(Controller, InvalidStateGivesSafeCommandAndFault) {
  Loop loop;
  const ReferenceSample ref = static_reference(wbl::test::ee_pose(loop.plant.q).position, BaseVec::Zero());
  for (int k = 0; k < 5; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  auto in = loop.plant.input(ref);
  in.base.valid = 0;
  EXPECT_EQ(loop.ctrl.step(in, loop.out), Status::kInvalidArgument);
  EXPECT_TRUE(loop.out.faults.state_invalid);
  expect_safe_command(loop.out, loop.plant.q.tail<7>(), loop.ctrl.config());
  // Invalid arm state: its content must not be used -> hold at the last valid measurement.
  const ArmVec last_good = loop.plant.q.tail<7>();
  in = loop.plant.input(ref);
  in.arm.valid = 0;
  in.arm.q.fill(123.0);  // garbage
  EXPECT_EQ(loop.ctrl.step(in, loop.out), Status::kInvalidArgument);
  EXPECT_TRUE(loop.out.faults.state_invalid);
  expect_safe_command(loop.out, last_good, loop.ctrl.config());
}

TEST(Controller, RecoversFromASafeStopAtRestFromTheMeasuredState) {
  Loop loop;
  const ReferenceSample ref = static_reference(wbl::test::ee_pose(loop.plant.q).position + Vec3(0.1, 0, 0),
                                               BaseVec(0.2, 0, 0));
  for (int k = 0; k < 200; ++k) ASSERT_EQ(loop.tick(ref), Status::kOk);
  ASSERT_GT(loop.ctrl.dq_star().norm(), 0.05);  // moving
  auto bad = loop.plant.input(ref);
  bad.arm.q[0] = NAN;
  EXPECT_EQ(loop.ctrl.step(bad, loop.out), Status::kInvalidArgument);
  loop.plant.dq.setZero();  // the safe stop stopped the robot
  ASSERT_EQ(loop.tick(ref), Status::kOk);
  EXPECT_TRUE(loop.out.faults.resynchronized);
  EXPECT_EQ(loop.out.mode, Mode::kTracking);
  // Restarted from dq* = 0: this tick's command is within one acceleration step.
  const auto& l = loop.ctrl.config().limits;
  for (int i = 0; i < wbl::kDof; ++i) EXPECT_LE(std::fabs(loop.out.dq[i]), l.ddq_max[i] * kDt + 1e-12);
}

TEST(Controller, NotReadyBeforeConfigureAndResetGivesSafeCommand) {
  Controller ctrl;
  KinematicPlant plant;
  plant.q = wbl::test::start_configuration();
  ControllerOutput out;
  const ReferenceSample ref = static_reference(Vec3(0.5, 0, 0.5), BaseVec::Zero());
  EXPECT_EQ(ctrl.reset(plant.base_state(), plant.arm_state()), Status::kNotInitialized);
  EXPECT_EQ(ctrl.step(plant.input(ref), out), Status::kNotInitialized);
  EXPECT_TRUE(out.faults.not_ready);
  expect_safe_command(out, plant.q.tail<7>(), ControllerConfig{});
  ASSERT_EQ(ctrl.configure(ControllerConfig{}), Status::kOk);
  EXPECT_EQ(ctrl.step(plant.input(ref), out), Status::kNotInitialized);  // configured, not reset
  auto bad = plant.arm_state();
  bad.q[2] = NAN;
  EXPECT_EQ(ctrl.reset(plant.base_state(), bad), Status::kInvalidArgument);
  EXPECT_FALSE(ctrl.ready());
  ASSERT_EQ(ctrl.reset(plant.base_state(), plant.arm_state()), Status::kOk);
  EXPECT_EQ(ctrl.step(plant.input(ref), out), Status::kOk);
}

// ---- configuration -------------------------------------------------------------------------------------------------

TEST(ControllerConfig, RefusesInconsistentLimitsBadGainsAndNan) {
  Controller ctrl;
  ASSERT_EQ(ctrl.configure(ControllerConfig{}), Status::kOk);
  int refused = 0;
  auto expect_refused = [&](const char* what, auto&& mutate) {
    ControllerConfig c;
    mutate(c);
    EXPECT_EQ(ctrl.configure(c), Status::kInvalidConfig) << what;
    refused += 1;
  };
  expect_refused("q_min > q_max", [](ControllerConfig& c) { c.limits.q_min[2] = c.limits.q_max[2] + 0.1; });
  expect_refused("dq_min > dq_max", [](ControllerConfig& c) { c.limits.dq_min[4] = 3.0; });
  expect_refused("dq_max < 0", [](ControllerConfig& c) { c.limits.dq_max[0] = -0.1; });
  expect_refused("ddq_min > ddq_max", [](ControllerConfig& c) { c.limits.ddq_min[7] = 30.0; });
  expect_refused("ddq_max = 0", [](ControllerConfig& c) { c.limits.ddq_max[1] = 0.0; });
  expect_refused("NaN limit", [](ControllerConfig& c) { c.limits.dq_max[9] = NAN; });
  expect_refused("clik kp = 0", [](ControllerConfig& c) { c.clik_kp[3] = 0.0; });
  expect_refused("clik kv < 0", [](ControllerConfig& c) { c.clik_kv[0] = -1.0; });
  expect_refused("clik kp NaN", [](ControllerConfig& c) { c.clik_kp[5] = NAN; });
  expect_refused("impedance kp <= 0", [](ControllerConfig& c) { c.impedance_kp[6] = 0.0; });
  expect_refused("impedance kd inf", [](ControllerConfig& c) { c.impedance_kd[0] = INFINITY; });
  expect_refused("tau_max <= 0", [](ControllerConfig& c) { c.tau_max[4] = -12.0; });
  expect_refused("dt <= 0", [](ControllerConfig& c) { c.dt = 0.0; });
  expect_refused("dt NaN", [](ControllerConfig& c) { c.dt = NAN; });
  expect_refused("filter tau < 0", [](ControllerConfig& c) { c.ee_velocity_filter_tau = -0.01; });
  expect_refused("feed-forward < 0", [](ControllerConfig& c) { c.clik_velocity_feedforward = -1.0; });
  expect_refused("non-orthonormal EE rotation", [](ControllerConfig& c) { c.ee_rotation(0, 0) *= 1.01; });
  expect_refused("reflection as EE rotation", [](ControllerConfig& c) { c.ee_rotation.col(0) *= -1.0; });
  expect_refused("posture outside limits", [](ControllerConfig& c) { c.q_posture[3] = 0.5; });
  expect_refused("mount NaN", [](ControllerConfig& c) { c.mount.z = NAN; });
  expect_refused("negative link mass", [](ControllerConfig& c) { c.gravity.links[0].mass = -1.0; });
  expect_refused("base tracking weight 0", [](ControllerConfig& c) { c.base_tracking_weight = 0.0; });
  expect_refused("posture weight NaN", [](ControllerConfig& c) { c.posture_weight = NAN; });
  expect_refused("level-2 gain 0", [](ControllerConfig& c) { c.level2_gain = 0.0; });
  expect_refused("level-2 gain above 1/dt", [](ControllerConfig& c) { c.level2_gain = 1.01 / c.dt; });
  expect_refused("level-2 gain NaN", [](ControllerConfig& c) { c.level2_gain = NAN; });
  expect_refused("unknown level-2 target", [](ControllerConfig& c) {
    c.level2_target = static_cast<wbl::control::Level2Target>(7);
  });
  expect_refused("resync threshold 0", [](ControllerConfig& c) { c.resync_arm = 0.0; });
  expect_refused("hqp max_iterations 0", [](ControllerConfig& c) { c.hqp.max_iterations = 0; });
  std::printf("%d bad configurations refused\n", refused);
  // The previous (valid) configuration is kept and still works.
  EXPECT_EQ(ctrl.config().dt, kDt);
  EXPECT_EQ(ctrl.config().clik_kp[3], 4.0);
}

TEST(ControllerConfig, RefusesANonFiniteOrEmptyWorkspaceAndKeepsThePreviousOne) {
  Controller ctrl;
  ASSERT_EQ(ctrl.configure(room_config()), Status::kOk);
  auto expect_refused = [&](const char* what, auto&& mutate) {
    ControllerConfig c;
    mutate(c.workspace);
    EXPECT_EQ(ctrl.configure(c), Status::kInvalidConfig) << what;
  };
  using wbl::control::Workspace;
  expect_refused("x_min NaN", [](Workspace& w) { w.x_min = NAN; });
  expect_refused("y_max +Inf", [](Workspace& w) { w.y_max = INFINITY; });
  expect_refused("ee_z_min -Inf", [](Workspace& w) { w.ee_z_min = -INFINITY; });
  expect_refused("x inverted", [](Workspace& w) { std::swap(w.x_min, w.x_max); });
  expect_refused("y inverted", [](Workspace& w) { w.y_min = 1.0, w.y_max = -1.0; });
  expect_refused("z inverted", [](Workspace& w) { w.ee_z_min = 2.0, w.ee_z_max = 1.0; });
  expect_refused("zero-width x", [](Workspace& w) { w.x_min = w.x_max = 0.5; });
  EXPECT_EQ(ctrl.config().workspace.x_max, 2.0) << "the previous configuration is kept";
  EXPECT_EQ(ctrl.config().workspace.ee_z_max, 1.5);
}

TEST(ControllerConfig, DefaultsAreThePapersValues) {
  const ControllerConfig c;
  EXPECT_TRUE(c.clik_kp.isApprox(wbl::TaskVec::Constant(4.0)));
  EXPECT_TRUE(c.clik_kv.isApprox(wbl::TaskVec::Constant(1.0)));
  EXPECT_TRUE(c.impedance_kp.isApprox(ArmVec::Constant(20.0)));
  EXPECT_TRUE(c.impedance_kd.isApprox(ArmVec::Constant(8.0)));
  EXPECT_EQ(c.dt, 1e-3);
  EXPECT_EQ(c.mount.x, 0.3875);
  EXPECT_TRUE(c.base_tracking);
  EXPECT_EQ(c.base_tracking_weight, 1.0);  // H_b = 1
  EXPECT_EQ(c.posture_weight, 1.0);        // H_a = 1
  // A documented deviation: brake-aware level-2 targets instead of eq. 7's one-step ones (Level2Target::kOneStep).
  EXPECT_EQ(c.level2_target, wbl::control::Level2Target::kBrakeAware);
  // Fixed EE orientation: the hand TCP at the ready pose with yaw 0: gripper pointing down.
  EXPECT_NEAR(c.ee_rotation(2, 2), -1.0, 1e-12);
  EXPECT_NEAR(c.limits.dq_max[2], 3.0, 0.0);
  EXPECT_NEAR(std::hypot(c.limits.dq_max[0], c.limits.dq_max[1]), 1.5, 1e-12);  // norm-consistent base box
  // Workspace: the model plausibility bounds (wbl/model/plausibility.hpp), not a room.
  namespace plausible = wbl::model::plausible;
  EXPECT_EQ(c.workspace.x_min, -plausible::kWorkspaceHalfExtent);
  EXPECT_EQ(c.workspace.x_max, plausible::kWorkspaceHalfExtent);
  EXPECT_EQ(c.workspace.y_min, -plausible::kWorkspaceHalfExtent);
  EXPECT_EQ(c.workspace.y_max, plausible::kWorkspaceHalfExtent);
  EXPECT_EQ(c.workspace.ee_z_min, plausible::kEeMinZ);
  EXPECT_EQ(c.workspace.ee_z_max, plausible::kEeMaxZ);
}

// ---- allocation -------------------------------------------------------------------------------------------------

TEST(Controller, ZeroAllocationsPerStepIncludingFaultAndSaturationPaths) {
  Loop loop;
  Controller unready;
  const Vec3 p0 = wbl::test::ee_pose(loop.plant.q).position;
  ControllerOutput out2;
  int safe_ticks = 0, saturated_ticks = 0;
  wbl::test::AllocGuard guard;
  for (int k = 0; k < 6000; ++k) {
    // 0-2 s nearby target, 2-4 s far target (saturation), every 97th tick a NaN state, every 89th a NaN reference,
    // every 83rd an invalid state, every 79th a reference outside the workspace; plus an unconfigured controller
    // every tick.
    ReferenceSample ref = static_reference(k < 2000 ? p0 + Vec3(0.03, 0.0, 0.0) : p0 + Vec3(2.0, -1.5, 0.3),
                                           BaseVec(0.1, 0.0, k < 4000 ? 0.0 : 1.0));
    auto in = loop.plant.input(ref);
    if (k % 97 == 0) in.arm.q[1] = NAN;
    if (k % 89 == 0) in.reference.ee_position.x() = NAN;
    if (k % 83 == 0) in.base.valid = 0;
    if (k % 79 == 0) in.reference.base_pose[0] = 2.0 * wbl::model::plausible::kWorkspaceHalfExtent;
    (void)loop.ctrl.step(in, loop.out);
    safe_ticks += loop.out.mode == Mode::kSafeStop ? 1 : 0;
    saturated_ticks += loop.out.hqp_flags.level_unreachable ? 1 : 0;
    loop.plant.apply(loop.out, kDt);
    (void)unready.step(in, out2);
  }
  guard.disarm();
  std::printf("safe-stop ticks %d, saturated ticks %d\n", safe_ticks, saturated_ticks);
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
  EXPECT_GT(safe_ticks, 150);
  EXPECT_GT(saturated_ticks, 500);
}

}  // namespace
