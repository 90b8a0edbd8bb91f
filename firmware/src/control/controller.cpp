#include "wbl/control/controller.hpp"

#include <cmath>

#include "wbl/control/base_obstacle_box.hpp"
#include "wbl/control/joint_box.hpp"
#include "wbl/control/level2_target.hpp"
#include "wbl/control/rotation.hpp"
#include "wbl/eigen_guard.hpp"
#include "wbl/kinematics/mobile_base.hpp"
#include "wbl/kinematics/panda.hpp"

namespace wbl::control {
namespace {

namespace panda = kinematics::panda;
namespace mobile_base = kinematics::mobile_base;

template <typename Derived>
bool finite_positive(const Eigen::MatrixBase<Derived>& v) noexcept {
  return v.allFinite() && (v.array() > 0.0).all();
}

bool finite_positive(double v) noexcept { return std::isfinite(v) && v > 0.0; }

bool base_state_finite(const hal::BaseState& b) noexcept {
  return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.yaw) && std::isfinite(b.vx) &&
         std::isfinite(b.vy) && std::isfinite(b.wz);
}

bool arm_state_finite(const hal::ArmState& a) noexcept {
  for (std::size_t i = 0; i < a.q.size(); ++i) {
    if (!std::isfinite(a.q[i]) || !std::isfinite(a.dq[i])) return false;
  }
  return true;
}

bool reference_finite(const ReferenceSample& r) noexcept {
  return std::isfinite(r.t) && r.ee_position.allFinite() && r.ee_velocity.allFinite() && r.base_pose.allFinite();
}

/// The sample's desired EE position (x, y, z) and desired base position (x, y) inside the box (workspace.hpp).
bool reference_in_workspace(const ReferenceSample& r, const Workspace& w) noexcept {
  return contains_ee(w, r.ee_position) && contains_xy(w, r.base_pose.coeff(0), r.base_pose.coeff(1));
}

ArmVec arm_vec(const hal::ArmArray& a) noexcept { return Eigen::Map<const ArmVec>(a.data()); }

void write_arm_array(const ArmVec& v, hal::ArmArray& a) noexcept {
  for (int i = 0; i < kArmDof; ++i) a[static_cast<std::size_t>(i)] = v.coeff(i);
}

}  // namespace

// ---- Config defaults ---------------------------------------------------------------------------------------------

JointLimits JointLimits::panda_on_mobile_base() noexcept {
  JointLimits l;
  // 1/sqrt(2) per world axis keeps the body-frame linear speed/acceleration within the base's 1.5 m/s and 3 m/s^2 at
  // any heading (and each body-axis component too).
  constexpr double kAxisScale = 0.70710678118654752440;
  for (int i = 0; i < kBaseDof; ++i) {
    const double s = (i < 2) ? kAxisScale : 1.0;
    l.dq_max[i] = s * mobile_base::kVelMax[static_cast<std::size_t>(i)];
    l.ddq_max[i] = s * mobile_base::kAccMax[static_cast<std::size_t>(i)];
  }
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    l.q_min[i] = panda::kQMin[k];
    l.q_max[i] = panda::kQMax[k];
    l.dq_max[kBaseDof + i] = panda::kDqMax[k];
    l.ddq_max[kBaseDof + i] = panda::kDdqMax[k];
  }
  l.dq_min = -l.dq_max;
  l.ddq_min = -l.ddq_max;
  return l;
}

Mat3 ControllerConfig::default_ee_rotation() noexcept {
  kinematics::Pose tcp;
  kinematics::arm_pose(ready_posture(), kinematics::Tip::kHandTcp, tcp);
  return tcp.rotation;  // base yaw 0: R's axes are W's
}

ArmVec ControllerConfig::ready_posture() noexcept { return Eigen::Map<const ArmVec>(panda::kQReady.data()); }

ArmVec ControllerConfig::panda_tau_max() noexcept { return Eigen::Map<const ArmVec>(panda::kTauMax.data()); }

