// ReactiveReference (Algorithm 1): start adaptation, goals through the M-KMP, continuity at re-solve, no allocation.
#include "wbl/kmp/reactive_reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>

#include "alloc_guard.hpp"
#include "synthetic.hpp"

namespace {

using namespace wbl::kmp;
using namespace wbl::kmp::test;
using wbl::Status;

constexpr int kNt = 60;      // T-KMP reference points (the project's Tkmp, capacity 128)
constexpr double kT = 12.0;  // [s]

class ReactiveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::printf("seed %llu\n", static_cast<unsigned long long>(kSeed));
    auto tr = std::make_unique<TkmpReference>();
    make_time_reference(*tr, kNt, kT);
    auto mr = std::make_unique<MkmpReference>();
    make_m_reference(*mr, 40);
    KmpConfig ct;
    ct.hyper.length_scale = 0.8;
    ASSERT_EQ(tkmp_->init(ct, *tr), Status::kOk);
    KmpConfig cm;
    cm.hyper.length_scale = 0.3;
    Mkmp::Prior prior;  // the synthetic mapping is affine: base = ee + offset, yaw ~ x
    prior.offset << -0.7, -0.15, -0.06;
    prior.gain << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.1, 0.0, 0.0;
    ASSERT_EQ(mkmp_->init(cm, *mr, prior), Status::kOk);
    ASSERT_EQ(rr_.init(ReactiveReference::Config{}, *tkmp_, *mkmp_), Status::kOk);
  }

  wbl::ReferenceSample at(double t) const {
    wbl::ReferenceSample s;
    EXPECT_EQ(rr_.sample(t, s), Status::kOk);
    return s;
  }

  /// A goal at 8 s off the demonstration, its base placed far from the demonstrated pose, settling 0.6 s before
  /// (under the fixture's kernel length, 0.8 s).
  Goal settling_goal() const {
    Goal g;
    g.t_via = 8.0;
    g.ee_position = time_truth(8.0).head<3>() + Eigen::Vector3d(0.1, 0.15, 0.0);
    g.base_given = true;
    g.base_pose = time_truth(8.0).tail<3>() + wbl::BaseVec(-0.3, 0.4, -0.5);
    g.base_settle = 0.6;
    return g;
  }

  std::unique_ptr<Tkmp> tkmp_ = std::make_unique<Tkmp>();
  std::unique_ptr<Mkmp> mkmp_ = std::make_unique<Mkmp>();
  ReactiveReference rr_;
};

TEST_F(ReactiveTest, StartAdaptsTheReferenceToTheActualInitialStateWithin1mm) {
  const Eigen::Vector3d ee0 = time_truth(0.0).head<3>() + Eigen::Vector3d(0.1, -0.05, 0.08);
  const wbl::BaseVec base0(0.05, -0.1, 0.02);
  ASSERT_EQ(rr_.start(0.0, ee0, base0), Status::kOk);
  const auto s = at(0.0);
  EXPECT_LE((s.ee_position - ee0).norm(), 1e-3);
  EXPECT_LE((s.base_pose - base0).norm(), 1e-3);
  EXPECT_EQ(tkmp_->via_count(), 1);
}

TEST_F(ReactiveTest, GoalIsPassedWithin1mmWithTheMkmpBasePose) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  Goal g;
  g.ee_position = Eigen::Vector3d(2.4, 0.6, 0.93);  // ~0.2 m beside the demonstrated EE path
  g.t_via = 7.3;
  GoalResult res;
  ASSERT_EQ(rr_.set_goal(2.0, g, &res), Status::kOk);
  Mkmp::Output base;
  ASSERT_EQ(mkmp_->predict_mean(g.ee_position, base), Status::kOk);
  EXPECT_EQ(res.base_pose, base);
  EXPECT_TRUE(res.anchored);
  const auto s = at(g.t_via);
  std::printf("goal miss: EE %.3g m, base %.3g\n", (s.ee_position - g.ee_position).norm(),
              (s.base_pose - base).norm());
  EXPECT_LE((s.ee_position - g.ee_position).norm(), 1e-3);
  EXPECT_LE((s.base_pose - base).norm(), 1e-3);
  EXPECT_TRUE(rr_.goal_active(0));
}

