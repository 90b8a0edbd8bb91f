// Level-2 targets (paper §2.3, eq. 6-7), in closed loop with a velocity-perfect kinematic plant: the EE is held
// at a fixed target while the base reference asks for a pose (turned 0.3-0.8 rad, or also moved) that the arm has to
// compensate. The paper's one-step targets (eq. 7 / dt) overshoot under the acceleration limits and the base and the
// arm keep trading places in the nullspace of the held EE; the brake-aware targets settle at eq. 6's minimiser. The
// rest point is checked against an independent oracle: a dense Gauss-Newton/KKT solve of eq. 6 with the EE pose as an
// equality constraint (numerical Jacobian of the forward kinematics, dynamic sizes).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "closed_loop.hpp"
#include "wbl/control/controller.hpp"
#include "wbl/control/rotation.hpp"

namespace {

using wbl::BaseVec;
using wbl::JointVec;
using wbl::Status;
using wbl::Vec3;
using wbl::control::ControllerConfig;
using wbl::control::Level2Target;

constexpr double kRunS = 20.0;    // [s] each standstill run
constexpr double kWindowS = 8.0;  // [s] start of the window in which the oscillation is measured (12 s)

// ---- oracle: eq. 6 on the manifold of the held EE pose ----------------------------------------------------------

// r(q) = [p(q) - p_target; log(R_d R(q)^T)]: zero when the EE pose is the held one.
Eigen::VectorXd ee_residual(const JointVec& q, const Vec3& target, const ControllerConfig& c) {
  const wbl::kinematics::Pose p = wbl::test::ee_pose(q, c);
  Eigen::VectorXd r(6);
  r.head<3>() = p.position - target;
  r.tail<3>() = wbl::control::rotation_log(c.ee_rotation * p.rotation.transpose());
  return r;
}

// Minimiser of sum_i w_i^2 (q_i - g_i)^2 subject to r(q) = 0, from q0 (the local one the controller should reach):
// Gauss-Newton steps on the equality-constrained least squares, dq = argmin ||W (q + dq - g)||^2 s.t. r + Jr dq = 0.
JointVec eq6_minimiser(const ControllerConfig& c, const JointVec& q0, const Vec3& target, const BaseVec& base_goal) {
  Eigen::VectorXd g(wbl::kDof), w2(wbl::kDof);
  g << base_goal, c.q_posture;
  for (int i = 0; i < wbl::kDof; ++i) {
    const double w = i < wbl::kBaseDof ? c.base_tracking_weight : c.posture_weight;
    w2[i] = w * w;
  }
  JointVec q = q0;
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd r = ee_residual(q, target, c);
    Eigen::MatrixXd jr(6, wbl::kDof);
    for (int j = 0; j < wbl::kDof; ++j) {
      constexpr double h = 1e-6;
      JointVec qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      jr.col(j) = (ee_residual(qp, target, c) - ee_residual(qm, target, c)) / (2 * h);
    }
    const Eigen::VectorXd d = q - g;
    const Eigen::MatrixXd winv_jt = w2.cwiseInverse().asDiagonal() * jr.transpose();
    const Eigen::VectorXd lambda = (jr * winv_jt).ldlt().solve(r - jr * d);
    const Eigen::VectorXd step = -d - winv_jt * lambda;
    q += step;
    if (step.norm() < 1e-13) break;
  }
  return q;
}

// ---- the closed-loop run ----------------------------------------------------------------------------------------

struct Standstill {
  std::vector<double> yaw;      // [rad] every tick
  double yaw_amplitude = 0.0;   // [rad] (max - min) / 2 over the window
  double yaw_mean = 0.0;        // [rad] over the window
  double period = 0.0;          // [s] from crossings of the window mean (0: fewer than 3 crossings)
  double ee_error_window = 0.0; // [m | rad] max |x_d - x_a| (position and orientation) over the window
  double iterations_mean = 0.0; // HQP iterations per tick over the run
  int iterations_max = 0;
  JointVec q_final = JointVec::Zero();
  Vec3 target = Vec3::Zero();
};

