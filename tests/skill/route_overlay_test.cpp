// The route window over the T-KMP reference (skill/route_overlay.hpp): where it applies, what it leaves alone,
// that it keeps the base clear of the table, meets the T-KMP at both ends and is continuous, and that its velocity
// is the derivative of its position.
#include <gtest/gtest.h>

#include <cmath>

#include "wbl/skill/route_overlay_slot.hpp"

namespace wbl::skill {
namespace {

world::BaseRoutePlanner planner() {
  world::BaseRoutePlanner p;
  EXPECT_EQ(p.configure(world::BaseRouteConfig{}), Status::kOk);
  return p;
}

// A stand-in T-KMP reference: the base stands still at `base`, the hand 0.7 m ahead of it, at rest.
ReferenceSample kmp_at(const BaseVec& base) {
  ReferenceSample r;
  r.base_pose = base;
  r.ee_position = Vec3(base.x() + 0.7 * std::cos(base.z()), base.y() + 0.7 * std::sin(base.z()), 1.0);
  r.ee_velocity.setZero();
  return r;
}

// Near side of the paper lab's table to its far side.
RouteWindow far_side_window() {
  RouteWindow w;
  w.tau_begin = 5.0;
  w.tau_end = 15.0;
  w.goal_base = BaseVec(4.65, 0.6, 3.14159);
  w.goal_hand_offset = Vec3(0.5, 0.0, 0.88);
  w.carry_height = 0.923;
  w.blend = 1.0;
  return w;
}

TEST(RouteOverlay, LeavesTheReferenceAloneOutsideItsWindowAndBeforeItOpens) {
  world::BaseRoutePlanner p = planner();
  RouteOverlay o;
  o.arm(far_side_window());
  EXPECT_TRUE(o.armed());
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0));
  ReferenceSample r = start;
  o.apply(10.0, r);  // armed, not open: unchanged
  EXPECT_EQ(r.base_pose, start.base_pose);
  EXPECT_FALSE(o.open(4.9, start, p, world::paper_lab()));  // before tau_begin
  ASSERT_TRUE(o.open(5.0, start, p, world::paper_lab()));
  for (double tau : {4.0, 5.0, 15.0, 20.0}) {
    r = start;
    o.apply(tau, r);
    EXPECT_EQ(r.base_pose, start.base_pose) << tau;
    EXPECT_EQ(r.ee_position, start.ee_position) << tau;
  }
}

TEST(RouteOverlay, TakesTheBaseAroundTheTableAndMeetsTheKmpAtBothEnds) {
  world::BaseRoutePlanner p = planner();
  const world::ObstacleMap map = world::paper_lab();
  RouteOverlay o;
  const RouteWindow w = far_side_window();
  o.arm(w);
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0)), goal = kmp_at(w.goal_base);
  ASSERT_TRUE(o.open(w.tau_begin, start, p, map));
  const world::Obstacle& table = map.boxes[0];
  ReferenceSample prev{};
  for (int k = 1; k < 10000; ++k) {
    const double tau = w.tau_begin + (w.tau_end - w.tau_begin) * k / 10000.0;
    // The stand-in T-KMP: the start pose in the first half, the goal pose in the second (it is pinned only at the
    // ends; in between the overlay decides).
    ReferenceSample r = tau < 10.0 ? start : goal;
    o.apply(tau, r);
    // Clear of the table by the pass radius (L-infinity, as the planner grows boxes) once fully on the route.
    const double dx = std::max({table.x_min - r.base_pose.x(), 0.0, r.base_pose.x() - table.x_max});
    const double dy = std::max({table.y_min - r.base_pose.y(), 0.0, r.base_pose.y() - table.y_max});
    if (tau > w.tau_begin + w.blend && tau < w.tau_end - w.blend) {
      EXPECT_GE(std::max(dx, dy), p.pass_radius() - 1e-9) << tau;
      EXPECT_GE(r.ee_position.z(), w.carry_height - 1e-12) << tau;
    }
    if (k > 1) {  // continuous: 1 ms of tau moves it by little
      EXPECT_LT((r.base_pose.head<2>() - prev.base_pose.head<2>()).norm(), 2e-3) << tau;
      EXPECT_LT((r.ee_position - prev.ee_position).norm(), 4e-3) << tau;
    }
    prev = r;
  }
  // At the ends the overlay hands over to the T-KMP without a step.
  ReferenceSample r = start;
  o.apply(w.tau_begin + 1e-6, r);
  EXPECT_LT((r.base_pose - start.base_pose).norm(), 1e-6);
  r = goal;
  o.apply(w.tau_end - 1e-6, r);
  EXPECT_LT((r.base_pose - goal.base_pose).norm(), 1e-6);
}

