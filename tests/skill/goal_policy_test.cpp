// The goal policy: how a perceived target becomes a T-KMP goal, and every reason a target is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "wbl/rt/synthetic_task.hpp"
#include "wbl/skill/goal_policy.hpp"

namespace wbl::skill {
namespace {

struct Policy : ::testing::Test {
  static kmp::Mkmp& mkmp() {
    static auto m = [] {
      auto p = std::make_unique<kmp::Mkmp>();
      kmp::MkmpReference ref;
      rt::synthetic::make_mkmp_reference(ref);
      EXPECT_EQ(p->init(rt::synthetic::mkmp_config(), ref), Status::kOk);
      return p;
    }();
    return *m;
  }
  static world::BasePlacement& placement() {
    static auto p = [] {
      auto b = std::make_unique<world::BasePlacement>();
      EXPECT_EQ(b->configure(world::BasePlacementConfig{}), Status::kOk);
      return b;
    }();
    return *p;
  }
  TaskKnowledge task() const {
    TaskKnowledge t;
    t.pick_position = Vec3(2.0, 0.5, 0.9);
    t.place_position = Vec3(2.5, 0.8, 0.9);
    t.contact_velocity = Vec3(0.05, 0.16, 0.07);
    t.tau_pick = 18.0;
    t.tau_place = 24.0;
    t.tau_begin = 0.0;
    t.tau_end = 26.0;
    return t;
  }
  GoalContext ctx(double t_now, double rate) const {
    GoalContext c;
    c.now = static_cast<hal::TimeUs>(std::llround(t_now * 1e6));
    c.tau_now = rate * t_now;
    c.tau_anchor = c.tau_now + rate * 1e-3;
    c.time_rate = rate;
    c.ee_position = Vec3(0.7, 0.0, 1.0);
    return c;
  }
  /// ctx(t_now, 1) with the clock's schedule `schedule`, emptied (nominal rate 1).
  GoalContext scheduled(double t_now, ClockSchedule& schedule) const {
    schedule.reset(1.0);
    GoalContext c = ctx(t_now, 1.0);
    c.schedule = &schedule;
    return c;
  }
  static hal::TargetObservation obs(const Vec3& p, hal::TargetIntent intent = hal::TargetIntent::kDefault,
                                    double via_s = 0.0, hal::TargetRole role = hal::TargetRole::kObject) {
    hal::TargetObservation o{};
    o.x = p.x();
    o.y = p.y();
    o.z = p.z();
    o.valid = 1;
    o.role = static_cast<std::uint8_t>(role);
    o.intent = static_cast<std::uint8_t>(intent);
    o.via_time = static_cast<hal::TimeUs>(std::llround(via_s * 1e6));
    return o;
  }
};

TEST_F(Policy, APickIsAskedAtTheViaTimeWithTheContactVelocityScaledToReferenceTime) {
  SkillConfig cfg;
  PlannedGoal g;
  GoalRefusal r;
  const double rate = 0.8;
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kPick, 20.0), ctx(5.0, rate), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOk);
  EXPECT_TRUE(g.changed);
  EXPECT_TRUE(g.pick);
  EXPECT_EQ(g.goal.id, kObjectGoalId);
  EXPECT_NEAR(g.goal.t_via, rate * 20.0, 1e-12) << "the asked run time mapped at the reference rate";
  EXPECT_EQ(g.goal.velocity, kmp::GoalVelocity::kGiven);
  EXPECT_LT((g.goal.ee_velocity - task().contact_velocity / rate).norm(), 1e-15) << "d p / d tau = v / rate";
  EXPECT_LT((g.velocity - task().contact_velocity).norm(), 1e-15) << "in run time: the demonstrated velocity";
  EXPECT_TRUE(g.goal.base_given);
  EXPECT_TRUE(g.goal.base_pose.allFinite());
}

