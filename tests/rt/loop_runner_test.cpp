// The loop runner on a fake clock: time moves only by the scripted wake latency and the body's simulated execution
// time, so overruns, catch-up, the watchdog and the histograms are checked exactly and deterministically.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "alloc_guard.hpp"
#include "wbl/rt/fake_clock.hpp"
#include "wbl/rt/loop_runner.hpp"
#include "wbl/rt/report.hpp"

namespace {

using namespace wbl::rt;
constexpr Nanos kLoopPeriod = 1'000'000;

/// A body whose execution time per tick is scripted; it records what the runner told it.
class ScriptedBody final : public TickBody {
 public:
  ScriptedBody(FakeClock& clock, std::function<Nanos(std::int64_t)> exec) : clock_(clock), exec_(std::move(exec)) {}
  TickAction tick(const TickInfo& info) noexcept override {
    infos.push_back(info);
    clock_.advance(exec_(info.index));
    return stop_at >= 0 && info.index == stop_at ? TickAction::kStop : TickAction::kContinue;
  }
  void on_watchdog(const TickTiming& last) noexcept override {
    ++watchdog_calls;
    watchdog_tick = last.index;
  }
  std::vector<TickInfo> infos;
  int watchdog_calls = 0;
  std::int64_t watchdog_tick = -1;
  std::int64_t stop_at = -1;

