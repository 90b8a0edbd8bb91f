// The skill step on the synthetic task (a kinematic plant, no simulator): init names what failed, a step before
// start is the safe command, a run with target moves allocates nothing and keeps every tick's command sendable, a
// refused target leaves the reference exactly as it was.
#include <gtest/gtest.h>

#include <memory>

#include "alloc_guard.hpp"
#include "wbl/rt/synthetic_task.hpp"
#include "wbl/skill/goal_policy.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::skill {
namespace {

namespace syn = rt::synthetic;

struct Fixture : ::testing::Test {
  static model::ModelImage& image() {
    static auto m = [] {
      auto p = std::make_unique<model::ModelImage>();
      syn::make_model_image(*p);
      return p;
    }();
    return *m;
  }
  std::unique_ptr<kmp::Tkmp> tkmp = std::make_unique<kmp::Tkmp>();
  std::unique_ptr<kmp::Mkmp> mkmp = std::make_unique<kmp::Mkmp>();
  std::unique_ptr<Skill> skill = std::make_unique<Skill>();
  syn::Plant plant;

  SkillInput input(bool with_target = false, const hal::TargetObservation& obs = {}) const {
    SkillInput in;
    in.now = plant.now_us;
    in.base = plant.base_state;
    in.arm = plant.arm_state;
    in.have_target = with_target;
    in.target = obs;
    return in;
  }
  static hal::TargetObservation reach(const Vec3& p, std::uint32_t seq, double via_s) {
    hal::TargetObservation o{};
    o.x = p.x();
    o.y = p.y();
    o.z = p.z();
    o.valid = 1;
    o.sequence = seq;
    o.intent = static_cast<std::uint8_t>(hal::TargetIntent::kReach);
    o.via_time = static_cast<hal::TimeUs>(via_s * 1e6);
    return o;
  }
};

TEST_F(Fixture, InitNamesTheStageAndTheFieldThatFailed) {
  SkillConfig bad = syn::skill_config();
  bad.time_rate = 7.0;
  InitError e;
  EXPECT_EQ(skill->init(bad, image(), *tkmp, *mkmp, &e), Status::kInvalidConfig);
  EXPECT_EQ(e.stage, InitStage::kConfig);
  EXPECT_STREQ(e.config.field, "time_rate");
  EXPECT_FALSE(skill->ready());
  auto broken = std::make_unique<model::ModelImage>(image());
  broken->tkmp.count = 0;
  EXPECT_NE(skill->init(syn::skill_config(), *broken, *tkmp, *mkmp, &e), Status::kOk);
  EXPECT_EQ(e.stage, InitStage::kTkmp);
}

TEST_F(Fixture, KernelLengthOverridesTheModelCannotCarryAreRefusedNamingTheFieldAndRange) {
  const auto& t = image().tkmp;
  const double spacing = (t.points[static_cast<std::size_t>(t.count - 1)].s(0) - t.points[0].s(0)) / (t.count - 1);
  struct Case {
    const char* field;
    double tkmp, mkmp;
  };
  const Case cases[] = {
      {"tkmp_length_scale", 0.2 * spacing, 0.0},   // below spacing / 4: no trajectory between the points
      {"tkmp_length_scale", 1e-6, 0.0},
      {"mkmp_length_scale", 0.0, 1e-4},            // below 1 mm
  };
  for (const Case& c : cases) {
    SkillConfig cfg = syn::skill_config();
    cfg.tkmp_length_scale = c.tkmp;
    cfg.mkmp_length_scale = c.mkmp;
    InitError e;
    EXPECT_EQ(skill->init(cfg, image(), *tkmp, *mkmp, &e), Status::kInvalidConfig) << c.field;
    EXPECT_EQ(e.stage, InitStage::kConfig);
    EXPECT_EQ(e.config.problem, SkillProblem::kKernelLengthForModel);
    EXPECT_STREQ(e.config.field, c.field);
    EXPECT_LT(e.config.min, e.config.max);
    EXPECT_FALSE(skill->ready());
  }
  SkillConfig fits = syn::skill_config();
  fits.tkmp_length_scale = spacing;  // at the spacing: accepted
  fits.mkmp_length_scale = 0.3;
  EXPECT_EQ(skill->init(fits, image(), *tkmp, *mkmp), Status::kOk);
}

TEST_F(Fixture, AnEeSpeedCapBelowTheDemonstratedPickVelocityIsRefused) {
  const double pick_speed = image().task.contact_velocity.norm();
  ASSERT_GT(pick_speed, 0.05);  // the synthetic task picks moving, so a cap below it exists in the field's range
  SkillConfig cfg = syn::skill_config();
  cfg.grasp = true;
  cfg.clock.ee_speed_cap = 0.5 * pick_speed;
  InitError e;
  EXPECT_EQ(skill->init(cfg, image(), *tkmp, *mkmp, &e), Status::kInvalidConfig);
  EXPECT_EQ(e.stage, InitStage::kConfig);
  EXPECT_STREQ(e.config.field, "ee_speed_cap");
  EXPECT_DOUBLE_EQ(e.config.min, pick_speed);
  cfg.grasp = false;  // a reaching skill never asks for the pick velocity
  EXPECT_EQ(skill->init(cfg, image(), *tkmp, *mkmp, &e), Status::kOk);
}

TEST_F(Fixture, TheControllersWorkspaceIsTheBoundingBoxOfTheSkillsWalls) {
  // The paper's lab (walls' outer faces x -1.7 / 5.7 m, y -2.7 / 3.7 m, 2.5 m high): the controller holds the
  // reference to the room the goal policy plans in.
  SkillConfig lab = syn::skill_config();
  lab.obstacles = world::paper_lab();
  ASSERT_EQ(skill->init(lab, image(), *tkmp, *mkmp), Status::kOk);
  const control::Workspace& w = skill->controller().config().workspace;
  const control::Workspace expected = skill_workspace(lab.obstacles);
  EXPECT_DOUBLE_EQ(w.x_min, -1.7);
  EXPECT_DOUBLE_EQ(w.x_max, 5.7);
  EXPECT_DOUBLE_EQ(w.y_min, -2.7);
  EXPECT_DOUBLE_EQ(w.y_max, 3.7);
  EXPECT_DOUBLE_EQ(w.ee_z_min, 0.0);
  EXPECT_DOUBLE_EQ(w.ee_z_max, 2.5);
  EXPECT_EQ(w.x_min, expected.x_min);
  EXPECT_EQ(w.ee_z_max, expected.ee_z_max);
  // The synthetic task has no obstacles: the model plausibility default.
  ASSERT_EQ(skill->init(syn::skill_config(), image(), *tkmp, *mkmp), Status::kOk);
  const control::Workspace& open = skill->controller().config().workspace;
  EXPECT_EQ(open.x_max, model::plausible::kWorkspaceHalfExtent);
  EXPECT_EQ(open.ee_z_min, model::plausible::kEeMinZ);
  EXPECT_EQ(open.ee_z_max, model::plausible::kEeMaxZ);
}

TEST_F(Fixture, AStepBeforeStartIsTheSafeCommand) {
  ASSERT_EQ(skill->init(syn::skill_config(), image(), *tkmp, *mkmp), Status::kOk);
  SkillOutput out;
  EXPECT_EQ(skill->control(input(), out), Status::kNotInitialized);
  EXPECT_TRUE(out.faults.not_started);
  EXPECT_EQ(out.base.stop, 1);
  EXPECT_EQ(out.arm.hold, 1);
  SkillInput invalid = input();
  invalid.arm.valid = 0;
  EXPECT_EQ(skill->start(invalid), Status::kInvalidArgument);
}

TEST_F(Fixture, ARunWithMovedTargetsAllocatesNothingAndEveryCommandIsSendable) {
  ASSERT_EQ(skill->init(syn::skill_config(), image(), *tkmp, *mkmp), Status::kOk);
  ASSERT_EQ(skill->start(input()), Status::kOk);
  SkillOutput out;
  wbl::test::AllocGuard guard;
  std::uint32_t seq = 0;
  for (int k = 0; k < 4000; ++k) {
    const bool move = k == 500 || k == 2000;
    const auto obs = reach(Vec3(2.2 + 1e-4 * k, 0.9, 0.85), ++seq, 10.0 + k * 1e-3);
    const SkillInput in = input(move, obs);
    (void)skill->step(in, out);
    ASSERT_TRUE(out.base.stop == 1 || (std::isfinite(out.base.vx) && std::isfinite(out.base.wz))) << k;
    for (double v : out.arm.q) ASSERT_TRUE(std::isfinite(v)) << k;
    plant.base_cmd = out.base;
    plant.arm_cmd = out.arm;
    ++plant.arm_writes;
    plant.step(1e-3);
  }
  guard.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
  EXPECT_EQ(skill->counters().updates, 2u);
  EXPECT_EQ(skill->counters().safe_stop_ticks, 0u);
  EXPECT_EQ(skill->counters().ticks, 4000u);
}

TEST_F(Fixture, ARePlannedLatePickMovesThePlaceByTheDemonstratedIntervalOnTheNextTick) {
  SkillConfig cfg = syn::skill_config();
  cfg.grasp = true;
  ASSERT_EQ(skill->init(cfg, image(), *tkmp, *mkmp), Status::kOk);
  ASSERT_EQ(skill->start(input()), Status::kOk);
  const TaskKnowledge& task = skill->task();
  ASSERT_LT(task.tau_place + kMinReachLead, task.tau_end)
      << "the synthetic span leaves room for a late pick and its place";
  SkillOutput out;
  // The place point, asked for at the start (as the simulator's person does).
  hal::TargetObservation place = reach(task.place_position, 1, 0.0);
  place.role = static_cast<std::uint8_t>(hal::TargetRole::kPlace);
  place.intent = static_cast<std::uint8_t>(hal::TargetIntent::kDefault);
  (void)skill->step(input(true, place), out);
  ASSERT_TRUE(out.goal_event);
  ASSERT_EQ(out.event.status, Status::kOk) << to_string(out.event.refusal);
  // Run to just before the demonstrated pick.
  std::uint32_t seq = 100;
  int guard = 0;
  while (skill->tau() < task.tau_pick - 0.5 * kMinPickLead && ++guard < 60000) {
    (void)skill->step(input(), out);
    plant.base_cmd = out.base;
    plant.arm_cmd = out.arm;
    ++plant.arm_writes;
    plant.step(1e-3);
  }
  ASSERT_LT(guard, 60000);
  // The object nudged 10 cm as the gripper is about to close: too late for the demonstrated pick time.
  hal::TargetObservation nudge = reach(task.pick_position + Vec3(0.1, 0.0, 0.0), ++seq, 0.0);
  nudge.intent = static_cast<std::uint8_t>(hal::TargetIntent::kPick);
  (void)skill->step(input(true, nudge), out);
  ASSERT_TRUE(out.goal_event);
  ASSERT_EQ(out.event.status, Status::kOk) << to_string(out.event.refusal);
  EXPECT_TRUE(out.event.pick);
  const double pick_via = out.event.tau_via;
  EXPECT_GT(pick_via, task.tau_pick) << "timed like a reach, after the demonstrated pick";
  // The next tick (no target): the place via-point keeps the demonstrated pick-to-place interval.
  plant.step(1e-3);
  (void)skill->step(input(), out);
  ASSERT_TRUE(out.goal_event);
  EXPECT_EQ(out.event.role, hal::TargetRole::kPlace);
  EXPECT_EQ(out.event.status, Status::kOk) << to_string(out.event.refusal) << " placement "
                                           << static_cast<int>(out.event.placement);
  EXPECT_TRUE(out.event.changed);
  EXPECT_NEAR(out.event.tau_via, pick_via + (task.tau_place - task.tau_pick), 2e-3);
  EXPECT_LT((out.event.target - skill->encoded_place()).norm(), 1e-12) << "the same place point";
  // And only once.
  plant.step(1e-3);
  (void)skill->step(input(), out);
  EXPECT_FALSE(out.goal_event);
}

TEST_F(Fixture, ARefusedTargetLeavesTheReferenceExactlyAsItWas) {
  ASSERT_EQ(skill->init(syn::skill_config(), image(), *tkmp, *mkmp), Status::kOk);
  ASSERT_EQ(skill->start(input()), Status::kOk);
  SkillOutput out;
  (void)skill->step(input(), out);
  ReferenceSample before, after;
  ASSERT_EQ(skill->reference().sample(12.0, before), Status::kOk);
  (void)skill->step(input(true, reach(Vec3(2.2, 0.9, 0.85), 1, 500.0)), out);  // via far past the span
  EXPECT_TRUE(out.goal_event);
  EXPECT_TRUE(out.faults.target_refused);
  EXPECT_EQ(out.event.refusal, GoalRefusal::kViaOutsideSpan);
  ASSERT_EQ(skill->reference().sample(12.0, after), Status::kOk);
  EXPECT_EQ(before.ee_position, after.ee_position);
  EXPECT_EQ(before.base_pose, after.base_pose);
  EXPECT_EQ(skill->counters().refused, 1u);
}

TEST_F(Fixture, TheReferenceTimeAdvancesAtTheRateAndWithSkippedPeriods) {
  SkillConfig c = syn::skill_config();
  c.time_rate = 0.5;
  ASSERT_EQ(skill->init(c, image(), *tkmp, *mkmp), Status::kOk);
  ASSERT_EQ(skill->start(input()), Status::kOk);
  SkillOutput out;
  for (int k = 0; k < 10; ++k) (void)skill->step(input(), out);
  EXPECT_NEAR(out.tau, 0.5 * 9e-3, 1e-15) << "the 10th tick samples 9 periods after the start";
  SkillInput late = input();
  late.missed_periods = 4;
  (void)skill->step(late, out);
  EXPECT_NEAR(out.tau, 0.5 * 14e-3, 1e-15);
  EXPECT_EQ(out.time_rate, 0.5);
}

// The learned mean passes the demonstrated pick point only within centimetres, so a grasping skill always gives
// its first object target a via-point (a pick at the learned pick time), while a reaching skill plays the
// demonstration unchanged for a target at the demonstrated point.
TEST_F(Fixture, AGraspingSkillAlwaysPlansItsFirstObjectTargetAndAReachingSkillKeepsTheDemonstration) {
  for (const bool grasp : {true, false}) {
    SkillConfig c = syn::skill_config();
    c.grasp = grasp;
    ASSERT_EQ(skill->init(c, image(), *tkmp, *mkmp), Status::kOk);
    ASSERT_EQ(skill->start(input()), Status::kOk);
    SkillOutput out;
    (void)skill->step(input(), out);
    hal::TargetObservation at_a = reach(image().task.pick_position, 1, 0.0);
    at_a.intent = static_cast<std::uint8_t>(hal::TargetIntent::kDefault);
    (void)skill->step(input(true, at_a), out);
    ASSERT_TRUE(out.goal_event);
    EXPECT_FALSE(out.faults.target_refused) << to_string(out.event.refusal);
    EXPECT_EQ(out.event.changed, grasp);
    EXPECT_EQ(out.event.pick, grasp);
    if (grasp) {
      EXPECT_DOUBLE_EQ(out.event.tau_via, image().task.t_pick);
    }
  }
}

// "Reach" means arrive and stay: a reaching skill's reference comes to rest at the reach's via time (the EE at the
// target, velocity 0) and stays there until the next goal, which starts the clock again.
TEST_F(Fixture, AReachingSkillRestsAtAReachedTargetUntilTheNextGoal) {
  SkillConfig c = syn::skill_config();
  c.grasp = false;
  ASSERT_EQ(skill->init(c, image(), *tkmp, *mkmp), Status::kOk);
  ASSERT_EQ(skill->start(input()), Status::kOk);
  SkillOutput out;
  (void)skill->step(input(), out);
  const Vec3 target = image().task.pick_position + Vec3(-0.1, 0.1, 0.05);
  (void)skill->step(input(true, reach(target, 1, 4.0)), out);
  ASSERT_TRUE(out.goal_event);
  ASSERT_FALSE(out.faults.target_refused) << to_string(out.event.refusal);
  const double tau_via = out.event.tau_via;
  auto run = [&](int ticks) {
    for (int k = 0; k < ticks; ++k) {
      (void)skill->step(input(), out);
      plant.base_cmd = out.base;
      plant.arm_cmd = out.arm;
      ++plant.arm_writes;
      plant.step(1e-3);
    }
  };
  run(8000);  // 8 s: well past the via time
  EXPECT_NEAR(out.tau, tau_via, 1e-9);
  EXPECT_LT(out.time_rate, 1e-6);
  EXPECT_LT((out.reference.ee_position - target).norm(), 1e-3);
  EXPECT_LT(out.reference.ee_velocity.norm(), 1e-6);
  // The next goal releases the clock (its update replaces the rested-at via-point, which lies at the anchor).
  (void)skill->step(input(true, reach(target + Vec3(0.0, -0.2, 0.0), 2, 14.0)), out);
  ASSERT_FALSE(out.faults.target_refused) << to_string(out.event.refusal);
  run(1000);
  EXPECT_GT(out.tau, tau_via + 0.1);
}

}  // namespace
}  // namespace wbl::skill
