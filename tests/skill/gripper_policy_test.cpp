// The gripper policy: it closes on a pick target at the via time (or at the closest approach), never out of
// tolerance, opens at the closest approach to the place point, and lets go when the person takes the object.
#include <gtest/gtest.h>

#include "wbl/skill/gripper_policy.hpp"

namespace wbl::skill {
namespace {

TEST(Gripper, ClosesAtTheViaTimeWhenTheEeIsWithinToleranceNotBefore) {
  GripperPolicy g;
  g.reset(0.02, 0.03);
  const Vec3 target(1, 0, 1);
  g.set_object_goal(true, target, 10.0);
  // Approaching: 1.5 cm away and closing in, before the via time: no grasp yet.
  EXPECT_FALSE(g.tick(target + Vec3(0.015, 0, 0), 9.90).closed);
  EXPECT_FALSE(g.tick(target + Vec3(0.010, 0, 0), 9.95).closed);
  const GripperTick at = g.tick(target + Vec3(0.002, 0, 0), 10.0);
  EXPECT_TRUE(at.closed);
  EXPECT_TRUE(at.grasped_now);
  EXPECT_TRUE(g.holding());
}

TEST(Gripper, ClosesAtTheClosestApproachIfTheEePassesBeforeTheViaTime) {
  GripperPolicy g;
  g.reset(0.02, 0.03);
  const Vec3 target(1, 0, 1);
  g.set_object_goal(true, target, 10.0);
  EXPECT_FALSE(g.tick(target + Vec3(0.010, 0, 0), 9.0).closed);
  EXPECT_FALSE(g.tick(target + Vec3(0.005, 0, 0), 9.1).closed);
  EXPECT_TRUE(g.tick(target + Vec3(0.008, 0, 0), 9.2).grasped_now) << "moving away again: close now";
}

TEST(Gripper, ANoiseLevelRiseOfTheDistanceIsNotAClosestApproach) {
  GripperPolicy g;
  g.reset(0.02, 0.03);
  const Vec3 target(1, 0, 1);
  g.set_object_goal(true, target, 10.0);
  // A slow approach with +-0.4 mm of measurement noise (a quantised CAN link): the distance rises on some ticks,
  // but never 1 mm above its smallest value, so the gripper waits for the via time.
  for (int k = 0; k < 100; ++k) {
    const double d = 0.015 - 1e-4 * k + ((k % 2) ? 4e-4 : -4e-4);
    EXPECT_FALSE(g.tick(target + Vec3(d, 0, 0), 9.0 + 0.005 * k).closed) << "tick " << k;
  }
  EXPECT_TRUE(g.tick(target + Vec3(0.005, 0, 0), 10.0).grasped_now);
}

TEST(Gripper, NeverClosesOutOfToleranceOrOnAReachTarget) {
  GripperPolicy g;
  g.reset(0.02, 0.03);
  const Vec3 target(1, 0, 1);
  g.set_object_goal(true, target, 10.0);
  for (double t = 9.0; t < 12.0; t += 0.1) EXPECT_FALSE(g.tick(target + Vec3(0.03, 0, 0), t).closed);
  g.set_object_goal(false, target, 10.0);
  EXPECT_FALSE(g.tick(target, 10.0).closed) << "a reach target is not grasped";
}

TEST(Gripper, OpensAtTheClosestApproachOfTheHeldObjectToThePlacePoint) {
  GripperPolicy g;
  g.reset(0.02, 0.03);
  const Vec3 target(1, 0, 1), place(1.5, 0, 1);
  g.set_place_point(place);
  g.set_object_goal(true, target, 0.0);
  ASSERT_TRUE(g.tick(target + Vec3(0, 0, 0.01), 0.0).grasped_now);  // object 1 cm below the EE
  EXPECT_TRUE(g.tick(place + Vec3(-0.02, 0, 0.01), 1.0).closed);
  EXPECT_TRUE(g.tick(place + Vec3(-0.005, 0, 0.01), 1.1).closed);
  const GripperTick out = g.tick(place + Vec3(0.01, 0, 0.01), 1.2);
  EXPECT_TRUE(out.released_now);
  EXPECT_FALSE(out.closed);
  EXPECT_TRUE(g.placed());
}

TEST(Gripper, ANewObjectTargetWhileHoldingOpensTheGripper) {
  GripperPolicy g;
  g.reset(0.02, 0.03);
  g.set_object_goal(true, Vec3(1, 0, 1), 0.0);
  ASSERT_TRUE(g.tick(Vec3(1, 0, 1), 0.0).closed);
  g.set_object_goal(true, Vec3(2, 0, 1), 5.0);  // the person took it and put it elsewhere
  EXPECT_FALSE(g.holding());
  EXPECT_FALSE(g.tick(Vec3(1.5, 0, 1), 1.0).closed);
}

}  // namespace
}  // namespace wbl::skill
