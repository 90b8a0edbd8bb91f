// The production control tick on a fake clock with a synthetic task: reactive updates take effect within 2 ms of
// the target change without a reference jump, never delay the tick's command, allocate nothing, and survive
// rejected updates, missed periods and the watchdog. All in simulated time (FakeClock): nothing here is timed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "wbl/rt/async_reference.hpp"
#include "wbl/rt/control_tick.hpp"
#include "wbl/rt/fake_clock.hpp"
#include "wbl/rt/synthetic_task.hpp"
#include "wbl/skill/skill.hpp"

namespace {

using namespace wbl;
using namespace wbl::rt;
constexpr Nanos kT = 1'000'000;

// The KMPs are ~20 MB each: static storage, built once for the whole test program.
kmp::Tkmp g_tkmp;
kmp::Tkmp g_tkmp_b;  // second instance of the async reference
kmp::Mkmp g_mkmp;
model::ModelImage g_image;
skill::Skill g_skill;

struct Task : ::testing::Test {
  static void SetUpTestSuite() {
    synthetic::make_model_image(g_image);
    ASSERT_EQ(g_skill.init(synthetic::skill_config(), g_image, g_tkmp, g_mkmp), Status::kOk);
    ASSERT_EQ(g_tkmp_b.init(g_tkmp.config(), g_image.tkmp), Status::kOk);
  }
};

/// One closed-loop run: runner + control tick + kinematic plant; the plant steps after each tick (simulated
/// physics between ticks). `move_at` < 0: the target never moves.
struct ClosedLoop {
  struct Sample {
    Nanos release;
    double t_ref;
    ReferenceSample ref;
    bool update;
    hal::ArmCommand arm;
    hal::BaseCommand base;
    int hqp_iterations;
  };
  std::vector<Sample> samples;
  ControlTickStats stats;
  skill::SkillCounters counters;
  RunStats loop;
  RunExit exit{};
  Nanos start = 0;
  /// < 0: inline reference (set_goal in the tick). >= 0: async reference whose worker finishes this many ticks
  /// after the request (polled between ticks in simulated time: 0 = before the next tick).
  int worker_delay_ticks = -1;
  AsyncReactiveReference::TickStats async_stats{};
  AsyncReactiveReference::WorkerStats worker_stats{};