TEST(RouteOverlay, HoldsTheBaseAtTheGoalUntilTheViaTimeThenHandsBackWithoutAStep) {
  world::BaseRoutePlanner p = planner();
  RouteOverlay o;
  RouteWindow w = far_side_window();
  w.tau_hold = 16.5;  // the goal's via time, 1.5 s after the settle
  o.arm(w);
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0));
  ASSERT_TRUE(o.open(w.tau_begin, start, p, world::paper_lab()));
  // A T-KMP whose base swings away from the goal pose between the settle and the via time (the demonstrated base
  // motion around the goal): the overlay keeps the base on the goal pose, and the hand is the T-KMP's.
  const ReferenceSample swung = kmp_at(BaseVec(4.2, 0.1, 2.5));
  ReferenceSample prev{};
  for (int k = 0; k <= 4000; ++k) {
    const double tau = w.tau_end - 1.0 + k * 1e-3;  // from the last second of the route to 1.5 s after the hold
    ReferenceSample r = swung;
    o.apply(tau, r);
    if (tau >= w.tau_end - 1e-12 && tau <= w.tau_hold) {
      EXPECT_LT(std::fabs(r.base_pose.x() - w.goal_base.x()), 1e-12) << tau;
      EXPECT_LT(std::fabs(r.base_pose.y() - w.goal_base.y()), 1e-12) << tau;
      EXPECT_LT(std::fabs(std::remainder(r.base_pose.z() - w.goal_base.z(), 2.0 * 3.141592653589793)), 1e-12) << tau;
      EXPECT_EQ(r.ee_position, swung.ee_position) << tau;
    }
    if (tau >= w.tau_hold + w.blend) {
      EXPECT_EQ(r.base_pose, swung.base_pose) << tau;  // handed back
    }
    if (k > 0) {
      EXPECT_LT((r.base_pose - prev.base_pose).norm(), 5e-3) << tau;  // no step
    }
    prev = r;
  }
}

TEST(RouteOverlay, WithoutAHoldTheBaseHandsBackAtTheSettleTime) {
  world::BaseRoutePlanner p = planner();
  RouteOverlay o;
  const RouteWindow w = far_side_window();  // tau_hold 0: no hold
  o.arm(w);
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0));
  ASSERT_TRUE(o.open(w.tau_begin, start, p, world::paper_lab()));
  const ReferenceSample swung = kmp_at(BaseVec(4.2, 0.1, 2.5));
  for (double tau : {15.0, 15.5, 16.4}) {
    ReferenceSample r = swung;
    o.apply(tau, r);
    EXPECT_EQ(r.base_pose, swung.base_pose) << tau;
  }
}

TEST(RouteOverlay, ItsVelocityIsTheRateOfItsPosition) {
  world::BaseRoutePlanner p = planner();
  RouteOverlay o;
  const RouteWindow w = far_side_window();
  o.arm(w);
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0));
  ASSERT_TRUE(o.open(w.tau_begin, start, p, world::paper_lab()));
  for (double tau : {5.3, 6.5, 8.0, 10.0, 12.5, 14.6}) {
    const double h = 1e-5;
    ReferenceSample a = start, b = start, c = start;
    o.apply(tau - h, a);
    o.apply(tau, b);
    o.apply(tau + h, c);
    const Vec3 rate = (c.ee_position - a.ee_position) / (2.0 * h);
    EXPECT_LT((b.ee_velocity - rate).norm(), 2e-3) << tau;
  }
}