TEST_F(ReactiveTest, GivenContactVelocityIsPassedAndDontCareVelocityIsNot) {
  Goal g;
  g.ee_position = time_truth(6.0).head<3>() + Eigen::Vector3d(0.15, 0.1, 0.0);
  g.t_via = 6.0;
  g.velocity = GoalVelocity::kGiven;
  g.ee_velocity = Eigen::Vector3d(0.056, 0.164, 0.072);  // the paper's contact velocity
  ASSERT_EQ(rr_.set_goal(1.0, g), Status::kOk);
  EXPECT_LE((at(6.0).ee_velocity - g.ee_velocity).norm(), 1e-2);
  g.velocity = GoalVelocity::kDontCare;
  ASSERT_EQ(rr_.set_goal(1.0, g), Status::kOk);
  EXPECT_GT((at(6.0).ee_velocity - g.ee_velocity).norm(), 2e-2);
  EXPECT_LE((at(6.0).ee_position - g.ee_position).norm(), 1e-3);
}

TEST_F(ReactiveTest, ReferenceDoesNotJumpWhenReSolvedWhileMoving) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  Goal g;
  g.t_via = 8.0;
  g.ee_position = time_truth(8.0).head<3>() + Eigen::Vector3d(0.25, -0.2, 0.1);
  double worst_p = 0.0, worst_v = 0.0, worst_b = 0.0;
  // Re-solve at a series of times while the reference moves (EE speed ~0.3 m/s), moving the object every time.
  for (int k = 0; k < 8; ++k) {
    const double t_now = 1.0 + 0.7 * k + 0.0003 * k;
    const auto before = at(t_now);
    g.ee_position += Eigen::Vector3d(0.03, 0.02, -0.01);
    ASSERT_EQ(rr_.set_goal(t_now, g), Status::kOk);
    const auto after = at(t_now);
    worst_p = std::max(worst_p, (after.ee_position - before.ee_position).norm());
    worst_v = std::max(worst_v, (after.ee_velocity - before.ee_velocity).norm());
    worst_b = std::max(worst_b, (after.base_pose - before.base_pose).norm());
  }
  std::printf("continuity: max jump EE %.3g m, %.3g m/s, base %.3g\n", worst_p, worst_v, worst_b);
  EXPECT_LE(worst_p, 1e-3);
  EXPECT_LE(worst_v, 1e-2);
  EXPECT_LE(worst_b, 1e-3);
  // The goal is still honoured after all those updates, and only start + anchor + goal are held.
  EXPECT_LE((at(g.t_via).ee_position - g.ee_position).norm(), 1e-3);
  EXPECT_EQ(tkmp_->via_count(), 3);
}

TEST_F(ReactiveTest, WithoutTheAnchorTheReferenceWouldJump) {
  // Same update as above without the anchor: shows the anchor is what keeps the reference continuous.
  ReactiveReference::Config c;
  c.continuity_anchor = false;
  ASSERT_EQ(rr_.init(c, *tkmp_, *mkmp_), Status::kOk);
  Goal g;
  g.t_via = 5.0;
  g.ee_position = time_truth(5.0).head<3>() + Eigen::Vector3d(0.25, -0.2, 0.1);
  const auto before = at(4.0);
  ASSERT_EQ(rr_.set_goal(4.0, g), Status::kOk);
  EXPECT_GT((at(4.0).ee_position - before.ee_position).norm(), 1e-3);  // measured ~9 mm
}

TEST_F(ReactiveTest, MovedObjectReplacesThatGoalsViaPoint) {
  Goal a;
  a.id = 0;
  a.t_via = 6.0;
  a.ee_position = time_truth(6.0).head<3>();
  Goal b = a;
  b.id = 1;
  b.t_via = 10.0;
  b.ee_position = time_truth(10.0).head<3>();
  ASSERT_EQ(rr_.set_goal(1.0, a), Status::kOk);
  ASSERT_EQ(rr_.set_goal(1.1, b), Status::kOk);
  const int held = tkmp_->via_count();
  a.ee_position.x() += 0.1;
  a.t_via = 6.4;  // moved in time too
  ASSERT_EQ(rr_.set_goal(1.2, a), Status::kOk);
  EXPECT_EQ(tkmp_->via_count(), held);
  EXPECT_LE((at(6.4).ee_position - a.ee_position).norm(), 1e-3);
  EXPECT_LE((at(10.0).ee_position - b.ee_position).norm(), 1e-3);
  ASSERT_EQ(rr_.clear_goal(1.3, 1), Status::kOk);
  EXPECT_FALSE(rr_.goal_active(1));
  EXPECT_TRUE(rr_.goal_active(0));
  EXPECT_EQ(rr_.clear_goal(1.3, 1), Status::kNotFound);
}