// ---- configure / reset ---------------------------------------------------------------------------------------------

Status Controller::configure(const ControllerConfig& c) noexcept {
  if (!(std::isfinite(c.dt) && c.dt > 0.0 && c.dt <= 0.1)) return Status::kInvalidConfig;
  if (!ok(kinematics::validate(c.mount))) return Status::kInvalidConfig;
  if (c.ee_tip != kinematics::Tip::kFlange && c.ee_tip != kinematics::Tip::kHandTcp) return Status::kInvalidConfig;
  if (!finite_positive(c.clik_kp) || !finite_positive(c.clik_kv)) return Status::kInvalidConfig;
  if (!(std::isfinite(c.ee_velocity_filter_tau) && c.ee_velocity_filter_tau >= 0.0)) return Status::kInvalidConfig;
  if (!(std::isfinite(c.clik_velocity_feedforward) && c.clik_velocity_feedforward >= 0.0)) return Status::kInvalidConfig;
  if (!c.ee_rotation.allFinite() ||
      (c.ee_rotation.transpose() * c.ee_rotation - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      c.ee_rotation.determinant() <= 0.0) {
    return Status::kInvalidConfig;
  }
  const JointLimits& l = c.limits;
  if (!l.q_min.allFinite() || !l.q_max.allFinite() || !l.dq_min.allFinite() || !l.dq_max.allFinite() ||
      !l.ddq_min.allFinite() || !l.ddq_max.allFinite()) {
    return Status::kInvalidConfig;
  }
  // min <= max everywhere; zero velocity must be admissible (a stop must be commandable) and the accelerations must
  // allow both speeding up and braking.
  if ((l.q_min.array() > l.q_max.array()).any()) return Status::kInvalidConfig;
  if ((l.dq_min.array() > 0.0).any() || (l.dq_max.array() < 0.0).any() ||
      (l.dq_min.array() >= l.dq_max.array()).any()) {
    return Status::kInvalidConfig;
  }
  if ((l.ddq_min.array() >= 0.0).any() || (l.ddq_max.array() <= 0.0).any()) return Status::kInvalidConfig;
  if (!(std::isfinite(c.limit_margin) && c.limit_margin >= 0.0 && c.limit_margin < 0.5)) return Status::kInvalidConfig;
  if (!c.q_posture.allFinite() || (c.q_posture.array() < l.q_min.array()).any() ||
      (c.q_posture.array() > l.q_max.array()).any()) {
    return Status::kInvalidConfig;
  }
  if (!finite_positive(c.impedance_kp) || !finite_positive(c.impedance_kd) || !finite_positive(c.tau_max)) {
    return Status::kInvalidConfig;
  }
  if (!ok(dynamics::validate(c.gravity))) return Status::kInvalidConfig;
  if (!finite_positive(c.base_tracking_weight) || !finite_positive(c.posture_weight)) return Status::kInvalidConfig;
  if (c.level2_target != Level2Target::kBrakeAware && c.level2_target != Level2Target::kOneStep) {
    return Status::kInvalidConfig;
  }
  if (!(finite_positive(c.level2_gain) && c.level2_gain * c.dt <= 1.0)) return Status::kInvalidConfig;
  if (!ok(validate(c.workspace))) return Status::kInvalidConfig;
  if (!ok(world::validate(c.obstacles))) return Status::kInvalidConfig;
  CollisionRowsConfig collision = c.collision;
  collision.mount = c.mount;
  collision.arm_points = false;  // only base rows become HQP limits (base_obstacle_box.hpp): build no others
  if (!ok(validate(collision))) return Status::kInvalidConfig;
  if (!finite_positive(c.resync_arm) || !finite_positive(c.resync_base_pos) || !finite_positive(c.resync_base_yaw)) {
    return Status::kInvalidConfig;
  }
  // Last: the solver keeps its previous settings on failure, and everything else has passed.
  if (!ok(solver_.configure(c.hqp))) return Status::kInvalidConfig;

  config_ = c;
  (void)collision_.configure(collision);  // validated above
  // The box's velocity and acceleration limits with the margin, once here rather than every tick.
  const double keep = 1.0 - c.limit_margin;
  box_limits_ = c.limits;
  box_limits_.dq_min *= keep;
  box_limits_.dq_max *= keep;
  box_limits_.ddq_min *= keep;
  box_limits_.ddq_max *= keep;
  filter_alpha_ = (c.ee_velocity_filter_tau > 0.0) ? 1.0 - std::exp(-c.dt / c.ee_velocity_filter_tau) : 1.0;
  configured_ = true;
  initialized_ = false;
  return Status::kOk;
}

Status Controller::reset(const hal::BaseState& base, const hal::ArmState& arm) noexcept {
  if (!configured_) return Status::kNotInitialized;
  if (base.valid == 0 || arm.valid == 0 || !base_state_finite(base) || !arm_state_finite(arm)) {
    return Status::kInvalidArgument;
  }
  resynchronize(base, arm);
  dq_star_.setZero();
  filter_primed_ = false;
  base_reference_primed_ = false;
  solver_.reset_warm_start();
  last_good_arm_q_ = arm_vec(arm.q);
  have_good_arm_q_ = true;
  initialized_ = true;
  resync_pending_ = false;
  return Status::kOk;
}

void Controller::resynchronize(const hal::BaseState& base, const hal::ArmState& arm) noexcept {
  q_star_ << base.x, base.y, base.yaw, arm_vec(arm.q);
  // Keep q_a* inside the position limits so the one-step position box stays satisfiable.
  q_star_.tail<kArmDof>() = q_star_.tail<kArmDof>().cwiseMax(config_.limits.q_min).cwiseMin(config_.limits.q_max);
}

// ---- safe command -----------------------------------------------------------------------------------------------

void Controller::write_safe_command(const ControllerInput& in, bool arm_q_usable, ControllerOutput& out) noexcept {
  // Hold position: the measured one if usable, else the last good measurement, else q* (if any), else zeros with
  // gravity off (the arm side's own hold then applies: ArmCommand::hold = 1 overrides q/dq/tau).
  ArmVec hold = ArmVec::Zero();
  bool have_hold = false;
  if (arm_q_usable) {
    hold = arm_vec(in.arm.q);
    have_hold = true;
  } else if (have_good_arm_q_) {
    hold = last_good_arm_q_;
    have_hold = true;
  } else if (initialized_) {
    hold = q_star_.tail<kArmDof>();
    have_hold = true;
  }
  out.gravity.setZero();
  if (have_hold) dynamics::gravity_torque(config_.gravity, hold, out.gravity);
  const ArmVec tau = out.gravity.cwiseMax(-config_.tau_max).cwiseMin(config_.tau_max);

  out.mode = Mode::kSafeStop;
  out.dq.setZero();
  out.q = q_star_;
  out.q.tail<kArmDof>() = hold;
  out.arm.timestamp = in.now;
  write_arm_array(hold, out.arm.q);
  out.arm.dq.fill(0.0);
  write_arm_array(tau, out.arm.tau);
  out.arm.hold = 1;
  out.base.timestamp = in.now;
  out.base.vx = 0.0;
  out.base.vy = 0.0;
  out.base.wz = 0.0;
  out.base.stop = 1;
  out.level1_target.setZero();
  out.level1_residual = 0.0;
  out.task_error.setZero();
  out.ee_position.setZero();

  // Restart from the measured state, at rest, once the input is good again.
  if (initialized_) resync_pending_ = true;
  dq_star_.setZero();
}

// ---- step -------------------------------------------------------------------------------------------------------

Status Controller::step(const ControllerInput& in, ControllerOutput& out) noexcept {
  out.status = step_impl(in, out);
  return out.status;
}

Status Controller::step_impl(const ControllerInput& in, ControllerOutput& out) noexcept {
  const std::uint32_t asserts_before = eigen_assert_count();
  out.faults = ControllerFaults{};
  out.hqp_outcome = hqp::Outcome::kInvalidInput;
  out.hqp_flags = hqp::Flags{};
  out.hqp_iterations = 0;

  const bool arm_finite = arm_state_finite(in.arm);
  const bool base_finite = base_state_finite(in.base);
  ControllerFaults& f = out.faults;
  f.not_ready = !ready();
  f.state_invalid = in.base.valid == 0 || in.arm.valid == 0;
  f.state_non_finite = !arm_finite || !base_finite;
  f.reference_non_finite = !reference_finite(in.reference);
  // A finite sample outside the box (a NaN one is reference_non_finite alone). config_ holds the default box
  // before configure().
  f.reference_outside_workspace = !f.reference_non_finite && !reference_in_workspace(in.reference, config_.workspace);
  const bool arm_q_usable = in.arm.valid != 0 && arm_finite;
  if (arm_q_usable) {
    last_good_arm_q_ = arm_vec(in.arm.q);
    have_good_arm_q_ = true;
  }
  if (f.safe_stop()) {
    write_safe_command(in, arm_q_usable, out);
    f.eigen_assert = eigen_assert_count() != asserts_before;
    return f.not_ready ? Status::kNotInitialized : Status::kInvalidArgument;
  }

  const ControllerConfig& c = config_;
  const double dt = c.dt;
  const ArmVec q_arm = arm_vec(in.arm.q);
  const ArmVec dq_arm = arm_vec(in.arm.dq);

  // Measured state: q, dq (base twist -> world-frame rates).
  JointVec q_meas;
  q_meas << in.base.x, in.base.y, in.base.yaw, q_arm;
  JointVec dq_meas;
  dq_meas << kinematics::base_rates_from_twist(in.base.yaw, BaseVec(in.base.vx, in.base.vy, in.base.wz)), dq_arm;

  // q* consistency with the measured state.
  if (resync_pending_) {
    resynchronize(in.base, in.arm);
    dq_star_.setZero();
    filter_primed_ = false;
    base_reference_primed_ = false;
    solver_.reset_warm_start();
    resync_pending_ = false;
    f.resynchronized = true;
  } else {
    const double arm_div = (q_star_.tail<kArmDof>() - q_arm).cwiseAbs().maxCoeff();
    const double pos_div = std::hypot(q_star_.coeff(0) - in.base.x, q_star_.coeff(1) - in.base.y);
    const double yaw_div = std::fabs(wrap_angle(q_star_.coeff(2) - in.base.yaw));
    if (arm_div > c.resync_arm || pos_div > c.resync_base_pos || yaw_div > c.resync_base_yaw) {
      // The robot is not where q* says (pushed, blocked, odometry jump): restart q* and dq* from what it actually
      // does, so the acceleration box is relative to the real motion (a blocked base is not "still at full speed").
      resynchronize(in.base, in.arm);
      dq_star_ = dq_meas.cwiseMax(c.limits.dq_min).cwiseMin(c.limits.dq_max);
      f.resynchronized = true;
    }
  }

  kinematics::Pose ee;
  WholeBodyJacobian jac;
  kinematics::ArmFrames frames;  // reused for the gravity torques at the same measured q_a
  kinematics::pose_jacobian(c.mount, q_meas, c.ee_tip, ee, jac, frames);

  // Level 1 (eq. 5 plus an optional feed-forward): v1 = ff xd_d + Kv (xd_d - xd_a) + Kp (x_d - x_a), 6-D.
  TaskVec ee_velocity;
  ee_velocity.noalias() = jac * dq_meas;
  if (!filter_primed_) {
    ee_velocity_filtered_ = ee_velocity;
    filter_primed_ = true;
  } else {
    ee_velocity_filtered_ += filter_alpha_ * (ee_velocity - ee_velocity_filtered_);
  }
  TaskVec error;
  error.head<3>() = in.reference.ee_position - ee.position;
  error.tail<3>() = rotation_log(c.ee_rotation * ee.rotation.transpose());
  TaskVec xd_d;
  xd_d << in.reference.ee_velocity, Vec3::Zero();
  TaskVec v1 = c.clik_velocity_feedforward * xd_d + c.clik_kv.cwiseProduct(xd_d - ee_velocity_filtered_) +
               c.clik_kp.cwiseProduct(error);

  auto& l1 = problem_.level<0>();
  l1.a = jac;
  l1.b = v1;

  // Level 2: H_b (base) + H_a (arm posture) toward their goals, eq. 7 divided by dt (same minimiser, better scaled)
  // or the brake-aware target (level2_target.hpp).
  auto& l2 = problem_.level<1>();
  l2.a.setZero();
  l2.b.setZero();
  const JointLimits& bl = box_limits_;
  const bool one_step = c.level2_target == Level2Target::kOneStep;
  // Weighted velocity target (row i of b) of coordinate i for the row weight w, the error e (goal - q*) and the
  // goal's own rate.
  auto level2_row = [&](int i, double w, double e, double goal_rate) noexcept {
    if (one_step) return w * e / dt;
    const double decel = (e > 0.0) ? -bl.ddq_min.coeff(i) : bl.ddq_max.coeff(i);  // braking toward the goal
    return w * (goal_rate + brake_aware_rate(e, c.level2_gain, decel, dt));
  };
  // The base reference's rate (finite difference over one tick, within the velocity limits): with it the base
  // follows a moving reference without the lag v / K of a pure first-order approach. Eq. 7 has it implicitly
  // (its e / dt contains the reference's step). 0 on the first tick after reset() or a safe stop.
  BaseVec base_goal_rate = BaseVec::Zero();
  if (base_reference_primed_) {
    base_goal_rate = in.reference.base_pose - last_base_reference_;
    base_goal_rate.coeffRef(2) = wrap_angle(base_goal_rate.coeff(2));
    base_goal_rate = (base_goal_rate / dt).cwiseMax(bl.dq_min.head<kBaseDof>()).cwiseMin(bl.dq_max.head<kBaseDof>());
  }
  last_base_reference_ = in.reference.base_pose;
  base_reference_primed_ = true;
  if (c.base_tracking) {
    const double w = c.base_tracking_weight;
    for (int i = 0; i < kBaseDof; ++i) {
      double e = in.reference.base_pose.coeff(i) - q_star_.coeff(i);
      if (i == 2) e = wrap_angle(e);
      l2.a.coeffRef(i, i) = w;
      l2.b.coeffRef(i) = level2_row(i, w, e, base_goal_rate.coeff(i));
    }
  }
  for (int i = 0; i < kArmDof; ++i) {
    const double w = c.posture_weight;
    const int j = kBaseDof + i;
    l2.a.coeffRef(j, j) = w;
    l2.b.coeffRef(j) = level2_row(j, w, c.q_posture.coeff(i) - q_star_.coeff(j), 0.0);
  }

  // Box: acceleration > velocity > position (arm), per joint; velocity and acceleration with the limit margin.
  for (int i = 0; i < kDof; ++i) {
    JointBoxInput bi{};
    bi.dq_prev = dq_star_.coeff(i);
    bi.dq_min = bl.dq_min.coeff(i);
    bi.dq_max = bl.dq_max.coeff(i);
    bi.ddq_min = bl.ddq_min.coeff(i);
    bi.ddq_max = bl.ddq_max.coeff(i);
    if (i >= kBaseDof) {
      bi.has_position = true;
      bi.q_star = q_star_.coeff(i);
      bi.q_min = bl.q_min.coeff(i - kBaseDof);
      bi.q_max = bl.q_max.coeff(i - kBaseDof);
      bi.brake_aware = c.brake_aware_position_limits;
    }
    const JointBox box = joint_box(bi, dt);
    problem_.lo.coeffRef(i) = box.lo;
    problem_.hi.coeffRef(i) = box.hi;
    f.limits_conflict = f.limits_conflict || box.conflict;
  }
  // Obstacle dampers of the base footprint, from the measured base pose (the real footprint, not q*).
  out.base_obstacle_rows = 0;
  if (c.obstacles.count > 0) {
    const BaseVec base_pose(in.base.x, in.base.y, in.base.yaw);
    if (ok(collision_.build(base_pose, frames, c.obstacles, collision_rows_))) {
      BaseVec lo = problem_.lo.head<kBaseDof>(), hi = problem_.hi.head<kBaseDof>();
      const BaseObstacleBoxResult br = tighten_base_box(collision_rows_, lo, hi);
      problem_.lo.head<kBaseDof>() = lo;
      problem_.hi.head<kBaseDof>() = hi;
      out.base_obstacle_rows = br.rows_applied;
      f.obstacle_braking_short = br.short_of_braking;
    }
  }
  problem_.x_tie.setZero();  // remaining freedom (if any): smallest velocity

  const Status solve_status = solver_.solve(problem_, result_);
  out.hqp_outcome = result_.outcome;
  out.hqp_flags = result_.flags;
  out.hqp_iterations = result_.iterations;
  if (!ok(solve_status) || !result_.x.allFinite()) {
    f.hqp_failed = true;
    write_safe_command(in, true, out);
    f.eigen_assert = eigen_assert_count() != asserts_before;
    return ok(solve_status) ? Status::kInvalidArgument : solve_status;
  }
  f.hqp_iteration_limit = result_.flags.iteration_limit;
  f.limits_conflict = f.limits_conflict || result_.flags.box_repaired;

  // Integrate q* (the paper's integrated HQP state).
  dq_star_ = result_.x;
  q_star_ += dq_star_ * dt;

  // Eq. 8: joint impedance + gravity compensation at the measured arm position.
  dynamics::gravity_torque(c.gravity, frames, out.gravity);
  const ArmVec dq_arm_star = dq_star_.tail<kArmDof>();
  const ArmVec q_arm_star = q_star_.tail<kArmDof>();
  ArmVec tau = c.impedance_kd.cwiseProduct(dq_arm_star - dq_arm) + c.impedance_kp.cwiseProduct(q_arm_star - q_arm) +
               out.gravity;
  const ArmVec tau_clamped = tau.cwiseMax(-c.tau_max).cwiseMin(c.tau_max);
  f.torque_saturated = (tau_clamped.array() != tau.array()).any();

  out.mode = Mode::kTracking;
  out.dq = dq_star_;
  out.q = q_star_;
  out.arm.timestamp = in.now;
  write_arm_array(q_arm_star, out.arm.q);
  write_arm_array(dq_arm_star, out.arm.dq);
  write_arm_array(tau_clamped, out.arm.tau);
  out.arm.hold = 0;
  // Base: world-frame rates -> body twist at the measured heading (the frame the base executes it in).
  const BaseVec twist = kinematics::base_twist_from_rates(in.base.yaw, dq_star_.head<kBaseDof>());
  out.base.timestamp = in.now;
  out.base.vx = twist.coeff(0);
  out.base.vy = twist.coeff(1);
  out.base.wz = twist.coeff(2);
  out.base.stop = 0;

  out.task_error = error;
  out.level1_target = v1;
  out.level1_residual = (jac * dq_star_ - v1).squaredNorm();
  out.ee_position = ee.position;
  f.eigen_assert = eigen_assert_count() != asserts_before;
  return Status::kOk;
}

}  // namespace wbl::control