TEST_F(Policy, DefaultIntentPicksInAGraspingSkillAndReachesInAReachingSkillOrWhileHolding) {
  SkillConfig grasping, reaching;
  reaching.grasp = false;
  PlannedGoal g;
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9)), ctx(1.0, 1.0), grasping, task(), task().pick_position, mkmp(), placement(), g,
                      nullptr),
            Status::kOk);
  EXPECT_TRUE(g.pick);
  EXPECT_NEAR(g.goal.t_via, task().tau_pick, 1e-12) << "the learned pick phase";
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9)), ctx(1.0, 1.0), reaching, task(), task().pick_position, mkmp(), placement(), g,
                      nullptr),
            Status::kOk);
  EXPECT_FALSE(g.pick);
  EXPECT_EQ(g.goal.velocity, kmp::GoalVelocity::kGiven) << "a reach arrives at rest";
  EXPECT_EQ(g.goal.ee_velocity, Vec3::Zero());
  GoalContext holding = ctx(1.0, 1.0);
  holding.holding = true;
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9)), holding, grasping, task(), task().pick_position, mkmp(), placement(), g, nullptr),
            Status::kOk);
  EXPECT_FALSE(g.pick);
}

TEST_F(Policy, AfterThePlaceAMovedObjectIsReachedNotCarriedOffAgain) {
  SkillConfig grasping;
  GoalContext done = ctx(10.0, 1.0);  // placed early (a logic check: the policy only reads the flag)
  done.placed = true;
  PlannedGoal g;
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9)), done, grasping, task(), task().pick_position, mkmp(), placement(), g,
                      nullptr),
            Status::kOk);
  EXPECT_FALSE(g.pick);
  EXPECT_EQ(g.goal.ee_velocity, Vec3::Zero()) << "a reach, at rest";
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kPick), done, grasping, task(), task().pick_position,
                      mkmp(), placement(), g, nullptr),
            Status::kOk);
  EXPECT_TRUE(g.pick) << "a pick the person asks for is still a pick";
}

TEST_F(Policy, APickMovedTooCloseToTheDemonstratedPickTimeIsTimedLikeAReach) {
  SkillConfig grasping;
  const double rate = 1.0;
  PlannedGoal g;
  // Just before the learned pick (18 s), the object nudged 10 cm: too late to be there at 18 s.
  const double t = task().tau_pick - 0.5 * kMinPickLead;
  const Vec3 nudged = task().pick_position + Vec3(0.1, 0.0, 0.0);
  GoalContext c = ctx(t, rate);
  c.ee_position = task().pick_position;
  ASSERT_EQ(plan_goal(obs(nudged), c, grasping, task(), task().pick_position, mkmp(), placement(), g, nullptr),
            Status::kOk);
  EXPECT_TRUE(g.pick);
  EXPECT_NEAR(g.goal.t_via, c.tau_now + rate * kMinReachLead, 1e-9) << "the automatic reach lead";
  // With kMinPickLead to spare, the demonstrated pick time stays.
  c = ctx(task().tau_pick - 2.0 * kMinPickLead, rate);
  ASSERT_EQ(plan_goal(obs(nudged), c, grasping, task(), task().pick_position, mkmp(), placement(), g, nullptr),
            Status::kOk);
  EXPECT_NEAR(g.goal.t_via, task().tau_pick, 1e-12);
}