TEST_F(ReactiveTest, BadGoalsLeaveTheReferenceUnchanged) {
  Goal g;
  g.t_via = 6.0;
  g.ee_position = time_truth(6.0).head<3>();
  ASSERT_EQ(rr_.set_goal(1.0, g), Status::kOk);
  const auto ref_before = at(3.0);
  const int held = tkmp_->via_count();
  Goal bad = g;
  bad.ee_position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rr_.set_goal(2.0, bad), Status::kInvalidArgument);
  bad = g;
  bad.t_via = kT + 1.0;
  EXPECT_EQ(rr_.set_goal(2.0, bad), Status::kOutOfDomain);
  bad = g;
  bad.id = wbl::kReactiveGoalCapacity;
  EXPECT_EQ(rr_.set_goal(2.0, bad), Status::kInvalidArgument);
  EXPECT_EQ(rr_.set_goal(std::numeric_limits<double>::infinity(), g), Status::kInvalidArgument);
  const auto ref_after = at(3.0);
  EXPECT_EQ(ref_after.ee_position, ref_before.ee_position);
  EXPECT_EQ(ref_after.ee_velocity, ref_before.ee_velocity);
  EXPECT_EQ(ref_after.base_pose, ref_before.base_pose);
  EXPECT_EQ(tkmp_->via_count(), held);
}

TEST_F(ReactiveTest, AllGoalSlotsFitAndTheBufferNeverOverflows) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  for (int id = 0; id < wbl::kReactiveGoalCapacity; ++id) {
    Goal g;
    g.id = id;
    g.t_via = 3.0 + id;
    g.ee_position = time_truth(g.t_via).head<3>();
    ASSERT_EQ(rr_.set_goal(0.5 + 0.1 * id, g), Status::kOk) << id;
  }
  EXPECT_EQ(tkmp_->via_count(), wbl::kTkmpViaCapacity);
}

TEST_F(ReactiveTest, ASettleWithTheHandAlsoPinsTheEePositionThereAndNotTheVelocity) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  Goal g = settling_goal();
  g.settle_hand = true;
  g.settle_ee_position = g.ee_position + Eigen::Vector3d(0.0, 0.0, 0.08);
  GoalResult res;
  ASSERT_EQ(rr_.set_goal(2.0, g, &res), Status::kOk);
  ASSERT_TRUE(res.settled);
  const double t_settle = g.t_via - g.base_settle;
  EXPECT_LE((at(t_settle).ee_position - g.settle_ee_position).norm(), 1e-3);
  EXPECT_LE((at(t_settle).base_pose - g.base_pose).norm(), 1e-3);
  EXPECT_LE((at(g.t_via).ee_position - g.ee_position).norm(), 1e-3);
  // Without the hand the EE at the settle time is the KMP's own, well away from that point.
  Goal base_only = g;
  base_only.settle_hand = false;
  ASSERT_EQ(rr_.set_goal(2.1, base_only, &res), Status::kOk);
  EXPECT_GT((at(t_settle).ee_position - g.settle_ee_position).norm(), 1e-2);
  // A non-finite hand point is refused and leaves the reference as it was.
  const wbl::ReferenceSample before = at(5.0);
  Goal bad = g;
  bad.settle_ee_position.x() = std::nan("");
  EXPECT_EQ(rr_.set_goal(2.2, bad, &res), Status::kInvalidArgument);
  EXPECT_EQ(at(5.0).ee_position, before.ee_position);
}

