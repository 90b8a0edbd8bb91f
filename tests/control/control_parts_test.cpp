// Building blocks of the controller: the SO(3) log for the orientation error, the merged per-joint box and the
// level-2 velocity target.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "wbl/control/joint_box.hpp"
#include "wbl/control/level2_target.hpp"
#include "wbl/control/rotation.hpp"

namespace {

using wbl::Mat3;
using wbl::Vec3;
using wbl::control::JointBoxInput;
using wbl::control::joint_box;
using wbl::control::rotation_log;

constexpr std::uint64_t kPartsSeed = 0x5EED'C7A1'0300ULL;

TEST(RotationLog, InvertsAngleAxisOverTheWholeRangeIncludingNearPi) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kPartsSeed));
  std::mt19937_64 rng(kPartsSeed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double max_err = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3 axis = Vec3(n(rng), n(rng), n(rng)).normalized();
    // Angles spread over [0, pi], with extra mass at both ends.
    double angle = M_PI * u(rng);
    if (k % 4 == 1) angle = 1e-9 * u(rng);
    if (k % 4 == 2) angle = M_PI - 1e-7 * u(rng);
    const Mat3 r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
    const Vec3 w = rotation_log(r);
    const Mat3 back = Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? Vec3(w.normalized()) : Vec3::UnitX()).toRotationMatrix();
    max_err = std::max(max_err, (back - r).cwiseAbs().maxCoeff());
    if (angle < M_PI - 1e-3) {
      EXPECT_LT((w - angle * axis).norm(), 1e-9) << "angle " << angle;
    }
  }
  std::printf("max |exp(log R) - R| = %.2e\n", max_err);
  EXPECT_LT(max_err, 1e-9);
  EXPECT_EQ(rotation_log(Mat3::Identity()), Vec3::Zero());
}

TEST(WrapAngle, MapsIntoMinusPiPi) {
  EXPECT_NEAR(wbl::control::wrap_angle(3 * M_PI / 2), -M_PI / 2, 1e-15);
  EXPECT_NEAR(wbl::control::wrap_angle(-7.0), -7.0 + 2 * M_PI, 1e-15);
  EXPECT_NEAR(wbl::control::wrap_angle(0.3), 0.3, 0.0);
  EXPECT_NEAR(wbl::control::wrap_angle(1e6), std::remainder(1e6, 2 * M_PI), 0.0);
}

JointBoxInput arm_joint(double dq_prev, double q_star) {
  JointBoxInput in{};
  in.dq_prev = dq_prev;
  in.dq_min = -2.0;
  in.dq_max = 2.0;
  in.ddq_min = -10.0;
  in.ddq_max = 10.0;
  in.has_position = true;
  in.q_star = q_star;
  in.q_min = -1.0;
  in.q_max = 1.0;
  in.brake_aware = false;
  return in;
}

TEST(JointBox, IntersectsAccelerationVelocityAndOneStepPosition) {
  const auto b = joint_box(arm_joint(1.995, 0.0), 1e-3);  // acc box [1.985, 2.005], vel cap 2
  EXPECT_NEAR(b.lo, 1.985, 1e-12);
  EXPECT_NEAR(b.hi, 2.0, 1e-12);
  EXPECT_FALSE(b.conflict);
  const auto p = joint_box(arm_joint(0.0, 0.9995), 1e-3);  // one-step position: dq <= 0.5
  EXPECT_NEAR(p.hi, 0.01, 1e-12);                          // ... but acceleration caps it at 0.01 first
  const auto q = joint_box(arm_joint(0.4, 0.9997), 1e-3);  // one-step position: dq <= 0.3
  EXPECT_NEAR(q.hi, 0.39, 1e-12);                          // acc box [0.39, 0.41] lies above 0.3: conflict
  EXPECT_NEAR(q.lo, 0.39, 1e-12);                          // nearest feasible = fastest braking
  EXPECT_TRUE(q.conflict);
}

TEST(JointBox, VelocityConflictKeepsTheAccelerationLimit) {
  auto in = arm_joint(3.0, 0.0);  // moving faster than the velocity limit (e.g. after a limit change)
  const auto b = joint_box(in, 1e-3);
  EXPECT_TRUE(b.conflict);
  EXPECT_NEAR(b.lo, 2.99, 1e-12);  // decelerate at the limit, not jump to 2.0
  EXPECT_NEAR(b.hi, 2.99, 1e-12);
}

TEST(JointBox, BrakeAwareBoundStopsAtTheLimitUnderMaximumDeceleration) {
  // Drive a joint toward its upper limit as fast as the box allows, then brake: it never passes the limit and the
  // box never empties (recursive feasibility).
  double q = 0.0, dq = 0.0;
  constexpr double dt = 1e-3;
  int conflicts = 0;
  double q_max_seen = -1.0;
  for (int k = 0; k < 5000; ++k) {
    auto in = arm_joint(dq, q);
    in.brake_aware = true;
    const auto b = joint_box(in, dt);
    conflicts += b.conflict ? 1 : 0;
    dq = b.hi;  // greedy: always the fastest admissible speed toward the limit
    q += dq * dt;
    q_max_seen = std::max(q_max_seen, q);
  }
  std::printf("brake-aware: max q %.15f (limit 1), final dq %.2e, conflicts %d\n", q_max_seen, dq, conflicts);
  EXPECT_LE(q_max_seen, 1.0 + 1e-12);
  EXPECT_GT(q_max_seen, 1.0 - 1e-3);  // and it does get there
  EXPECT_EQ(conflicts, 0);
}