TEST_F(Policy, ALatePickWithoutTheDemonstratedPickToPlaceIntervalBeforeTheSpanEndIsRefused) {
  SkillConfig grasping;
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  // Pick at 21 s + the 6 s pick-to-place interval = 27 s > the 26 s span end.
  GoalContext c = ctx(19.5, 1.0);
  c.ee_position = task().pick_position;
  EXPECT_EQ(plan_goal(obs(task().pick_position + Vec3(0.1, 0.0, 0.0)), c, grasping, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kViaOutsideSpan);
  // A reach at the same moment is still taken (nothing has to follow it).
  SkillConfig reaching;
  reaching.grasp = false;
  EXPECT_EQ(plan_goal(obs(task().pick_position + Vec3(0.1, 0.0, 0.0)), c, reaching, task(), task().pick_position,
                      mkmp(), placement(), g, &r),
            Status::kOk);
}

TEST_F(Policy, ATargetTheReferenceAlreadyEncodesMakesNoUpdateUnlessATimeIsAsked) {
  SkillConfig cfg;
  PlannedGoal g;
  const Vec3 near = task().pick_position + Vec3(0.003, 0.0, 0.0);
  ASSERT_EQ(plan_goal(obs(near), ctx(1.0, 1.0), cfg, task(), task().pick_position, mkmp(), placement(), g, nullptr), Status::kOk);
  EXPECT_FALSE(g.changed);
  ASSERT_EQ(plan_goal(obs(near, hal::TargetIntent::kDefault, 9.0), ctx(1.0, 1.0), cfg, task(), task().pick_position,
                      mkmp(), placement(), g, nullptr),
            Status::kOk);
  EXPECT_TRUE(g.changed);
}

TEST_F(Policy, EveryRefusalIsNamedAndChangesNothing) {
  SkillConfig grasping, reaching;
  reaching.grasp = false;
  struct Case {
    hal::TargetObservation o;
    const SkillConfig* cfg;
    double t_now;
    Status status;
    GoalRefusal refusal;
  };
  hal::TargetObservation nan_obs = obs(Vec3(2, 0.5, 0.9));
  nan_obs.y = std::nan("");
  hal::TargetObservation bad_role = obs(Vec3(2, 0.5, 0.9));
  bad_role.role = 7;
  const Case cases[] = {
      {nan_obs, &grasping, 1.0, Status::kInvalidArgument, GoalRefusal::kNonFinite},
      {obs(Vec3(6.0, 0.5, 1.0)), &grasping, 1.0, Status::kOutOfDomain, GoalRefusal::kOutsideWorkspace},
      {bad_role, &grasping, 1.0, Status::kInvalidArgument, GoalRefusal::kBadRole},
      {obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kPick), &reaching, 1.0, Status::kInvalidArgument,
       GoalRefusal::kPickNotInSkill},
      {obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kReach, 3.0), &grasping, 5.0, Status::kOutOfDomain,
       GoalRefusal::kViaInPast},
      {obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kReach, 40.0), &grasping, 5.0, Status::kOutOfDomain,
       GoalRefusal::kViaOutsideSpan},
  };
  for (const Case& c : cases) {
    PlannedGoal g;
    g.goal.t_via = -42.0;
    GoalRefusal r = GoalRefusal::kNone;
    EXPECT_EQ(plan_goal(c.o, ctx(c.t_now, 1.0), *c.cfg, task(), task().pick_position, mkmp(), placement(), g, &r), c.status)
        << to_string(c.refusal);
    EXPECT_EQ(r, c.refusal) << to_string(r);
    EXPECT_EQ(g.goal.t_via, -42.0) << "the output is untouched";
  }
}