  void execute(std::int64_t ticks, Nanos move_offset, const Vec3& target, double t_via,
               std::function<Nanos(std::int64_t)> extra_exec = nullptr, std::uint32_t watchdog = 0) {
    // Re-init binds the skill's own (inline) port again; the KMPs keep their learned model.
    ASSERT_EQ(g_skill.init(synthetic::skill_config(), g_image, g_tkmp, g_mkmp), Status::kOk);
    static AsyncReactiveReference async_port;  // two references' bookkeeping; the T-KMPs are the statics above
    if (worker_delay_ticks >= 0) {
      ASSERT_EQ(async_port.init(kmp::ReactiveReference::Config{}, g_tkmp, g_tkmp_b, g_mkmp), Status::kOk);
      g_skill.use_reference_port(async_port);
    }
    synthetic::Plant plant;
    skill::SkillInput start_in{};
    start_in.base = plant.base_state;
    start_in.arm = plant.arm_state;
    ASSERT_EQ(g_skill.start(start_in), Status::kOk);
    synthetic::ScriptedTarget target_in;
    ControlTick body(plant.base(), plant.arm(), target_in, g_skill);
    ControlTickConfig cc;
    cc.max_ticks = ticks;
    ASSERT_EQ(body.configure(cc), Status::kOk);

    FakeClock clock(start);
    struct Wrapper final : TickBody {
      ClosedLoop* run;
      ControlTick* inner;
      synthetic::Plant* plant;
      synthetic::ScriptedTarget* target;
      FakeClock* clock;
      Nanos move_at;
      Vec3 target_pos;
      hal::TimeUs via_us = 0;
      std::function<Nanos(std::int64_t)> extra;
      AsyncReactiveReference* async = nullptr;
      int delay = 0;
      std::int64_t requested_at = -1;
      TickAction tick(const TickInfo& info) noexcept override {
        const TickAction a = inner->tick(info);
        const skill::SkillOutput& r = inner->last_output();
        const bool update = r.goal_event && r.event.changed && r.event.status == Status::kOk;
        if (async) {  // the worker thread, in simulated time: done `delay` ticks after the request
          if (update) requested_at = info.index;
          if (requested_at >= 0 && info.index >= requested_at + delay) {
            while (async->worker_poll()) {
            }
          }
        }
        run->samples.push_back({info.release, r.tau, r.reference, update, plant->arm_cmd, plant->base_cmd,
                                r.control.hqp_iterations});
        if (extra) clock->advance(extra(info.index));
        // Simulated world between ticks: the plant moves; the human moves the object at move_at.
        plant->step(static_cast<double>(info.period) * 1e-9 * (1 + info.missed_before));
        const Nanos next = info.release + info.period;
        if (move_at >= 0 && info.release < move_at && move_at <= next) target->move(target_pos, 0, via_us);
        return a;
      }
      void on_watchdog(const TickTiming& t) noexcept override { inner->on_watchdog(t); }
    } wrapper;
    wrapper.run = this;
    wrapper.inner = &body;
    wrapper.plant = &plant;
    wrapper.target = &target_in;
    wrapper.clock = &clock;
    wrapper.move_at = move_offset < 0 ? -1 : start + kT + move_offset;  // first release is start + T
    wrapper.target_pos = target;
    wrapper.via_us = static_cast<hal::TimeUs>(t_via * 1e6);  // the synthetic span starts at t = 0 = tau
    wrapper.extra = std::move(extra_exec);
    wrapper.async = worker_delay_ticks >= 0 ? &async_port : nullptr;
    wrapper.delay = worker_delay_ticks;

    LoopRunner runner;
    LoopConfig lc;
    lc.schedule.period = kT;
    lc.schedule.watchdog_overruns = watchdog;
    ASSERT_EQ(runner.configure(lc), Status::kOk);
    if (samples.capacity() < static_cast<std::size_t>(ticks)) samples.reserve(static_cast<std::size_t>(ticks));
    exit = runner.run(clock, clock, wrapper);
    stats = body.stats();
    counters = g_skill.counters();
    loop = runner.stats();
    if (worker_delay_ticks >= 0) {
      async_stats = async_port.tick_stats();
      worker_stats = async_port.worker_stats();
    }
    final_base = plant.base_cmd;
    final_arm = plant.arm_cmd;
  }
  hal::BaseCommand final_base{};
  hal::ArmCommand final_arm{};
};

double dist(const Vec3& a, const Vec3& b) { return (a - b).norm(); }

// The object moves 0.3 ms after tick 2000's release (t = 2.0003 s): the tick at 2.001 s reads it, updates after
// its output, and the tick at 2.002 s (< 2 ms later) runs on the new reference.
constexpr std::int64_t kTicks = 3000;
constexpr Nanos kMoveOffset = 2000 * kT + 300'000;
const Vec3 kTarget(2.2, 0.9, 0.85);
constexpr double kTvia = 6.0;

TEST_F(Task, NewTargetTakesEffectWithin2msWithoutAReferenceJump) {
  ClosedLoop base, moved;
  base.execute(kTicks, -1, kTarget, kTvia);
  moved.execute(kTicks, kMoveOffset, kTarget, kTvia);
  ASSERT_EQ(moved.counters.updates, 1u);
  ASSERT_EQ(moved.samples.size(), static_cast<std::size_t>(kTicks));
  const Nanos change = moved.start + kT + kMoveOffset;
  std::size_t first_new = 0;
  for (std::size_t k = 0; k < moved.samples.size(); ++k) {
    const bool differs = dist(moved.samples[k].ref.ee_position, base.samples[k].ref.ee_position) > 0.0 ||
                         (moved.samples[k].ref.base_pose - base.samples[k].ref.base_pose).norm() > 0.0;
    if (differs) {
      first_new = k;
      break;
    }
  }
  ASSERT_GT(first_new, 0u);
  const Nanos effective = moved.samples[first_new].release;
  std::printf("target change at %.4f s, new reference in force at %.4f s (%.3f ms later)\n", change * 1e-9,
              effective * 1e-9, (effective - change) * 1e-6);
  EXPECT_LE(effective - change, 2 * kT);
  EXPECT_TRUE(moved.samples[first_new - 1].update) << "the update runs at the end of the tick before";

  // No jump: at the switch, the new reference equals the old one at that time (continuity anchor), and the
  // sample-to-sample step is no larger than the old trajectory's own step there.
  const auto& a = moved.samples[first_new];
  const auto& old = base.samples[first_new];
  EXPECT_LT(dist(a.ref.ee_position, old.ref.ee_position), 1e-3);
  EXPECT_LT(dist(a.ref.ee_velocity, old.ref.ee_velocity), 1e-2);
  EXPECT_LT((a.ref.base_pose - old.ref.base_pose).norm(), 1e-3);
  const double step_new = dist(a.ref.ee_position, moved.samples[first_new - 1].ref.ee_position);
  const double step_old = dist(old.ref.ee_position, base.samples[first_new - 1].ref.ee_position);
  EXPECT_LT(step_new, step_old + 1e-3);
  // And the goal is actually being pursued afterwards: the reference differs from the old one later on.
  EXPECT_GT(dist(moved.samples.back().ref.ee_position, base.samples.back().ref.ee_position), 1e-3);
}

TEST_F(Task, UpdateNeverDelaysTheTicksCommand) {
  ClosedLoop base, moved;
  base.execute(kTicks, -1, kTarget, kTvia);
  moved.execute(kTicks, kMoveOffset, kTarget, kTvia);
  std::size_t update_tick = 0;
  for (std::size_t k = 0; k < moved.samples.size(); ++k) {
    if (moved.samples[k].update) update_tick = k;
  }
  ASSERT_GT(update_tick, 0u);
  // The command of the update tick was computed (and written) from the old reference, before the update ran.
  for (int j = 0; j < kArmDof; ++j) {
    EXPECT_EQ(moved.samples[update_tick].arm.q[static_cast<std::size_t>(j)],
              base.samples[update_tick].arm.q[static_cast<std::size_t>(j)]);
  }
  EXPECT_EQ(moved.samples[update_tick].base.vx, base.samples[update_tick].base.vx);
}

TEST_F(Task, WholeRunWithAnUpdateDoesNotAllocateAndStaysWithinTheIterationBound) {
  ClosedLoop run;
  run.samples.reserve(kTicks);  // the harness's trace; everything else is preallocated by configure()/init()
  wbl::test::AllocGuard guard;
  run.execute(kTicks, kMoveOffset, kTarget, kTvia);
  guard.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
  EXPECT_EQ(run.counters.updates, 1u);
  EXPECT_EQ(run.stats.skill_errors, 0);
  EXPECT_EQ(run.counters.safe_stop_ticks, 0u);
  EXPECT_LE(run.counters.max_hqp_iterations, control::ControllerConfig{}.hqp.max_iterations);
  std::printf("max HQP iterations %d (bound %d), iteration-limit ticks %llu\n", run.counters.max_hqp_iterations,
              control::ControllerConfig{}.hqp.max_iterations,
              static_cast<unsigned long long>(run.counters.iteration_limit_ticks));
}

TEST_F(Task, RejectedUpdateKeepsTheOldReference) {
  ClosedLoop base, bad;
  base.execute(kTicks, -1, kTarget, kTvia);
  bad.execute(kTicks, kMoveOffset, kTarget, 1e3);  // t_via far outside the span: refused, kOutOfDomain
  EXPECT_EQ(bad.counters.updates, 0u);
  EXPECT_EQ(bad.counters.refused, 1u);
  for (std::size_t k = 0; k < bad.samples.size(); ++k) {
    ASSERT_EQ(bad.samples[k].ref.ee_position, base.samples[k].ref.ee_position) << k;
  }
}

TEST_F(Task, MissedPeriodsAdvanceTheReferenceTimeWithRealTime) {
  ClosedLoop run;
  // Tick 100 takes 2.4 periods: slots 101, 102 are skipped, the next tick samples t_ref = 103 T.
  run.execute(300, -1, kTarget, kTvia, [](std::int64_t k) { return k == 100 ? 12 * kT / 5 : Nanos{0}; });
  EXPECT_EQ(run.loop.missed_periods, 2);
  ASSERT_GT(run.samples.size(), 101u);
  EXPECT_NEAR(run.samples[101].t_ref, 103 * 1e-3, 1e-12);
  EXPECT_EQ(run.counters.safe_stop_ticks, 0u);
}

TEST_F(Task, WatchdogPutsTheRobotInTheSafeState) {
  ClosedLoop run;
  run.execute(1000, -1, kTarget, kTvia, [](std::int64_t k) { return k >= 50 ? 2 * kT : Nanos{0}; }, 3);
  EXPECT_EQ(run.exit, RunExit::kWatchdog);
  EXPECT_EQ(run.loop.ticks, 53);  // ticks 50, 51, 52 overran: the third trips
  EXPECT_EQ(run.final_base.stop, 1);
  EXPECT_EQ(run.final_arm.hold, 1);
}

// ---- async reference (the robot configuration): set_goal on the worker, lock-free switch at the anchor tick ----

TEST_F(Task, AsyncUpdateTakesEffectAtTheAnchorTickIdenticalToInline) {
  ClosedLoop in, as;
  in.execute(kTicks, kMoveOffset, kTarget, kTvia);
  as.worker_delay_ticks = 0;  // the worker finishes before the next tick (set_goal ~0.8 ms CPU here)
  as.execute(kTicks, kMoveOffset, kTarget, kTvia);
  ASSERT_EQ(as.worker_stats.applied, 1);
  EXPECT_EQ(as.async_stats.switches, 1);
  EXPECT_EQ(as.async_stats.late_switches, 0);
  // Same set_goal call, same anchor, same switch tick: the whole run is bit-identical to the inline design, so the
  // 2 ms / no-jump properties proven above carry over.
  for (std::size_t k = 0; k < as.samples.size(); ++k) {
    ASSERT_EQ(as.samples[k].ref.ee_position, in.samples[k].ref.ee_position) << k;
    ASSERT_EQ(as.samples[k].ref.base_pose, in.samples[k].ref.base_pose) << k;
    ASSERT_EQ(as.samples[k].arm.q, in.samples[k].arm.q) << k;
  }
}

TEST_F(Task, LateWorkerSwitchesAtTheFirstTickAfterItIsDoneWithATinyJump) {
  ClosedLoop base, late;
  base.execute(kTicks, -1, kTarget, kTvia);
  late.worker_delay_ticks = 2;  // 2 ms late: slower than the 1-period lead
  late.execute(kTicks, kMoveOffset, kTarget, kTvia);
  EXPECT_EQ(late.async_stats.switches, 1);
  EXPECT_EQ(late.async_stats.late_switches, 1);
  std::size_t sw = 0;
  for (std::size_t k = 1; k < late.samples.size(); ++k) {
    if (late.samples[k].ref.ee_position != base.samples[k].ref.ee_position) {
      sw = k;
      break;
    }
  }
  ASSERT_GT(sw, 0u);
  const Nanos change = late.start + kT + kMoveOffset;
  EXPECT_LE(late.samples[sw].release - change, 4 * kT);
  const double jump = dist(late.samples[sw].ref.ee_position, base.samples[sw].ref.ee_position);
  std::printf("late switch %.3f ms after the change, jump %.2e m\n", (late.samples[sw].release - change) * 1e-6,
              jump);
  EXPECT_LT(jump, 1e-4);
}

TEST_F(Task, AsyncInstancesStayBitIdenticalAfterTheReplay) {
  AsyncReactiveReference r;
  ASSERT_EQ(r.init(kmp::ReactiveReference::Config{}, g_tkmp, g_tkmp_b, g_mkmp), Status::kOk);
  ASSERT_EQ(r.start(0.0, synthetic::initial_ee(), BaseVec::Zero()), Status::kOk);
  double t = 1.0;
  for (int u = 0; u < 3; ++u) {
    kmp::Goal g;
    g.ee_position = kTarget + Vec3(0.05 * u, -0.03 * u, 0.0);
    g.t_via = kTvia + u;
    ASSERT_EQ(r.update(t + 1e-3, g, nullptr), Status::kOk);
    EXPECT_FALSE(r.begin_tick(t)) << "not before the anchor tick";
    while (r.worker_poll()) {
    }
    t += 1e-3;
    EXPECT_TRUE(r.begin_tick(t));
    while (r.worker_poll()) {  // replays the update on the released instance
    }
    t += 0.5;
  }
  EXPECT_EQ(r.worker_stats().applied, 3);
  EXPECT_EQ(r.worker_stats().replays, 3);
  for (double s = 0.0; s <= synthetic::kDuration; s += 0.01) {
    ReferenceSample a, b;
    ASSERT_EQ(r.instance(0).sample(s, a), Status::kOk);
    ASSERT_EQ(r.instance(1).sample(s, b), Status::kOk);
    ASSERT_EQ(a.ee_position, b.ee_position) << s;
    ASSERT_EQ(a.ee_velocity, b.ee_velocity) << s;
    ASSERT_EQ(a.base_pose, b.base_pose) << s;
  }
}

TEST_F(Task, AsyncPortIsIdleOnlyWhenEveryRequestIsAppliedOrRejectedAndInForce) {
  AsyncReactiveReference r;
  ASSERT_EQ(r.init(kmp::ReactiveReference::Config{}, g_tkmp, g_tkmp_b, g_mkmp), Status::kOk);
  ASSERT_EQ(r.start(0.0, synthetic::initial_ee(), BaseVec::Zero()), Status::kOk);
  EXPECT_TRUE(r.idle());
  kmp::Goal g;
  g.ee_position = kTarget;
  g.t_via = kTvia;
  ASSERT_EQ(r.update(1.001, g, nullptr), Status::kOk);
  EXPECT_FALSE(r.idle()) << "requested, not yet taken";
  while (r.worker_poll()) {
  }
  EXPECT_FALSE(r.idle()) << "applied and published, but the tick still reads the old instance";
  EXPECT_TRUE(r.begin_tick(1.001));
  EXPECT_TRUE(r.idle());
  // A rejected request (via time outside the span) is done too, with nothing to switch to.
  g.t_via = 1e6;
  ASSERT_EQ(r.update(1.002, g, nullptr), Status::kOk);
  EXPECT_FALSE(r.idle());
  while (r.worker_poll()) {
  }
  EXPECT_EQ(r.worker_stats().rejected, 1);
  EXPECT_TRUE(r.idle());
}

TEST_F(Task, AsyncRejectedUpdateIsNotPublished) {
  AsyncReactiveReference r;
  ASSERT_EQ(r.init(kmp::ReactiveReference::Config{}, g_tkmp, g_tkmp_b, g_mkmp), Status::kOk);
  ASSERT_EQ(r.start(0.0, synthetic::initial_ee(), BaseVec::Zero()), Status::kOk);
  kmp::Goal g;
  g.ee_position = kTarget;
  g.t_via = 1e3;  // outside the span
  ASSERT_EQ(r.update(1.001, g, nullptr), Status::kOk);
  while (r.worker_poll()) {
  }
  EXPECT_EQ(r.worker_stats().rejected, 1);
  EXPECT_NE(r.worker_stats().last_status, Status::kOk);
  EXPECT_FALSE(r.begin_tick(2.0));
  EXPECT_EQ(r.active_index(), 0);
}

TEST_F(Task, AsyncWithARealWorkerThreadSwitchesWithoutTornSamples) {
  AsyncReactiveReference r;
  ASSERT_EQ(r.init(kmp::ReactiveReference::Config{}, g_tkmp, g_tkmp_b, g_mkmp), Status::kOk);
  ASSERT_EQ(r.start(0.0, synthetic::initial_ee(), BaseVec::Zero()), Status::kOk);
  std::atomic<bool> stop{false};
  std::thread worker([&] { r.run_worker(stop); });
  // The "tick" thread samples continuously while the worker writes the standby instance. After each request it
  // keeps ticking at the anchor time until the switch (a test-only spin: the real tick never waits), so the check
  // is independent of how fast either thread runs: across every switch the reference is continuous at the anchor.
  double t = 0.5, max_jump = 0.0;
  long samples = 0;
  for (int u = 0; u < 20; ++u) {
    kmp::Goal g;
    g.ee_position = kTarget + Vec3(0.02 * (u % 5), 0.01 * (u % 3), 0.0);
    g.t_via = std::min(synthetic::kDuration, t + 3.0);
    const double t_anchor = t + 1e-3;
    ReferenceSample before;
    ASSERT_EQ(r.sample(t_anchor, before), Status::kOk);
    ASSERT_EQ(r.update(t_anchor, g, nullptr), Status::kOk);
    ReferenceSample s;
    for (long spin = 0; !r.begin_tick(t_anchor); ++spin) {
      ASSERT_EQ(r.sample(t_anchor, s), Status::kOk);  // the old reference, read while the worker writes
      ASSERT_EQ(s.ee_position, before.ee_position);
      ++samples;
      ASSERT_LT(spin, 200'000'000) << "worker never published";
      if (spin % 64 == 0) std::this_thread::yield();
    }
    ASSERT_EQ(r.sample(t_anchor, s), Status::kOk);
    ASSERT_TRUE(s.ee_position.allFinite());
    max_jump = std::max(max_jump, dist(s.ee_position, before.ee_position));
    t += 0.5;
  }
  stop.store(true);
  r.wake_worker();
  worker.join();
  std::printf("requests %lld, switches %lld, applied %lld, replays %lld, old-reference samples during work %ld, "
              "max jump at the anchor %.2e m\n",
              static_cast<long long>(r.tick_stats().requests), static_cast<long long>(r.tick_stats().switches),
              static_cast<long long>(r.worker_stats().applied), static_cast<long long>(r.worker_stats().replays),
              samples, max_jump);
  EXPECT_EQ(r.tick_stats().switches, 20);
  EXPECT_EQ(r.tick_stats().late_switches, 0);
  EXPECT_EQ(r.worker_stats().rejected, 0);
  EXPECT_LT(max_jump, 1e-3);
}

TEST_F(Task, AsyncTickSideDoesNotAllocate) {
  ClosedLoop run;
  run.samples.reserve(kTicks);
  run.worker_delay_ticks = 0;
  wbl::test::AllocGuard guard;
  run.execute(kTicks, kMoveOffset, kTarget, kTvia);
  guard.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

}  // namespace