TEST(RouteOverlay, DropsAWindowWithoutARouteAndIgnoresABadOne) {
  world::BaseRoutePlanner p = planner();
  RouteOverlay o;
  RouteWindow bad = far_side_window();
  bad.tau_end = bad.tau_begin;
  o.arm(bad);
  EXPECT_FALSE(o.armed());
  bad = far_side_window();
  bad.goal_base.x() = std::nan("");
  o.arm(bad);
  EXPECT_FALSE(o.armed());
  // A start inside the table: no route, the window is dropped and the T-KMP stays.
  o.arm(far_side_window());
  EXPECT_FALSE(o.open(5.0, kmp_at(BaseVec(3.8, 0.5, 0.0)), p, world::paper_lab()));
  EXPECT_FALSE(o.armed());
  EXPECT_FALSE(o.active());
}

}  // namespace
}  // namespace wbl::skill

namespace wbl::skill {
namespace {

// The largest per-ms step of the overlaid reference over [from, to] of reference time.
double largest_step(const RouteOverlaySlot& slot, const ReferenceSample& kmp, double from, double to) {
  double worst = 0.0;
  ReferenceSample prev = kmp;
  slot.apply(from, prev);
  for (double tau = from + 1e-3; tau <= to; tau += 1e-3) {
    ReferenceSample r = kmp;
    slot.apply(tau, r);
    worst = std::max({worst, (r.base_pose.head<2>() - prev.base_pose.head<2>()).norm(),
                      (r.ee_position - prev.ee_position).norm()});
    prev = r;
  }
  return worst;
}

TEST(RouteOverlaySlot, AWindowReplacedOnTheWayFadesOutInsteadOfSteppingTheReference) {
  world::BaseRoutePlanner p = planner();
  const world::ObstacleMap map = world::paper_lab();
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0));
  RouteOverlaySlot slot;
  RouteWindow first = far_side_window();
  first.tau_hold = 16.5;
  slot.replace(first.tau_begin, &first, 1.0);
  ASSERT_TRUE(slot.open(first.tau_begin, start, p, map));
  // Half-way round the table the person moves the target: a new window from the update's anchor, to another goal.
  RouteWindow second = far_side_window();
  second.tau_begin = 10.0;
  second.tau_end = 18.0;
  second.goal_base = BaseVec(3.8, -0.9, 1.57);
  slot.replace(second.tau_begin, &second, 1.0);
  ASSERT_TRUE(slot.open(second.tau_begin, start, p, map));
  EXPECT_LT(largest_step(slot, start, 9.0, 19.0), 4e-3);
  // Without the fade the old window's offset would be a step at the anchor.
  RouteOverlay plain;
  plain.arm(second);
  ASSERT_TRUE(plain.open(second.tau_begin, start, p, map));
  ReferenceSample before = start, after = start;
  slot.apply(second.tau_begin - 1e-3, before);
  plain.apply(second.tau_begin + 1e-3, after);
  EXPECT_GT((before.base_pose.head<2>() - after.base_pose.head<2>()).norm(), 0.5);
  EXPECT_EQ(slot.dropped(), 0u);
}

TEST(RouteOverlaySlot, AWindowClearedOnTheWayFadesOutToTheTkmp) {
  world::BaseRoutePlanner p = planner();
  const ReferenceSample start = kmp_at(BaseVec(2.9, 0.4, 0.0));
  RouteOverlaySlot slot;
  const RouteWindow w = far_side_window();
  slot.replace(w.tau_begin, &w, 1.0);
  ASSERT_TRUE(slot.open(w.tau_begin, start, p, world::paper_lab()));
  slot.replace(10.0, nullptr, 1.0);  // the new goal needs no window
  EXPECT_FALSE(slot.armed());
  EXPECT_LT(largest_step(slot, start, 9.0, 12.0), 4e-3);
  ReferenceSample r = start;
  slot.apply(11.0, r);  // faded out: the T-KMP sample
  EXPECT_EQ(r.base_pose, start.base_pose);
  EXPECT_EQ(r.ee_position, start.ee_position);
}

}  // namespace
}  // namespace wbl::skill