TEST_F(Policy, ALateAutomaticReachComesForwardToTheSpanEndMarginOrIsRefused) {
  SkillConfig cfg;
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  // 1.5 m away at 23 s: distance / kAutoReachSpeed = 3 s would end past 26 - 1 s; it comes to 25 s.
  const Vec3 far = Vec3(0.7, 0.0, 1.0) + Vec3(0.0, 1.5, 0.0);
  ASSERT_EQ(plan_goal(obs(far, hal::TargetIntent::kReach), ctx(23.0, 1.0), cfg, task(), task().pick_position,
                      mkmp(), placement(), g, &r),
            Status::kOk)
      << to_string(r);
  EXPECT_DOUBLE_EQ(g.goal.t_via, task().tau_end - kReachSpanEndMargin);
  // At 24.5 s that would leave less than kMinReachLead, and the capped lead (kMaxReachLead) ends past the span:
  // refused, not squeezed.
  EXPECT_EQ(plan_goal(obs(far, hal::TargetIntent::kReach), ctx(24.5, 1.0), cfg, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kViaOutsideSpan);
}

TEST_F(Policy, ATimedPickAndPlaceKeepTheirLearnedPhasesDueAtThePersonsTimes) {
  SkillConfig cfg;
  ClockSchedule schedule;
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  // The place at t = 2 s, wanted by 28 s: the demonstrated release (tau 24), due at 28 s.
  GoalContext c = scheduled(2.0, schedule);
  ASSERT_EQ(plan_goal(obs(task().place_position + Vec3(0.05, 0.0, 0.0), hal::TargetIntent::kDefault, 28.0,
                          hal::TargetRole::kPlace),
                      c, cfg, task(), task().place_position, mkmp(), placement(), g, &r),
            Status::kOk)
      << to_string(r);
  EXPECT_EQ(g.goal.t_via, task().tau_place);
  ASSERT_TRUE(g.due_given);
  EXPECT_EQ(g.due, obs(Vec3::Zero(), hal::TargetIntent::kDefault, 28.0).via_time);
  schedule.set(kPlaceGoalId, g.due, g.goal.t_via);
  // The pick at t = 15 s (tau 14.2 on the place's schedule), wanted by 23 s: the demonstrated grasp (tau 18), due at
  // 23 s; the contact velocity is given at the rate the clock then plays at, (18 - tau_now) / 8 s.
  c = ctx(15.0, 1.0);
  c.tau_now = 2.0 + (24.0 - 2.0) / 26.0 * 13.0;
  c.tau_anchor = c.tau_now + 1e-3;
  c.schedule = &schedule;
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kPick, 23.0), c, cfg, task(), task().pick_position,
                      mkmp(), placement(), g, &r),
            Status::kOk)
      << to_string(r);
  EXPECT_TRUE(g.pick);
  EXPECT_EQ(g.goal.t_via, task().tau_pick);
  ASSERT_TRUE(g.due_given);
  const double rate_at_pick = (task().tau_pick - c.tau_now) / 8.0;
  EXPECT_LT((g.goal.ee_velocity - task().contact_velocity / rate_at_pick).norm(), 1e-9);
  // Wanted sooner than the schedule reaches the grasp: the pick is timed on the schedule, with no due point.
  ASSERT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kPick, 17.0), c, cfg, task(), task().pick_position,
                      mkmp(), placement(), g, &r),
            Status::kOk);
  EXPECT_FALSE(g.due_given);
  EXPECT_NEAR(g.goal.t_via, schedule.tau_at(c.now, c.tau_now, obs(Vec3::Zero(), {}, 17.0).via_time), 1e-12);
  EXPECT_LT(g.goal.t_via, task().tau_pick);
}