TEST(JointBox, BaseJointHasNoPositionBound) {
  JointBoxInput in{};
  in.dq_prev = 0.5;
  in.dq_min = -1.0;
  in.dq_max = 1.0;
  in.ddq_min = -3.0;
  in.ddq_max = 3.0;
  const auto b = joint_box(in, 1e-3);
  EXPECT_NEAR(b.lo, 0.497, 1e-12);
  EXPECT_NEAR(b.hi, 0.503, 1e-12);
}

// ---- level-2 target ----------------------------------------------------------------------------------------------

TEST(Level2Rate, IsTheLinearTargetNearTheGoalAndNeverFasterThanTheBrakingCurve) {
  std::mt19937_64 rng(kPartsSeed + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double dt = 1e-3;
  int linear = 0, braking = 0;
  for (int k = 0; k < 20000; ++k) {
    const double e = (u(rng) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, -7.0 + 8.0 * u(rng));  // 1e-7 .. 10
    const double gain = std::pow(10.0, -1.0 + 4.0 * u(rng));   // 0.1 .. 1000 / s
    const double decel = std::pow(10.0, -1.0 + 3.0 * u(rng));  // 0.1 .. 100
    const double v = wbl::control::brake_aware_rate(e, gain, decel, dt);
    const double speed = std::fabs(v);
    ASSERT_EQ(std::signbit(v), std::signbit(e));
    ASSERT_LE(speed, gain * std::fabs(e) * (1 + 1e-15));
    // One step at v, then a stop at `decel` ends at the goal or before it.
    ASSERT_LE(speed * dt + speed * speed / (2 * decel), std::fabs(e) * (1 + 1e-12));
    // ... and it is one of the two, whichever is smaller.
    const bool is_linear = std::fabs(speed - gain * std::fabs(e)) <= 1e-12 * speed;
    linear += is_linear ? 1 : 0;
    braking += is_linear ? 0 : 1;
  }
  std::printf("linear %d, on the braking curve %d\n", linear, braking);
  EXPECT_GT(linear, 1000);
  EXPECT_GT(braking, 1000);
  EXPECT_EQ(wbl::control::brake_aware_rate(0.0, 2.0, 3.0, dt), 0.0);
  // With gain 1/dt and an error far below decel dt^2 (3e-6 here) it is about eq. 7's e / dt.
  EXPECT_NEAR(wbl::control::brake_aware_rate(1e-9, 1.0 / dt, 3.0, dt), 1e-9 / dt, 1e-3 * 1e-9 / dt);
}

// One coordinate under the acceleration box, commanded toward a goal 1 rad away from rest. Returns the overshoot
// past the goal and the error left after 20 s.
struct Approach {
  double overshoot;
  double final_error;
};
Approach approach(bool brake_aware, double gain) {
  constexpr double dt = 1e-3, a = 3.0, goal = 1.0;
  double q = 0.0, dq = 0.0, q_max = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double e = goal - q;
    const double target = brake_aware ? wbl::control::brake_aware_rate(e, gain, a, dt) : e / dt;
    dq = std::clamp(target, dq - a * dt, dq + a * dt);  // the acceleration box
    q += dq * dt;
    q_max = std::max(q_max, q);
  }
  return {q_max - goal, std::fabs(q - goal)};
}

TEST(Level2Rate, ReachesItsGoalUnderTheAccelerationLimitWithoutOvershootWhereEq7Overshoots) {
  // The one-step target (e / dt) arrives at speed, overshoots by about the braking distance and, even for this single
  // coordinate, is still swinging 20 s later; the brake-aware target stops at the goal.
  const Approach one_step = approach(false, 0.0);
  const Approach fast = approach(true, 1000.0);  // min(e / dt, braking curve)
  const Approach slow = approach(true, 2.0);
  std::printf("1 rad move at 3 rad/s^2: overshoot / error after 20 s: e / dt %.3f / %.3f rad, brake-aware K = 1/dt "
              "%.1e / %.1e, K = 2 %.1e / %.1e\n",
              one_step.overshoot, one_step.final_error, fast.overshoot, fast.final_error, slow.overshoot,
              slow.final_error);
  EXPECT_GT(one_step.overshoot, 0.1);
  EXPECT_GT(one_step.final_error, 0.01);
  EXPECT_LE(fast.overshoot, 1e-12);
  EXPECT_LE(slow.overshoot, 1e-12);
  EXPECT_LT(fast.final_error, 1e-9);
  EXPECT_LT(slow.final_error, 1e-9);
}

}  // namespace
