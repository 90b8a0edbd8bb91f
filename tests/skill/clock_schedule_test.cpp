// The clock's schedule: the person's due points as a piecewise-linear map from run time to reference time, each
// segment's slope in [0, nominal]; without due points every mapping is the nominal rate's, bit for bit; the clock
// driven by its cap arrives at a due point at the person's time; a due point is retired once reached.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wbl/skill/clock_schedule.hpp"
#include "wbl/skill/reference_clock.hpp"

namespace wbl::skill {
namespace {

constexpr hal::TimeUs us(double s) { return static_cast<hal::TimeUs>(s * 1e6 + 0.5); }

TEST(ClockSchedule, WithoutDuePointsEveryMappingIsTheNominalRatesBitForBit) {
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 30.0), r(0.05, 2.0);
  for (int i = 0; i < 1000; ++i) {
    ClockSchedule s;
    const double rate = r(rng);
    s.reset(rate);
    const hal::TimeUs now = us(u(rng)), t = now + us(u(rng));
    const double tau_now = u(rng);
    const double ahead = (static_cast<double>(t) - static_cast<double>(now)) * 1e-6;
    EXPECT_EQ(s.tau_at(now, tau_now, t), tau_now + rate * ahead);
    EXPECT_EQ(s.rate_cap(now, tau_now), rate);
    EXPECT_EQ(s.rate_at_tau(now, tau_now, tau_now + 3.0), rate);
    EXPECT_TRUE(s.empty());
  }
}

TEST(ClockSchedule, IsPiecewiseLinearThroughTheDuePointsAndNominalAfterTheLast) {
  ClockSchedule s;
  s.reset(1.0);
  s.set(1, us(28.0), 23.172);  // a place due at 28 s
  s.set(0, us(23.9), 19.754);  // a pick due at 23.9 s
  const hal::TimeUs now = us(15.0);
  const double tau_now = 12.45;
  const double first = (19.754 - 12.45) / 8.9, second = (23.172 - 19.754) / 4.1;
  EXPECT_NEAR(s.rate_cap(now, tau_now), first, 1e-12);
  EXPECT_NEAR(s.tau_at(now, tau_now, us(20.0)), tau_now + first * 5.0, 1e-9);
  EXPECT_NEAR(s.tau_at(now, tau_now, us(23.9)), 19.754, 1e-9);
  EXPECT_NEAR(s.tau_at(now, tau_now, us(26.0)), 19.754 + second * 2.1, 1e-9);
  EXPECT_NEAR(s.tau_at(now, tau_now, us(30.0)), 23.172 + 2.0, 1e-9) << "nominal after the last due point";
  EXPECT_NEAR(s.rate_at_tau(now, tau_now, 19.754), first, 1e-12) << "the segment that reaches the pick";
  EXPECT_NEAR(s.rate_at_tau(now, tau_now, 21.0), second, 1e-12);
  EXPECT_EQ(s.rate_at_tau(now, tau_now, 24.0), 1.0);
  for (double t : {16.0, 23.9, 25.0, 28.0, 29.5}) {
    const hal::TimeUs back = s.time_at(now, tau_now, s.tau_at(now, tau_now, us(t)));
    EXPECT_LE(std::llabs(static_cast<long long>(back) - static_cast<long long>(us(t))), 1) << t;
  }
}

TEST(ClockSchedule, ADuePointThatWouldNeedAFasterClockIsReachedLateNeverAboveNominal) {
  ClockSchedule s;
  s.reset(0.8);
  s.set(0, us(12.0), 20.0);  // 10 s of tau in 2 s: needs 5x
  EXPECT_EQ(s.rate_cap(us(10.0), 10.0), 0.8);
  EXPECT_NEAR(s.tau_at(us(10.0), 10.0, us(12.0)), 11.6, 1e-12);
  // A due point already behind the clock in reference time holds it (slope 0) until its time.
  s.set(0, us(12.0), 9.0);
  EXPECT_EQ(s.rate_cap(us(10.0), 10.0), 0.0);
}

TEST(ClockSchedule, RetiresADuePointOnceTheClockOrTheRunTimeReachesIt) {
  ClockSchedule s;
  s.reset(1.0);
  s.set(0, us(10.0), 8.0);
  s.retire(us(9.0), 7.5);
  EXPECT_TRUE(s.due(0).set);
  s.retire(us(9.0), 8.0);
  EXPECT_FALSE(s.due(0).set) << "the clock got there";
  s.set(0, us(10.0), 8.0);
  s.retire(us(10.0), 7.9);
  EXPECT_FALSE(s.due(0).set) << "its time has come";
}

TEST(ClockSchedule, KeepsOrderRefusesADuePointThatWouldRunTheScheduleBackwards) {
  ClockSchedule s;
  s.reset(1.0);
  s.set(1, us(28.0), 23.0);
  EXPECT_TRUE(s.keeps_order(0, us(24.0), 19.0));
  EXPECT_FALSE(s.keeps_order(0, us(24.0), 23.5)) << "earlier in run time, later in reference time";
  EXPECT_FALSE(s.keeps_order(0, us(28.0), 20.0)) << "the same run time";
  EXPECT_TRUE(s.keeps_order(1, us(24.0), 23.5)) << "a slot's own due point is replaced, not compared";
}

TEST(ClockSchedule, TheGovernedClockArrivesAtTheDuePointAtThePersonsTime) {
  // The clock as the skill drives it: rate capped by the schedule each tick, tau advanced by the rate.
  ReferenceClock clock;
  ReferenceClockLimits limits;
  clock.reset(1.0, limits);
  ClockSchedule s;
  s.reset(1.0);
  const hal::TimeUs due = us(31.7);
  s.set(0, due, 24.34);
  double tau = 20.8;
  ReferenceSample still;
  still.ee_position.setZero();
  still.ee_velocity.setZero();
  still.base_pose.setZero();
  double at_due = -1.0;
  for (hal::TimeUs now = us(25.0); now <= us(33.0); now += 1000) {
    if (now == due) at_due = tau;
    s.retire(now, tau);
    const ClockTick t = clock.update(still, still, 0.5, Vec3::Zero(), 1e-3, ReferenceClock::kNoHold, s.rate_cap(now, tau));
    if (now < us(31.0)) {
      EXPECT_TRUE(t.scheduled);
      EXPECT_FALSE(t.speed_limited) << "a scheduled clock is not a speed-capped one";
    }
    tau += clock.rate() * 1e-3;
  }
  EXPECT_NEAR(at_due, 24.34, 2e-3) << "on time to within the rate changes' lag";
}

}  // namespace
}  // namespace wbl::skill
