// The governed reference clock: it plays at the nominal rate while the reference is within the speed caps and the
// robot on it, slows so that the reference's run-time speed meets the cap, starts slowing before a fast part seen
// in its look-ahead, waits for a robot that lags, comes back without a jump, and never changes its rate faster
// than rate_accel.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wbl/skill/reference_clock.hpp"

namespace {

using wbl::BaseVec;
using wbl::ReferenceSample;
using wbl::Vec3;
using wbl::skill::ReferenceClock;
using wbl::skill::ReferenceClockLimits;

constexpr double kDt = 1e-3;

ReferenceSample sample(double speed_per_tau, const Vec3& p = Vec3::Zero(), const BaseVec& base = BaseVec::Zero()) {
  ReferenceSample s;
  s.ee_position = p;
  s.ee_velocity = Vec3(speed_per_tau, 0.0, 0.0);
  s.base_pose = base;
  return s;
}

TEST(ReferenceClock, StaysExactlyAtTheNominalRateWhileTheReferenceIsSlowAndTheRobotOnIt) {
  ReferenceClock c;
  c.reset(0.83, ReferenceClockLimits{});
  for (int k = 0; k < 1000; ++k) {
    const auto t = c.update(sample(0.5), sample(0.9), 0.5, Vec3(0.01, 0, 0), kDt);
    EXPECT_FALSE(t.speed_limited);
    EXPECT_FALSE(t.lag_limited);
  }
  EXPECT_EQ(c.rate(), 0.83);  // bit-exact: the same arithmetic as a fixed time_rate
}

TEST(ReferenceClock, SlowsUntilTheRunTimeSpeedMeetsTheCapAndNeverChangesFasterThanRateAccel) {
  ReferenceClockLimits lim;
  ReferenceClock c;
  c.reset(1.0, lim);
  double prev = c.rate();
  for (int k = 0; k < 2000; ++k) {
    (void)c.update(sample(2.5), sample(2.5), 0.5, Vec3::Zero(), kDt);
    EXPECT_LE(std::fabs(c.rate() - prev), lim.rate_accel * kDt + 1e-15);
    prev = c.rate();
  }
  EXPECT_NEAR(c.rate() * 2.5, lim.ee_speed_cap, 1e-12);
  // Back to a slow reference: the rate returns to nominal, again within rate_accel.
  for (int k = 0; k < 2000; ++k) {
    (void)c.update(sample(0.2), sample(0.2), 0.5, Vec3::Zero(), kDt);
    EXPECT_LE(std::fabs(c.rate() - prev), lim.rate_accel * kDt + 1e-15);
    prev = c.rate();
  }
  EXPECT_EQ(c.rate(), 1.0);
}

TEST(ReferenceClock, AFastPartInTheLookAheadSlowsTheClockBeforeItArrives) {
  ReferenceClock c;
  c.reset(1.0, ReferenceClockLimits{});
  const auto t = c.update(sample(0.1), sample(3.0), 0.5, Vec3::Zero(), kDt);
  EXPECT_TRUE(t.speed_limited);
  EXPECT_NEAR(t.rate_cap, 1.0 / 3.0, 1e-12);
  EXPECT_LT(c.rate(), 1.0);
}

TEST(ReferenceClock, TheBaseSpeedAndYawRateCapsApplyOverTheLookAhead) {
  ReferenceClockLimits lim;
  ReferenceClock c;
  c.reset(1.0, lim);
  // 1 m of base travel in 0.5 s of reference time = 2 m/s at rate 1: the cap allows rate 0.5.
  auto t = c.update(sample(0.0), sample(0.0, Vec3::Zero(), BaseVec(1.0, 0.0, 0.0)), 0.5, Vec3::Zero(), kDt);
  EXPECT_NEAR(t.rate_cap, lim.base_speed_cap / 2.0, 1e-12);
  // 2 rad of yaw in 0.5 s = 4 rad/s: rate 0.25.
  t = c.update(sample(0.0), sample(0.0, Vec3::Zero(), BaseVec(0.0, 0.0, 2.0)), 0.5, Vec3::Zero(), kDt);
  EXPECT_NEAR(t.rate_cap, lim.yaw_rate_cap / 4.0, 1e-12);
}

TEST(ReferenceClock, WaitsForALaggingRobotAndResumesWithoutAJump) {
  ReferenceClockLimits lim;
  ReferenceClock c;
  c.reset(1.0, lim);
  double prev = c.rate();
  for (int k = 0; k < 1000; ++k) {  // the EE is 0.5 m behind: the clock slows to a tenth
    const auto t = c.update(sample(0.1), sample(0.1), 0.5, Vec3(0.5, 0, 0), kDt);
    EXPECT_TRUE(t.lag_limited);
    EXPECT_LE(std::fabs(c.rate() - prev), lim.rate_accel * kDt + 1e-15);
    prev = c.rate();
  }
  EXPECT_NEAR(c.rate(), lim.lag_tolerance / 0.5, 1e-12);
  for (int k = 0; k < 1000; ++k) {
    (void)c.update(sample(0.1), sample(0.1), 0.5, Vec3(0.01, 0, 0), kDt);
    EXPECT_LE(std::fabs(c.rate() - prev), lim.rate_accel * kDt + 1e-15);
    prev = c.rate();
  }
  EXPECT_EQ(c.rate(), 1.0);
}

TEST(ReferenceClock, ANonFiniteSampleStopsTheClockGradually) {
  ReferenceClock c;
  c.reset(1.0, ReferenceClockLimits{});
  ReferenceSample bad = sample(0.1);
  bad.ee_position.x() = std::nan("");
  const auto t = c.update(bad, sample(0.1), 0.5, Vec3::Zero(), kDt);
  EXPECT_EQ(t.rate_cap, 0.0);
  EXPECT_GE(c.rate(), 1.0 - ReferenceClockLimits{}.rate_accel * kDt - 1e-15);  // no step, a ramp
}

TEST(ReferenceClock, AHoldPointBringsTheClockToRestThereWithinTheSlewBound) {
  ReferenceClockLimits lim;
  ReferenceClock c;
  c.reset(1.0, lim);
  const double hold = 2.0;
  double tau = 0.0, prev = c.rate();
  bool holding_seen = false;
  for (int k = 0; k < 5000; ++k) {
    const auto t = c.update(sample(0.1), sample(0.1), 0.5, Vec3::Zero(), kDt, hold - tau);
    holding_seen = holding_seen || t.holding;
    EXPECT_LE(std::fabs(c.rate() - prev), lim.rate_accel * kDt + 1e-12) << "tick " << k;
    prev = c.rate();
    tau = std::min(tau + c.rate() * kDt, hold);
  }
  EXPECT_TRUE(holding_seen);
  EXPECT_NEAR(tau, hold, 1e-3);
  EXPECT_LT(c.rate(), 1e-3);
  // Released (a new goal): back to nominal within the slew bound.
  for (int k = 0; k < 1000; ++k) (void)c.update(sample(0.1), sample(0.1), 0.5, Vec3::Zero(), kDt);
  EXPECT_EQ(c.rate(), 1.0);
}

TEST(ReferenceClock, SeededRandomInputsKeepTheRateInItsRangeAndItsSlewBound) {
  std::mt19937_64 rng(1224);
  std::uniform_real_distribution<double> u(0.0, 4.0);
  ReferenceClockLimits lim;
  ReferenceClock c;
  c.reset(0.72, lim);
  double prev = c.rate();
  for (int k = 0; k < 20000; ++k) {
    const BaseVec ahead_base(u(rng) - 2.0, u(rng) - 2.0, u(rng) - 2.0);
    (void)c.update(sample(u(rng)), sample(u(rng), Vec3::Zero(), ahead_base), 0.5 * u(rng) / 4.0,
                   Vec3(0.1 * u(rng), 0, 0), kDt);
    EXPECT_GE(c.rate(), 0.0);
    EXPECT_LE(c.rate(), 0.72);
    EXPECT_LE(std::fabs(c.rate() - prev), lim.rate_accel * kDt + 1e-15);
    prev = c.rate();
  }
}

}  // namespace