TEST_F(Policy, ATimedReachPastTheSpanEndComesToItsMarginDueAtThePersonsTimeOrIsRefusedWhenFarTooLate) {
  SkillConfig reaching;
  reaching.grasp = false;
  ClockSchedule schedule;
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  GoalContext c = scheduled(21.0, schedule);
  const Vec3 p(2.2, 0.6, 0.9);
  // Within the span at the nominal rate: the nominal mapping, no due point.
  ASSERT_EQ(plan_goal(obs(p, hal::TargetIntent::kReach, 23.0), c, reaching, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOk);
  EXPECT_EQ(g.goal.t_via, c.tau_now + 2.0);
  EXPECT_FALSE(g.due_given);
  // 28 s would be tau 28, past the span (26 s): kReachSpanEndMargin before its end, due at 28 s.
  ASSERT_EQ(plan_goal(obs(p, hal::TargetIntent::kReach, 28.0), c, reaching, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOk)
      << to_string(r);
  EXPECT_EQ(g.goal.t_via, task().tau_end - kReachSpanEndMargin);
  ASSERT_TRUE(g.due_given);
  EXPECT_EQ(g.due, obs(p, hal::TargetIntent::kReach, 28.0).via_time);
  // 60 s would play the last 4 s of the span over 39 s, below kMinScheduleRate: refused, and named.
  g.goal.t_via = -42.0;
  EXPECT_EQ(plan_goal(obs(p, hal::TargetIntent::kReach, 60.0), c, reaching, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kViaOutsideSpan);
  EXPECT_EQ(g.goal.t_via, -42.0) << "the output is untouched";
  // The last time the clock can name (a corrupt or wrapped observation): refused as past the span, not wrapped.
  hal::TargetObservation at_the_end = obs(p, hal::TargetIntent::kReach);
  at_the_end.via_time = ~hal::TimeUs{0};
  EXPECT_EQ(plan_goal(at_the_end, c, reaching, task(), task().pick_position, mkmp(), placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kViaOutsideSpan);
  // Past the margin already: nothing left to slow down to.
  c = scheduled(25.5, schedule);
  EXPECT_EQ(plan_goal(obs(p, hal::TargetIntent::kReach, 30.0), c, reaching, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kViaOutsideSpan);
}

TEST_F(Policy, ATargetBeyondAWallInsideTheRoomIsRefusedAsUnreachableWithTheReason) {
  // The paper's lab with a partition wall x in [2.5, 2.7] m, y in [-2.5, 0] m (inside the room, so inside the
  // skill's workspace). A target 0.9 m behind it could be "reached" from a clear pose on the far side; from the
  // robot's side (base at the origin) it cannot. (A target behind an outer wall lies outside the workspace:
  // ATargetOutsideTheWorkspaceIsRefusedBeforeAnythingIsPlanned.)
  SkillConfig cfg;
  cfg.obstacles.boxes[static_cast<std::size_t>(cfg.obstacles.count++)] =
      world::Obstacle{2.5, 2.7, -2.5, 0.0, 2.5, world::ObstacleKind::kWall};
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  EXPECT_EQ(plan_goal(obs(Vec3(3.6, -1.5, 1.0), hal::TargetIntent::kReach), ctx(1.0, 1.0), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kUnreachable) << to_string(r);
  EXPECT_EQ(g.placement, world::PlacementReason::kBeyondAWall) << world::to_string(g.placement);
  // A reachable target in the room is not affected.
  EXPECT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kReach), ctx(1.0, 1.0), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOk);
}

TEST_F(Policy, ATargetOutsideTheWorkspaceIsRefusedBeforeAnythingIsPlanned) {
  // The paper's lab: walls' outer faces at x -1.7 / 5.7 m, y -2.7 / 3.7 m, 2.5 m high (world::paper_lab()).
  SkillConfig cfg;
  const control::Workspace w = skill_workspace(cfg.obstacles);
  const Vec3 outside[] = {
      Vec3(6.0, 0.5, 1.0),    // EE x behind the east wall
      Vec3(2.2, -2.9, 1.0),   // EE y behind the south wall
      Vec3(2.2, 0.6, 2.6),    // EE z above the walls' top
      Vec3(2.2, 0.6, -0.01),  // EE z below the floor
  };
  for (const Vec3& p : outside) {
    ASSERT_FALSE(control::contains_ee(w, p)) << p.transpose();
    for (hal::TargetRole role : {hal::TargetRole::kObject, hal::TargetRole::kPlace}) {
      PlannedGoal g;
      g.goal.t_via = -42.0;
      GoalRefusal r = GoalRefusal::kNone;
      EXPECT_EQ(plan_goal(obs(p, hal::TargetIntent::kDefault, 9.0, role), ctx(1.0, 1.0), cfg, task(),
                          task().pick_position, mkmp(), placement(), g, &r),
                Status::kOutOfDomain)
          << p.transpose();
      EXPECT_EQ(r, GoalRefusal::kOutsideWorkspace) << to_string(r) << " at " << p.transpose();
      EXPECT_STREQ(to_string(r), "target outside the workspace");
      EXPECT_EQ(g.placement, world::PlacementReason::kNone) << "refused before the placement ran";
      EXPECT_EQ(g.goal.t_via, -42.0) << "the output is untouched";
    }
  }
  // Inside: planned as before (the box's faces are inclusive).
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  EXPECT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kReach), ctx(1.0, 1.0), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOk)
      << to_string(r);
  EXPECT_EQ(r, GoalRefusal::kNone);
  // No walls: the model plausibility default (|x|, |y| <= 100 m, z in [-0.5, 3] m) bounds the target.
  SkillConfig open;
  open.obstacles = world::ObstacleMap{};
  EXPECT_EQ(plan_goal(obs(Vec3(150.0, 0.5, 1.0), hal::TargetIntent::kReach), ctx(1.0, 1.0), open, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kOutsideWorkspace) << to_string(r);
  EXPECT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 3.2), hal::TargetIntent::kReach), ctx(1.0, 1.0), open, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kOutsideWorkspace) << to_string(r);
}

