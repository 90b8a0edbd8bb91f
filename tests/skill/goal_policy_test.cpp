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
  // At 24 s that would leave less than kMinReachLead: refused, not squeezed.
  EXPECT_EQ(plan_goal(obs(far, hal::TargetIntent::kReach), ctx(24.0, 1.0), cfg, task(), task().pick_position, mkmp(),
                      placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kViaOutsideSpan);
}

TEST_F(Policy, ATargetBeyondAWallOfTheRoomIsRefusedAsUnreachableWithTheReason) {
  // The paper's lab: the east wall's inner face is at x = 5.5 m. A target 0.3 m behind it could be "reached" from a
  // clear pose on the far side; from inside the room it cannot.
  SkillConfig cfg;
  PlannedGoal g;
  GoalRefusal r = GoalRefusal::kNone;
  EXPECT_EQ(plan_goal(obs(Vec3(6.0, 0.5, 1.0), hal::TargetIntent::kReach), ctx(1.0, 1.0), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOutOfDomain);
  EXPECT_EQ(r, GoalRefusal::kUnreachable);
  EXPECT_EQ(g.placement, world::PlacementReason::kBeyondAWall) << world::to_string(g.placement);
  // A reachable target in the room is not affected.
  EXPECT_EQ(plan_goal(obs(Vec3(2.2, 0.6, 0.9), hal::TargetIntent::kReach), ctx(1.0, 1.0), cfg, task(),
                      task().pick_position, mkmp(), placement(), g, &r),
            Status::kOk);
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