Standstill run_standstill(const ControllerConfig& cfg, const BaseVec& base_goal, const Vec3& ee_offset = Vec3::Zero()) {
  wbl::test::ClosedLoop loop(cfg);
  EXPECT_EQ(loop.configured, Status::kOk);
  EXPECT_EQ(loop.reset, Status::kOk);
  Standstill r;
  r.target = wbl::test::ee_pose(loop.plant.q, cfg).position + ee_offset;
  const wbl::ReferenceSample ref = wbl::test::static_reference(r.target, base_goal);
  const int n = static_cast<int>(std::lround(kRunS / cfg.dt));
  const int w0 = static_cast<int>(std::lround(kWindowS / cfg.dt));
  r.yaw.reserve(static_cast<std::size_t>(n));
  long iterations = 0;
  for (int k = 0; k < n; ++k) {
    EXPECT_EQ(loop.tick(ref), Status::kOk) << "tick " << k;
    r.yaw.push_back(loop.plant.q[2]);
    if (k >= w0) r.ee_error_window = std::max(r.ee_error_window, loop.out.task_error.cwiseAbs().maxCoeff());
    iterations += loop.out.hqp_iterations;
    r.iterations_max = std::max(r.iterations_max, loop.out.hqp_iterations);
  }
  r.iterations_mean = static_cast<double>(iterations) / n;
  r.q_final = loop.plant.q;
  const auto begin = r.yaw.begin() + w0;
  const auto [lo, hi] = std::minmax_element(begin, r.yaw.end());
  r.yaw_amplitude = 0.5 * (*hi - *lo);
  double sum = 0.0;
  for (auto it = begin; it != r.yaw.end(); ++it) sum += *it;
  r.yaw_mean = sum / static_cast<double>(r.yaw.end() - begin);
  // Period: crossings of the mean, with a hysteresis of a quarter of the amplitude.
  const double hysteresis = 0.25 * r.yaw_amplitude;
  int side = 0, crossings = 0, first = -1, last = -1;
  for (int k = w0; k < n; ++k) {
    const double d = r.yaw[static_cast<std::size_t>(k)] - r.yaw_mean;
    const int s = d > hysteresis ? 1 : (d < -hysteresis ? -1 : 0);
    if (s == 0 || s == side) continue;
    if (side != 0) {
      ++crossings;
      if (first < 0) first = k;
      last = k;
    }
    side = s;
  }
  if (crossings >= 3) r.period = 2.0 * (last - first) * cfg.dt / (crossings - 1);
  return r;
}

// The first time [s] after which |yaw - rest| stays within `band` to the end of the run.
double settling_time(const std::vector<double>& yaw, double rest, double band, double dt) {
  for (std::size_t k = yaw.size(); k-- > 0;) {
    if (std::fabs(yaw[k] - rest) > band) return static_cast<double>(k + 1) * dt;
  }
  return 0.0;
}

ControllerConfig config(Level2Target target, double base_weight) {
  ControllerConfig c;
  c.level2_target = target;
  c.base_tracking_weight = base_weight;
  return c;
}

struct Goal {
  BaseVec base;
  Vec3 ee_offset;
};
// The learned base pose turned 0.3-0.8 rad from the start (both ways), once also moved, and once with the EE target
// moved too before it is held.
const Goal kGoals[] = {{BaseVec(0.0, 0.0, 0.3), Vec3::Zero()},
                       {BaseVec(0.0, 0.0, 0.8), Vec3::Zero()},
                       {BaseVec(0.0, 0.0, -0.6), Vec3::Zero()},
                       {BaseVec(-0.15, 0.1, 0.7), Vec3::Zero()},
                       {BaseVec(0.2, 0.1, 0.5), Vec3(0.2, 0.1, 0.0)}};
const double kWeights[] = {1.0, 10.0};  // base : posture, the paper's 1:1 and the shipped scenarios' 10:1

