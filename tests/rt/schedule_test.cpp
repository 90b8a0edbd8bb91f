// The pure scheduling logic on hand-written timelines: releases, overruns, the skip-not-burst catch-up policy and
// the consecutive-overrun watchdog.
#include <gtest/gtest.h>

#include "wbl/rt/schedule.hpp"

namespace {

using wbl::rt::Nanos;
using wbl::rt::Schedule;
using wbl::rt::ScheduleConfig;
constexpr Nanos kSchedulePeriod = 1'000'000;

Schedule make(std::uint32_t watchdog = 3, Nanos start = 5 * kSchedulePeriod) {
  Schedule s;
  ScheduleConfig c;
  c.period = kSchedulePeriod;
  c.watchdog_overruns = watchdog;
  EXPECT_EQ(s.configure(c), wbl::Status::kOk);
  s.start(start);
  return s;
}

TEST(Schedule, RejectsNonPositivePeriod) {
  Schedule s;
  ScheduleConfig c;
  c.period = 0;
  EXPECT_EQ(s.configure(c), wbl::Status::kInvalidConfig);
  c.period = -5;
  EXPECT_EQ(s.configure(c), wbl::Status::kInvalidConfig);
}

TEST(Schedule, OnTimeTicksReleaseOnAFixedGridWithoutDrift) {
  Schedule s = make();
  for (int k = 0; k < 1000; ++k) {
    const Nanos r = s.next_release();
    ASSERT_EQ(r, 5 * kSchedulePeriod + k * kSchedulePeriod);
    // Jittery but on-time: late wake by up to 0.3 T, body 0.5 T.
    const Nanos wake = r + (k % 4) * kSchedulePeriod / 10;
    const auto t = s.finish(wake, wake + kSchedulePeriod / 2);
    EXPECT_FALSE(t.overrun);
    EXPECT_EQ(t.missed_after, 0u);
  }
  EXPECT_EQ(s.ticks(), 1000);
  EXPECT_EQ(s.overruns(), 0);
  EXPECT_EQ(s.missed_periods(), 0);
}

TEST(Schedule, EndingExactlyAtTheDeadlineIsNotAnOverrun) {
  Schedule s = make();
  const Nanos r = s.next_release();
  const auto t = s.finish(r, r + kSchedulePeriod);
  EXPECT_FALSE(t.overrun);
  EXPECT_EQ(s.next_release(), r + kSchedulePeriod);
}

TEST(Schedule, OverrunByPartOfAPeriodSkipsExactlyOneRelease) {
  Schedule s = make();
  const Nanos r = s.next_release();
  const auto t = s.finish(r, r + kSchedulePeriod + 1);  // 1 ns past the deadline
  EXPECT_TRUE(t.overrun);
  EXPECT_EQ(t.missed_after, 1u);
  EXPECT_EQ(s.next_release(), r + 2 * kSchedulePeriod);  // r+T was missed: not run late, not run twice
  EXPECT_EQ(s.missed_before_next(), 1u);
  EXPECT_EQ(s.overruns(), 1);
  EXPECT_EQ(s.missed_periods(), 1);
}

TEST(Schedule, LongOverrunSkipsAllPassedReleasesAndNeverBursts) {
  Schedule s = make();
  const Nanos r = s.next_release();
  const auto t = s.finish(r, r + 4 * kSchedulePeriod + kSchedulePeriod / 3);  // 4.33 periods
  EXPECT_TRUE(t.overrun);
  EXPECT_EQ(t.missed_after, 4u);  // r+T, r+2T, r+3T, r+4T skipped
  EXPECT_EQ(s.next_release(), r + 5 * kSchedulePeriod);
  EXPECT_EQ(s.next_slot(), 5);
  // The next tick is on time again: nothing is missed before the one after.
  const Nanos r2 = s.next_release();
  const auto t2 = s.finish(r2, r2 + kSchedulePeriod / 2);
  EXPECT_FALSE(t2.overrun);
  EXPECT_EQ(s.missed_before_next(), 0u);
  EXPECT_EQ(s.next_release(), r + 6 * kSchedulePeriod);
  EXPECT_EQ(s.missed_periods(), 4);
  EXPECT_EQ(s.ticks(), 2);
}

TEST(Schedule, EndingExactlyOnALaterReleaseRunsThatReleaseImmediately) {
  Schedule s = make();
  const Nanos r = s.next_release();
  const auto t = s.finish(r, r + 2 * kSchedulePeriod);
  EXPECT_TRUE(t.overrun);
  EXPECT_EQ(t.missed_after, 1u);
  EXPECT_EQ(s.next_release(), r + 2 * kSchedulePeriod);  // == end: no sleep, no extra skip
}

TEST(Schedule, LateWakeUpThatMissesTheDeadlineCountsAsOverrun) {
  Schedule s = make();
  const Nanos r = s.next_release();
  const auto t = s.finish(r + kSchedulePeriod + kSchedulePeriod / 2, r + kSchedulePeriod + kSchedulePeriod / 2 + 10);  // woke 1.5 T late, tiny body
  EXPECT_TRUE(t.overrun);
  EXPECT_EQ(t.latency(), kSchedulePeriod + kSchedulePeriod / 2);
  EXPECT_EQ(t.execution(), 10);
  EXPECT_EQ(s.next_release(), r + 2 * kSchedulePeriod);
}

TEST(Schedule, WatchdogTripsAfterKConsecutiveOverrunsAndLatches) {
  Schedule s = make(3);
  for (int i = 0; i < 2; ++i) {
    const Nanos r = s.next_release();
    EXPECT_FALSE(s.finish(r, r + kSchedulePeriod + 1).watchdog_tripped);
  }
  EXPECT_EQ(s.consecutive_overruns(), 2u);
  const Nanos r = s.next_release();
  EXPECT_TRUE(s.finish(r, r + kSchedulePeriod + 1).watchdog_tripped);
  EXPECT_TRUE(s.watchdog_tripped());
  // Latched: an on-time tick afterwards does not clear it.
  const Nanos r2 = s.next_release();
  EXPECT_TRUE(s.finish(r2, r2 + 1).watchdog_tripped);
  EXPECT_EQ(s.consecutive_overruns(), 0u);
  s.start(0);
  EXPECT_FALSE(s.watchdog_tripped());
}

TEST(Schedule, OneOnTimeTickResetsTheWatchdogRun) {
  Schedule s = make(3);
  for (int rep = 0; rep < 50; ++rep) {  // overrun, overrun, on time: never 3 in a row
    for (int i = 0; i < 2; ++i) {
      const Nanos r = s.next_release();
      s.finish(r, r + kSchedulePeriod + kSchedulePeriod / 2);
    }
    const Nanos r = s.next_release();
    s.finish(r, r + kSchedulePeriod / 2);
  }
  EXPECT_FALSE(s.watchdog_tripped());
  EXPECT_EQ(s.max_consecutive_overruns(), 2u);
  EXPECT_EQ(s.overruns(), 100);
  EXPECT_EQ(s.missed_periods(), 100);
}

TEST(Schedule, WatchdogZeroIsDisabled) {
  Schedule s = make(0);
  for (int i = 0; i < 100; ++i) {
    const Nanos r = s.next_release();
    EXPECT_FALSE(s.finish(r, r + 3 * kSchedulePeriod).watchdog_tripped);
  }
  EXPECT_EQ(s.max_consecutive_overruns(), 100u);
}

TEST(Schedule, NonMonotonicInputsAreClampedNotCorrupting) {
  Schedule s = make();
  const Nanos r = s.next_release();
  const auto t = s.finish(r - 100, r - 200);  // clock glitch: before the release, end before wake
  EXPECT_EQ(t.wake, r);
  EXPECT_EQ(t.end, r);
  EXPECT_FALSE(t.overrun);
  EXPECT_EQ(s.next_release(), r + kSchedulePeriod);
}

}  // namespace