TEST_F(Policy, TheSkillsWorkspaceIsTheBoundingBoxOfItsWallsWithinThePlausibilityDefault) {
  // The paper's lab: the room's walls (0.2 m thick, 2.5 m high) around x in [-1.5, 5.5] m, y in [-2.5, 3.5] m.
  const control::Workspace lab = skill_workspace(world::paper_lab());
  EXPECT_DOUBLE_EQ(lab.x_min, -1.7);
  EXPECT_DOUBLE_EQ(lab.x_max, 5.7);
  EXPECT_DOUBLE_EQ(lab.y_min, -2.7);
  EXPECT_DOUBLE_EQ(lab.y_max, 3.7);
  EXPECT_DOUBLE_EQ(lab.ee_z_min, 0.0);
  EXPECT_DOUBLE_EQ(lab.ee_z_max, 2.5);
  EXPECT_EQ(control::validate(lab), Status::kOk);
  // No obstacles, or tables only (a table does not bound the room): the default.
  const control::Workspace plausible{};
  EXPECT_DOUBLE_EQ(plausible.x_max, model::plausible::kWorkspaceHalfExtent);
  EXPECT_DOUBLE_EQ(plausible.ee_z_min, model::plausible::kEeMinZ);
  EXPECT_DOUBLE_EQ(plausible.ee_z_max, model::plausible::kEeMaxZ);
  world::ObstacleMap tables{};
  tables.boxes[0] = world::Obstacle{3.40, 4.20, -0.30, 1.60, 0.723, world::ObstacleKind::kTable};
  tables.count = 1;
  for (const world::ObstacleMap& m : {world::ObstacleMap{}, tables}) {
    const control::Workspace w = skill_workspace(m);
    EXPECT_EQ(w.x_min, plausible.x_min);
    EXPECT_EQ(w.x_max, plausible.x_max);
    EXPECT_EQ(w.y_min, plausible.y_min);
    EXPECT_EQ(w.y_max, plausible.y_max);
    EXPECT_EQ(w.ee_z_min, plausible.ee_z_min);
    EXPECT_EQ(w.ee_z_max, plausible.ee_z_max);
  }
  // Walls beyond the default are cut to it; a wall higher than the default EE height too.
  world::ObstacleMap big{};
  big.boxes[0] = world::Obstacle{-150.0, -140.0, -5.0, 5.0, 4.0, world::ObstacleKind::kWall};
  big.boxes[1] = world::Obstacle{10.0, 11.0, -5.0, 5.0, 2.0, world::ObstacleKind::kWall};
  big.count = 2;
  const control::Workspace cut = skill_workspace(big);
  EXPECT_DOUBLE_EQ(cut.x_min, -model::plausible::kWorkspaceHalfExtent);
  EXPECT_DOUBLE_EQ(cut.x_max, 11.0);
  EXPECT_DOUBLE_EQ(cut.y_min, -5.0);
  EXPECT_DOUBLE_EQ(cut.y_max, 5.0);
  EXPECT_DOUBLE_EQ(cut.ee_z_min, 0.0);
  EXPECT_DOUBLE_EQ(cut.ee_z_max, model::plausible::kEeMaxZ);
}