 private:
  FakeClock& clock_;
  std::function<Nanos(std::int64_t)> exec_;
};

void configure(LoopRunner& r, std::int64_t max_ticks, std::uint32_t watchdog = 5) {
  LoopConfig c;
  c.schedule.period = kLoopPeriod;
  c.schedule.watchdog_overruns = watchdog;
  c.max_ticks = max_ticks;
  EXPECT_EQ(r.configure(c), wbl::Status::kOk);
}

TEST(LoopRunner, OnTimeLoopRunsEveryPeriodAndReportsExactHistograms) {
  FakeClock clock(1'000 * kLoopPeriod);
  clock.set_wake_latency(20'000);  // 20 us
  ScriptedBody body(clock, [](std::int64_t k) { return 100'000 + (k % 10) * 10'000; });  // 100..190 us
  LoopRunner runner;
  configure(runner, 1000);
  EXPECT_EQ(runner.run(clock, clock, body), RunExit::kMaxTicks);
  const RunStats& s = runner.stats();
  EXPECT_EQ(s.ticks, 1000);
  EXPECT_EQ(s.overruns, 0);
  EXPECT_EQ(s.missed_periods, 0);
  ASSERT_EQ(body.infos.size(), 1000u);
  for (std::size_t k = 0; k < body.infos.size(); ++k) {
    EXPECT_EQ(body.infos[k].slot, static_cast<std::int64_t>(k));
    EXPECT_EQ(body.infos[k].release, 1'001 * kLoopPeriod + static_cast<Nanos>(k) * kLoopPeriod);  // first release = start + T
    EXPECT_EQ(body.infos[k].wake, body.infos[k].release + 20'000);
  }
  EXPECT_EQ(s.latency.min(), 20'000);
  EXPECT_EQ(s.latency.max(), 20'000);
  EXPECT_EQ(s.execution.min(), 100'000);
  EXPECT_EQ(s.execution.max(), 190'000);
  EXPECT_DOUBLE_EQ(s.execution.mean(), 145'000.0);
  EXPECT_EQ(s.execution.quantile(0.999), 190'000);
  EXPECT_EQ(s.wall_time, 999 * kLoopPeriod + 20'000 + 190'000);
}

TEST(LoopRunner, OverrunSkipsMissedPeriodsAndTellsTheNextTick) {
  FakeClock clock;
  // Tick 3 takes 2.5 periods: it overruns, slots 4 and 5 are skipped, tick 4 runs in slot 6 on time.
  ScriptedBody body(clock, [](std::int64_t k) { return k == 3 ? 5 * kLoopPeriod / 2 : kLoopPeriod / 4; });
  LoopRunner runner;
  configure(runner, 10);
  runner.run(clock, clock, body);
  const RunStats& s = runner.stats();
  EXPECT_EQ(s.overruns, 1);
  EXPECT_EQ(s.missed_periods, 2);
  ASSERT_EQ(body.infos.size(), 10u);
  EXPECT_EQ(body.infos[3].slot, 3);
  EXPECT_EQ(body.infos[4].slot, 6);
  EXPECT_EQ(body.infos[4].missed_before, 2u);
  EXPECT_EQ(body.infos[5].slot, 7);
  EXPECT_EQ(body.infos[5].missed_before, 0u);
  // Never burst: consecutive ticks start at least one period apart.
  for (std::size_t k = 1; k < body.infos.size(); ++k) EXPECT_GE(body.infos[k].wake - body.infos[k - 1].wake, kLoopPeriod);
}

TEST(LoopRunner, LateWakeUpsAreLatencyNotExecution) {
  FakeClock clock;
  ScriptedBody body(clock, [](std::int64_t) { return 50'000; });
  LoopRunner runner;
  configure(runner, 5);
  // Inject a 1.3 ms wake latency before tick 2 (a scheduler hiccup).
  struct Hook final : TickBody {
    FakeClock& c;
    ScriptedBody& inner;
    Hook(FakeClock& cc, ScriptedBody& b) : c(cc), inner(b) {}
    TickAction tick(const TickInfo& i) noexcept override {
      const TickAction a = inner.tick(i);
      if (i.index == 1) c.add_latency_to_next_wake(1'300'000);
      return a;
    }
  } hook(clock, body);
  runner.run(clock, clock, hook);
  const RunStats& s = runner.stats();
  EXPECT_EQ(s.latency.max(), 1'300'000);
  EXPECT_EQ(s.execution.max(), 50'000);
  EXPECT_EQ(s.overruns, 1);  // tick 2 ended at release + 1.35 ms > deadline
  EXPECT_EQ(s.missed_periods, 1);
}

TEST(LoopRunner, WatchdogStopsTheLoopAfterKConsecutiveOverrunsAndCallsTheSafeState) {
  FakeClock clock;
  ScriptedBody body(clock, [](std::int64_t k) { return k >= 20 ? kLoopPeriod + kLoopPeriod / 10 : kLoopPeriod / 2; });
  LoopRunner runner;
  configure(runner, 0, 5);
  EXPECT_EQ(runner.run(clock, clock, body), RunExit::kWatchdog);
  EXPECT_EQ(body.watchdog_calls, 1);
  EXPECT_EQ(body.watchdog_tick, 24);  // ticks 20..24 overran: the 5th trips
  EXPECT_EQ(runner.stats().ticks, 25);
  EXPECT_TRUE(runner.stats().watchdog_tripped);
  EXPECT_EQ(runner.stats().max_consecutive_overruns, 5u);
}

TEST(LoopRunner, IsolatedOverrunsDoNotTripTheWatchdog) {
  FakeClock clock;
  ScriptedBody body(clock, [](std::int64_t k) { return k % 3 == 0 ? 3 * kLoopPeriod : kLoopPeriod / 2; });
  LoopRunner runner;
  configure(runner, 300, 2);
  EXPECT_EQ(runner.run(clock, clock, body), RunExit::kMaxTicks);
  EXPECT_EQ(body.watchdog_calls, 0);
  EXPECT_EQ(runner.stats().overruns, 100);
  EXPECT_EQ(runner.stats().missed_periods, 200);  // a 3T body ends on slot k+3: slots k+1, k+2 are skipped
}

TEST(LoopRunner, BodyStopAndRequestStopEndTheLoop) {
  FakeClock clock;
  ScriptedBody body(clock, [](std::int64_t) { return 1; });
  body.stop_at = 7;
  LoopRunner runner;
  configure(runner, 0);
  EXPECT_EQ(runner.run(clock, clock, body), RunExit::kBodyStopped);
  EXPECT_EQ(runner.stats().ticks, 8);

  struct Stopper final : TickBody {
    LoopRunner* r = nullptr;
    TickAction tick(const TickInfo& i) noexcept override {
      if (i.index == 3) r->request_stop();
      return TickAction::kContinue;
    }
  } stopper;
  LoopRunner runner2;
  configure(runner2, 0);
  stopper.r = &runner2;
  EXPECT_EQ(runner2.run(clock, clock, stopper), RunExit::kStopRequested);
  EXPECT_EQ(runner2.stats().ticks, 4);
}

TEST(LoopRunner, UnconfiguredRunnerRunsNothing) {
  FakeClock clock;
  ScriptedBody body(clock, [](std::int64_t) { return 1; });
  LoopRunner runner;
  EXPECT_EQ(runner.run(clock, clock, body), RunExit::kBodyStopped);
  EXPECT_TRUE(body.infos.empty());
  LoopConfig bad;
  bad.schedule.period = 0;
  EXPECT_EQ(runner.configure(bad), wbl::Status::kInvalidConfig);
  EXPECT_FALSE(runner.configured());
}

TEST(LoopRunner, RunLoopDoesNotAllocate) {
  FakeClock clock;
  struct Busy final : TickBody {
    FakeClock& c;
    explicit Busy(FakeClock& cc) : c(cc) {}
    TickAction tick(const TickInfo& i) noexcept override {
      c.advance(i.index % 100 == 0 ? 2 * kLoopPeriod : kLoopPeriod / 3);
      return TickAction::kContinue;
    }
  } body(clock);
  LoopRunner runner;
  configure(runner, 30'000, 0);
  wbl::test::AllocGuard g;
  runner.run(clock, clock, body);
  g.disarm();
  EXPECT_EQ(g.heap_calls(), 0u);
  EXPECT_EQ(g.eigen_violations(), 0u);
  EXPECT_EQ(runner.stats().overruns, 300);
}

TEST(LoopRunner, ReportNamesTheExitAndTheQuantiles) {
  FakeClock clock;
  ScriptedBody body(clock, [](std::int64_t k) { return k == 2 ? 2 * kLoopPeriod : 10'000; });
  LoopRunner runner;
  configure(runner, 10);
  const RunExit e = runner.run(clock, clock, body);
  const std::string txt = format_report(runner.stats(), e);
  const std::string json = format_report_json(runner.stats(), e);
  EXPECT_NE(txt.find("p99.9"), std::string::npos);
  EXPECT_NE(txt.find("overruns 1"), std::string::npos);
  EXPECT_NE(json.find("\"overruns\":1"), std::string::npos);
  EXPECT_NE(json.find("\"p999_us\""), std::string::npos);
  std::printf("%s%s\n", txt.c_str(), json.c_str());
}

}  // namespace
