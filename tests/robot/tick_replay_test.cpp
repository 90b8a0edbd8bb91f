// The robot's tick (host/rt ControlTick on the loop runner, fake clock) fed with exactly what the simulator's runner
// fed the skill, tick by tick, on the shipped pick-and-place: it produces the same reference and the same commands,
// bit for bit. No simulator on the robot side: a fake HAL replays the recorded states and observations.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <vector>

#include "wbl/rt/control_tick.hpp"
#include "wbl/rt/fake_clock.hpp"
#include "wbl/rt/loop_runner.hpp"
#include "wbl/sim/run/runner.hpp"

namespace {

using namespace wbl;

struct Recorded {
  skill::SkillInput in;
  skill::SkillOutput out;
};

/// HAL whose reads return the recorded inputs of the current tick; writes are kept for comparison.
struct ReplayHal final : hal::BaseIo, hal::ArmIo, hal::TargetInput {
  const std::vector<Recorded>* rec = nullptr;
  std::size_t k = 0;
  hal::BaseCommand base_cmd{};
  hal::ArmCommand arm_cmd{};
  Status read(hal::BaseState& out) noexcept override { out = (*rec)[k].in.base; return Status::kOk; }
  Status read(hal::ArmState& out) noexcept override { out = (*rec)[k].in.arm; return Status::kOk; }
  Status read(hal::TargetObservation& out) noexcept override {
    if (!(*rec)[k].in.have_target) return Status::kNotFound;
    out = (*rec)[k].in.target;
    return Status::kOk;
  }
  Status write(const hal::BaseCommand& c) noexcept override { base_cmd = c; return Status::kOk; }
  Status write(const hal::ArmCommand& c) noexcept override { arm_cmd = c; return Status::kOk; }
};

template <typename T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

/// Compares each tick's output with the recorded one and advances the replay.
struct Checker final : rt::TickObserver {
  ReplayHal* hal = nullptr;
  std::size_t mismatches = 0, first_mismatch = 0;
  void on_tick(const rt::TickInfo&, const skill::SkillInput&, const skill::SkillOutput& out) noexcept override {
    const skill::SkillOutput& want = (*hal->rec)[hal->k].out;
    bool same = out.tau == want.tau && out.reference.ee_position == want.reference.ee_position &&
                out.reference.ee_velocity == want.reference.ee_velocity &&
                out.reference.base_pose == want.reference.base_pose && out.base.vx == want.base.vx &&
                out.base.vy == want.base.vy && out.base.wz == want.base.wz && out.base.stop == want.base.stop &&
                same_bits(out.arm.q, want.arm.q) && same_bits(out.arm.dq, want.arm.dq) &&
                same_bits(out.arm.tau, want.arm.tau) && out.arm.hold == want.arm.hold &&
                out.arm.gripper == want.arm.gripper && out.goal_event == want.goal_event &&
                hal->base_cmd.vx == want.base.vx && same_bits(hal->arm_cmd.tau, want.arm.tau);
    if (!same && mismatches++ == 0) first_mismatch = hal->k;
    ++hal->k;
  }
};

TEST(TickReplay, TheRobotsTickOnAFakeHalReproducesTheSimulatorsReferenceAndCommandsTickForTick) {
  const auto sr = sim::load_scenario(std::string(WBL_SOURCE_DIR) + "/host/data/scenarios/reactive_pick_and_place.scn");
  ASSERT_TRUE(sr.ok) << sr.error;
  auto model = std::make_unique<model::ModelImage>();
  const std::string model_path = sim::run::default_model_path();
  std::string err;
  ASSERT_TRUE(sim::run::load_model_file(model_path, *model, &err)) << err;
  auto runner = std::make_unique<sim::run::Runner>();
  sim::run::RunOptions ro;
  ro.keep_log = false;
  ASSERT_TRUE(runner->setup(sr.scenario, *model, model_path, ro, &err)) << err;
  std::vector<Recorded> rec;
  rec.reserve(runner->tick_count());
  // The start state the runner's skill was started with (the simulator before its first step).
  skill::SkillInput start{};
  (void)runner->sim().base_io().read(start.base);
  (void)runner->sim().arm_io().read(start.arm);
  std::size_t updates = 0;
  while (!runner->done()) {
    runner->tick();
    rec.push_back({runner->last_input(), runner->last_output()});
    updates += runner->last_output().goal_event && runner->last_output().event.changed ? 1 : 0;
  }
  ASSERT_GE(updates, 3u) << "place + two moves";

  // The robot side: a second skill from the same model and configuration, started at the same state.
  sim::run::RunSkill rs;
  ASSERT_TRUE(sim::run::make_run_skill(sr.scenario, model_path, rs, &err)) << err;
  auto tkmp = std::make_unique<kmp::Tkmp>();
  auto mkmp = std::make_unique<kmp::Mkmp>();
  auto sk = std::make_unique<skill::Skill>();
  ASSERT_EQ(sk->init(rs.config, *model, *tkmp, *mkmp), Status::kOk);
  ASSERT_EQ(sk->start(start), Status::kOk);
  ReplayHal hal;
  hal.rec = &rec;
  Checker check;
  check.hal = &hal;
  rt::ControlTick body(hal, hal, hal, *sk, &check);
  ASSERT_EQ(body.configure(rt::ControlTickConfig{}), Status::kOk);
  rt::LoopRunner loop;
  rt::LoopConfig lc;
  lc.max_ticks = static_cast<std::int64_t>(rec.size());
  ASSERT_EQ(loop.configure(lc), Status::kOk);
  rt::FakeClock clock;
  EXPECT_EQ(loop.run(clock, clock, body), rt::RunExit::kMaxTicks);
  EXPECT_EQ(hal.k, rec.size());
  EXPECT_EQ(check.mismatches, 0u) << "first at tick " << check.first_mismatch;
  EXPECT_EQ(sk->counters().updates, runner->counters().updates);
}

}  // namespace