TEST_F(Policy, APlaceRequestIsGoalOneAtTheLearnedPlaceTimeWithAFreeVelocity) {
  SkillConfig cfg;
  PlannedGoal g;
  ASSERT_EQ(plan_goal(obs(Vec3(2.6, 0.9, 0.9), hal::TargetIntent::kDefault, 0.0, hal::TargetRole::kPlace),
                      ctx(1.0, 1.0), cfg, task(), task().place_position, mkmp(), placement(), g, nullptr),
            Status::kOk);
  EXPECT_EQ(g.goal.id, kPlaceGoalId);
  EXPECT_FALSE(g.pick);
  EXPECT_NEAR(g.goal.t_via, task().tau_place, 1e-12);
  EXPECT_EQ(g.goal.velocity, kmp::GoalVelocity::kDontCare);
}

}  // namespace
}  // namespace wbl::skill

namespace wbl::skill {
namespace {

TEST_F(Policy, APickAtTheTablesFarSideGoesAroundTheTableAndSettlesWithTheHandAboveTheTarget) {
  SkillConfig cfg;
  cfg.obstacles = world::paper_lab();
  world::BaseRoutePlanner routes;
  ASSERT_EQ(routes.configure(world::BaseRouteConfig{}), Status::kOk);
  const Vec3 far(4.108, 0.791, 0.795);  // 9 cm from the far edge: only a base beyond the table reaches it
  PlannedGoal g;
  GoalRefusal r;
  ASSERT_EQ(plan_goal(obs(far, hal::TargetIntent::kPick), ctx(1.0, 1.0), cfg, task(), task().pick_position, mkmp(),
                      placement(), g, &r, &routes),
            Status::kOk)
      << to_string(r);
  EXPECT_GT(g.goal.base_pose.x(), 4.20);  // beyond the table
  ASSERT_TRUE(g.routed);
  EXPECT_EQ(g.route_corners, 2);
  EXPECT_GT(g.route_length, g.goal.base_pose.head<2>().norm());
  EXPECT_DOUBLE_EQ(g.goal.base_settle, kBaseSettleLead);
  EXPECT_DOUBLE_EQ(g.route.tau_end, g.goal.t_via - kBaseSettleLead);
  EXPECT_DOUBLE_EQ(g.route.tau_hold, g.goal.t_via);  // the base stays at the placed pose until the grasp
  EXPECT_DOUBLE_EQ(g.route.tau_begin, ctx(1.0, 1.0).tau_anchor);  // where the anchor pins the T-KMP
  EXPECT_TRUE(g.goal.settle_hand);
  EXPECT_EQ(g.goal.settle_ee_position, far + Vec3(0.0, 0.0, kRouteSettleLift));
  EXPECT_GE(g.route.carry_height, 0.723 + kRouteHandLift);
  // Without a route planner the same goal has no window (and the straight way would cross the table).
  PlannedGoal plain;
  ASSERT_EQ(plan_goal(obs(far, hal::TargetIntent::kPick), ctx(1.0, 1.0), cfg, task(), task().pick_position, mkmp(),
                      placement(), plain, &r),
            Status::kOk);
  EXPECT_EQ(plain.route_corners, 0);
}

TEST_F(Policy, AGoalThatCannotBeReachedByAnyRouteIsRefusedWithNoRoute) {
  SkillConfig cfg;
  cfg.obstacles = world::paper_lab();
  // A pen of walls around the robot: every pose the far target needs lies outside it.
  auto add = [&cfg](double x0, double x1, double y0, double y1) {
    cfg.obstacles.boxes[static_cast<std::size_t>(cfg.obstacles.count++)] =
        world::Obstacle{x0, x1, y0, y1, 0.5, world::ObstacleKind::kTable};
  };
  add(-1.0, 1.2, -1.2, -1.0);
  add(-1.0, 1.2, 1.0, 1.2);
  add(-1.0, -0.8, -1.0, 1.0);
  add(1.0, 1.2, -1.0, 1.0);
  world::BaseRoutePlanner routes;
  ASSERT_EQ(routes.configure(world::BaseRouteConfig{}), Status::kOk);
  PlannedGoal g;
  GoalRefusal r;
  EXPECT_EQ(plan_goal(obs(Vec3(4.108, 0.791, 0.795), hal::TargetIntent::kPick), ctx(1.0, 1.0), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r, &routes),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kUnreachable);
  EXPECT_EQ(g.placement, world::PlacementReason::kNoRoute) << world::to_string(g.placement);
}

}  // namespace
}  // namespace wbl::skill