TEST_F(ReactiveTest, ABaseSettleGoalPinsTheBasePoseBeforeTheViaTimeAndGoesWithTheGoal) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  Goal g = settling_goal();
  GoalResult res;
  ASSERT_EQ(rr_.set_goal(2.0, g, &res), Status::kOk);
  EXPECT_TRUE(res.settled);
  EXPECT_EQ(tkmp_->via_count(), 4);  // start, anchor, goal, settle
  // The base is at the placed pose at both ends of [t_via - settle, t_via] and stays near it in between (the KMP
  // interpolates between the two pins).
  EXPECT_LE((at(g.t_via - g.base_settle).base_pose - g.base_pose).norm(), 1e-3);
  EXPECT_LE((at(g.t_via).base_pose - g.base_pose).norm(), 1e-3);
  double worst = 0.0;
  for (double t = g.t_via - g.base_settle; t <= g.t_via + 1e-9; t += 0.05) {
    worst = std::max(worst, (at(t).base_pose - g.base_pose).norm());
  }
  EXPECT_LE((at(g.t_via).ee_position - g.ee_position).norm(), 1e-3);
  // Without a settle the same goal lets the base swing with the demonstration inside that window.
  Goal plain = g;
  plain.base_settle = 0.0;
  ASSERT_EQ(rr_.set_goal(2.1, plain, &res), Status::kOk);
  EXPECT_FALSE(res.settled);
  EXPECT_EQ(tkmp_->via_count(), 3);  // the settle point went with the goal's replacement
  const double free_start = (at(g.t_via - g.base_settle).base_pose - g.base_pose).norm();
  std::printf("base settle: worst distance from the placed pose over the window %.3g (without a settle %.3g at its "
              "start)\n", worst, free_start);
  EXPECT_LT(worst, 0.3 * free_start);
  // Moving the goal moves its settle point; clearing the goal removes both.
  g.t_via = 9.0;
  ASSERT_EQ(rr_.set_goal(2.2, g, &res), Status::kOk);
  EXPECT_TRUE(res.settled);
  EXPECT_EQ(tkmp_->via_count(), 4);
  EXPECT_LE((at(g.t_via - g.base_settle).base_pose - g.base_pose).norm(), 1e-3);
  ASSERT_EQ(rr_.clear_goal(2.3, 0), Status::kOk);
  EXPECT_EQ(tkmp_->via_count(), 2);  // start, anchor
}

TEST_F(ReactiveTest, ABaseSettleIsSkippedInThePastOrWithoutRoomAndNeverCostsAGoalItsViaPoint) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  Goal g;
  g.t_via = 3.0;
  g.ee_position = time_truth(3.0).head<3>();
  g.base_settle = 1.5;
  GoalResult res;
  ASSERT_EQ(rr_.set_goal(2.0, g, &res), Status::kOk);  // the settle time 1.5 s is before now
  EXPECT_FALSE(res.settled);
  EXPECT_EQ(tkmp_->via_count(), 3);
  // Every goal slot taken, each asking for a settle point: the early goals get one, later goals take the room back,
  // and every goal keeps its via-point.
  int settled = 0;
  for (int id = 1; id < wbl::kReactiveGoalCapacity; ++id) {
    Goal h = g;
    h.id = id;
    h.t_via = 4.0 + id;
    h.ee_position = time_truth(h.t_via).head<3>();
    ASSERT_EQ(rr_.set_goal(2.0 + 0.1 * id, h, &res), Status::kOk) << id;
    settled += res.settled ? 1 : 0;
  }
  EXPECT_GE(settled, 2);
  EXPECT_EQ(tkmp_->via_count(), wbl::kTkmpViaCapacity);
  for (int id = 0; id < wbl::kReactiveGoalCapacity; ++id) EXPECT_TRUE(rr_.goal_active(id)) << id;
  const auto before = at(6.0);
  for (double bad : {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    Goal b = g;
    b.base_settle = bad;
    EXPECT_EQ(rr_.set_goal(2.9, b), Status::kInvalidArgument);
  }
  EXPECT_EQ(at(6.0).base_pose, before.base_pose);
}

TEST_F(ReactiveTest, SampleAfterTheEndHoldsThePositionWithZeroVelocity) {
  wbl::ReferenceSample s;
  QueryInfo info;
  ASSERT_EQ(rr_.sample(kT + 2.0, s, &info), Status::kOk);
  EXPECT_TRUE(info.clamped);
  EXPECT_EQ(s.ee_velocity, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.ee_position, at(kT).ee_position);
}

TEST_F(ReactiveTest, SetGoalAndSampleDoNotAllocate) {
  ASSERT_EQ(rr_.start(0.0, time_truth(0.0).head<3>(), time_truth(0.0).tail<3>()), Status::kOk);
  Goal g;
  g.t_via = 7.0;
  g.ee_position = Eigen::Vector3d(2.4, 0.6, 0.93);
  wbl::ReferenceSample s;
  wbl::test::AllocGuard guard;
  bool ok = true;
  for (int k = 0; k < 5; ++k) {
    g.ee_position.x() += 0.02;
    ok = ok && rr_.set_goal(1.0 + 0.5 * k, g) == Status::kOk;
    ok = ok && rr_.sample(1.0 + 0.5 * k + 0.001, s) == Status::kOk;
  }
  ok = ok && rr_.clear_goal(4.0, 0) == Status::kOk;
  guard.disarm();
  EXPECT_TRUE(ok);
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

}  // namespace