TEST(Level2AtStandstill, Eq7OneStepTargetsKeepTheYawOscillatingWhileTheEeHolds) {
  // The paper's eq. 7: a limit cycle of 0.16-0.71 rad with a period of 1.2-2.7 s for every goal and both weightings,
  // 8 s after the start, never settling (the EE itself holds to about 1e-6 m, worse while the arm saturates).
  for (const Goal& g : kGoals) {
    for (double w : kWeights) {
      const Standstill r = run_standstill(config(Level2Target::kOneStep, w), g.base, g.ee_offset);
      std::printf("eq. 7, weight %2.0f:1, base goal (%5.2f %5.2f %5.2f): yaw %.3f +- %.3f rad, period %.2f s, max EE "
                  "error %.1e, HQP iterations mean %.3f max %d\n",
                  w, g.base[0], g.base[1], g.base[2], r.yaw_mean, r.yaw_amplitude, r.period, r.ee_error_window,
                  r.iterations_mean, r.iterations_max);
      EXPECT_GT(r.yaw_amplitude, 0.1);
      EXPECT_GT(r.period, 0.8);
      EXPECT_LT(r.period, 4.0);
    }
  }
}

TEST(Level2AtStandstill, BrakeAwareTargetsSettleAtTheEq6MinimiserAndHoldTheYawWithinTwoCentiradians) {
  // Default (brake-aware) targets, the same goals: the yaw settles at the minimiser of eq. 6 (the rest point eq. 7
  // oscillates around), within 0.02 rad of it after at most 4 s and without leaving that band again. With 1:1 that
  // rest point is a compromise 0.1-0.3 rad short of the learned yaw (eq. 6 trades base error against arm posture);
  // with 10:1 and a pure turn it is within 0.02 rad of the learned yaw itself. Level 1 keeps holding the EE, and the
  // HQP needs no more iterations than with eq. 7 (mean per run; largest count over all runs).
  int max_iterations = 0, max_iterations_eq7 = 0;
  for (const Goal& g : kGoals) {
    for (double w : kWeights) {
      const ControllerConfig cfg = config(Level2Target::kBrakeAware, w);
      const Standstill r = run_standstill(cfg, g.base, g.ee_offset);
      const Standstill eq7 = run_standstill(config(Level2Target::kOneStep, w), g.base, g.ee_offset);
      const JointVec rest = eq6_minimiser(cfg, wbl::test::start_configuration(), r.target, g.base);
      const double settle = settling_time(r.yaw, rest[2], 0.02, cfg.dt);
      const double off_rest = (r.q_final - rest).cwiseAbs().maxCoeff();
      std::printf("brake-aware, weight %2.0f:1, base goal (%5.2f %5.2f %5.2f): yaw %.4f +- %.1e rad (eq. 6 minimiser "
                  "%.4f, |q - q_eq6| %.1e), within 0.02 rad after %.2f s, |yaw - goal| %.3f, max EE error %.1e, HQP "
                  "iterations mean %.3f max %d (eq. 7: %.3f, %d)\n",
                  w, g.base[0], g.base[1], g.base[2], r.yaw_mean, r.yaw_amplitude, rest[2], off_rest, settle,
                  std::fabs(r.q_final[2] - g.base[2]), r.ee_error_window, r.iterations_mean, r.iterations_max,
                  eq7.iterations_mean, eq7.iterations_max);
      EXPECT_LT(r.yaw_amplitude, 1e-4);
      EXPECT_LT(settle, 4.0);
      EXPECT_LT(off_rest, 1e-6);
      const bool pure_turn = g.base.head<2>().isZero(0.0) && g.ee_offset.isZero(0.0);
      if (w >= 10.0 && pure_turn) {
        EXPECT_LT(std::fabs(r.q_final[2] - g.base[2]), 0.02);
      }
      EXPECT_LT(r.ee_error_window, 1e-6);
      EXPECT_LE(r.iterations_mean, eq7.iterations_mean + 1e-9);
      EXPECT_NEAR(eq7.yaw_mean, rest[2], 0.05);  // eq. 7 oscillates around the same rest point
      max_iterations = std::max(max_iterations, r.iterations_max);
      max_iterations_eq7 = std::max(max_iterations_eq7, eq7.iterations_max);
    }
  }
  std::printf("largest HQP iteration count over the runs: brake-aware %d, eq. 7 %d\n", max_iterations,
              max_iterations_eq7);
  EXPECT_LE(max_iterations, max_iterations_eq7);
}

// ---- away from standstill: the same EE motion, the base following a moving reference ------------------------------