namespace wbl::skill {
namespace {

TEST_F(Policy, AReachThatTurnsTheBaseCarriesTheHandInTheBasesFrameToTheViaPointAtRest) {
  SkillConfig cfg;
  cfg.grasp = false;
  world::BaseRoutePlanner routes;
  ASSERT_EQ(routes.configure(world::BaseRouteConfig{}), Status::kOk);
  const Vec3 behind(-0.9, 0.3, 0.8);  // behind the robot at the origin: the base turns about pi
  PlannedGoal g;
  GoalRefusal r;
  ASSERT_EQ(plan_goal(obs(behind, hal::TargetIntent::kReach), ctx(1.0, 1.0), cfg, task(), task().pick_position,
                      mkmp(), placement(), g, &r, &routes),
            Status::kOk)
      << to_string(r);
  ASSERT_TRUE(g.routed);
  EXPECT_DOUBLE_EQ(g.route.tau_begin, ctx(1.0, 1.0).tau_anchor);
  EXPECT_DOUBLE_EQ(g.route.tau_end, g.goal.t_via);  // the route ends on the via-point, where the T-KMP is pinned
  EXPECT_EQ(g.route.blend, 0.0);
  EXPECT_LE(g.route.tau_hold, g.route.tau_end);  // no hold: the reaching skill's clock rests at the via time
  EXPECT_LT((g.route.goal_hand_offset - hand_offset(g.goal.base_pose, behind)).norm(), 1e-12);
  EXPECT_FALSE(g.goal.settle_hand);
  EXPECT_EQ(g.goal.base_settle, 0.0);
}

TEST_F(Policy, AReachTheBaseServesFromWhereItStandsHasNoWindow) {
  SkillConfig cfg;
  cfg.grasp = false;
  world::BaseRoutePlanner routes;
  ASSERT_EQ(routes.configure(world::BaseRouteConfig{}), Status::kOk);
  GoalContext c = ctx(1.0, 1.0);
  const Vec3 target(2.2, 0.6, 1.0);
  PlannedGoal probe;
  GoalRefusal r;
  ASSERT_EQ(plan_goal(obs(target, hal::TargetIntent::kReach), c, cfg, task(), task().pick_position, mkmp(),
                      placement(), probe, &r, &routes),
            Status::kOk);
  c.base_pose = probe.goal.base_pose;  // the base already stands where the placement puts it
  PlannedGoal g;
  ASSERT_EQ(plan_goal(obs(target, hal::TargetIntent::kReach), c, cfg, task(), task().pick_position, mkmp(),
                      placement(), g, &r, &routes),
            Status::kOk);
  EXPECT_FALSE(g.routed);
}

}  // namespace
}  // namespace wbl::skill