TEST(Level2Target, EeTrackingIsTheSameWithEitherLevel2Target) {
  // Level 1 does not see level 2's targets: while the EE follows a reachable correction and the base reference ramps
  // in (move and turn), level 1 is met exactly every tick with either target and the EE error history is the same;
  // only the base/arm split differs.
  wbl::test::ClosedLoop brake(config(Level2Target::kBrakeAware, 1.0)), eq7(config(Level2Target::kOneStep, 1.0));
  const Vec3 target = wbl::test::ee_pose(brake.plant.q).position + Vec3(0.0005, 0.0003, -0.0002);
  double max_diff = 0.0, max_residual = 0.0, max_error = 0.0, max_base_diff = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const double s = std::min(k * brake.ctrl.config().dt / 3.0, 1.0);
    const double blend = 10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5);
    const wbl::ReferenceSample ref = wbl::test::static_reference(target, blend * BaseVec(0.1, 0.05, 0.3));
    ASSERT_EQ(brake.tick(ref), Status::kOk);
    ASSERT_EQ(eq7.tick(ref), Status::kOk);
    max_residual = std::max({max_residual, brake.out.level1_residual, eq7.out.level1_residual});
    max_diff = std::max(max_diff, (brake.out.task_error - eq7.out.task_error).cwiseAbs().maxCoeff());
    max_error = std::max(max_error, eq7.out.task_error.cwiseAbs().maxCoeff());
    max_base_diff = std::max(max_base_diff, (brake.plant.q.head<3>() - eq7.plant.q.head<3>()).cwiseAbs().maxCoeff());
  }
  std::printf("max level-1 residual %.1e, max |e| %.1e, max |e_brake - e_eq7| %.1e, max base difference %.3f\n",
              max_residual, max_error, max_diff, max_base_diff);
  EXPECT_LT(max_residual, 1e-20);
  EXPECT_LT(max_diff, 1e-3 * max_error);
  EXPECT_GT(max_base_diff, 1e-4);  // ... while the targets did make a difference
}

TEST(Level2Target, BrakeAwareTargetFollowsAMovingBaseReferenceWithoutLag) {
  // The base reference walks at 0.3 m/s in x and 0.2 m/s in y, the EE reference moves with it (so the arm posture
  // can stay: the level-2 rest point is on the reference): the feed-forward of the reference's rate keeps q_b* on
  // it, as eq. 7 does (whose e / dt holds the reference's step): the integrated q_b* is within one tick's motion
  // (0.36 mm) of this tick's reference, one tick ahead (brake-aware) or behind (eq. 7). A first-order target K e
  // alone would trail it by v / K (18 cm at K = 2 / s).
  for (const Level2Target t : {Level2Target::kBrakeAware, Level2Target::kOneStep}) {
    wbl::test::ClosedLoop loop(config(t, 1.0));
    const double dt = loop.ctrl.config().dt;
    const Vec3 p0 = wbl::test::ee_pose(loop.plant.q).position;
    double lag = 0.0;
    for (int k = 0; k < 5000; ++k) {
      const double tk = k * dt;
      // 1 s smooth start (velocity 0 -> v), then constant speed.
      const double ramp = tk < 1.0 ? tk * tk * tk * (1.0 - 0.5 * tk) : tk - 0.5;
      const double rate = tk < 1.0 ? 3 * tk * tk - 2 * tk * tk * tk : 1.0;
      const BaseVec base(0.3 * ramp, 0.2 * ramp, 0.0);
      wbl::ReferenceSample ref = wbl::test::static_reference(p0 + Vec3(0.3 * ramp, 0.2 * ramp, 0.0), base);
      ref.ee_velocity = Vec3(0.3 * rate, 0.2 * rate, 0.0);
      ASSERT_EQ(loop.tick(ref), Status::kOk);
      if (tk > 2.0) lag = std::max(lag, (base - loop.ctrl.q_star().head<3>()).cwiseAbs().maxCoeff());
    }
    std::printf("%s: max |q_b,d - q_b*| behind the moving reference after 2 s: %.1e (m, rad)\n",
                t == Level2Target::kOneStep ? "eq. 7" : "brake-aware", lag);
    EXPECT_LT(lag, 1e-3);
  }
}

}  // namespace
