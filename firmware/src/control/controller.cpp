#include "wbl/control/controller.hpp"

#include <cmath>

#include "wbl/control/base_obstacle_box.hpp"
#include "wbl/control/joint_box.hpp"
#include "wbl/control/level2_target.hpp"
#include "wbl/control/rotation.hpp"
#include "wbl/eigen_guard.hpp"
#include "wbl/index.hpp"
#include "wbl/kinematics/mobile_base.hpp"
#include "wbl/kinematics/panda.hpp"

namespace wbl::control {
namespace {

namespace panda = kinematics::panda;
namespace mobile_base = kinematics::mobile_base;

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

// ---- configuration checks -------------------------------------------------------------------------------------

using Problem = ControllerConfigProblem;

/// A scalar that must be finite and satisfy `in_range`.
Problem range_problem(double v, bool in_range) noexcept {
  if (!std::isfinite(v)) return Problem::kNonFinite;
  return in_range ? Problem::kNone : Problem::kOutOfRange;
}

Problem positive_problem(double v) noexcept { return range_problem(v, v > 0.0); }

/// Every coefficient finite and > 0.
template <typename Derived>
Problem positive_problem(const Eigen::MatrixBase<Derived>& v) noexcept {
  if (!v.allFinite()) return Problem::kNonFinite;
  return (v.array() > 0.0).all() ? Problem::kNone : Problem::kOutOfRange;
}

template <typename Derived>
Problem finite_problem(const Eigen::MatrixBase<Derived>& v) noexcept {
  return v.allFinite() ? Problem::kNone : Problem::kNonFinite;
}

Problem component_problem(Status s) noexcept { return ok(s) ? Problem::kNone : Problem::kRejected; }

/// The base rows the controller builds: `collision.mount` replaced by `mount`, base rows only.
CollisionRowsConfig collision_config(const ControllerConfig& c) noexcept {
  CollisionRowsConfig collision = c.collision;
  collision.mount = c.mount;
  collision.arm_points = false;  // the base rows tighten the base box (base_obstacle_box.hpp): build no others
  return collision;
}

/// The arm-point rows' builder: the same with the arm points on.
CollisionRowsConfig arm_collision_config(const ControllerConfig& c) noexcept {
  CollisionRowsConfig collision = collision_config(c);
  collision.arm_points = true;
  return collision;
}

/// The first check `c` fails, in the order below, or kNone. Everything except the HQP settings, which only the
/// solver checks (Controller::configure, last).
ControllerConfigError first_config_error(const ControllerConfig& c) noexcept {
  ControllerConfigError e{};
  // Records the first failing check (problem != kNone) and says whether it failed.
  auto fails = [&e](Problem problem, const char* field) noexcept {
    if (problem == Problem::kNone) return false;
    e = ControllerConfigError{problem, field};
    return true;
  };
  if (fails(range_problem(c.dt, c.dt > 0.0 && c.dt <= 0.1), "dt")) return e;
  if (fails(component_problem(kinematics::validate(c.mount)), "mount")) return e;
  const bool tip_known = c.ee_tip == kinematics::Tip::kFlange || c.ee_tip == kinematics::Tip::kHandTcp;
  if (fails(tip_known ? Problem::kNone : Problem::kUnknownValue, "ee_tip")) return e;
  if (fails(positive_problem(c.clik_kp), "clik_kp")) return e;
  if (fails(positive_problem(c.clik_kv), "clik_kv")) return e;
  if (fails(range_problem(c.ee_velocity_filter_tau, c.ee_velocity_filter_tau >= 0.0), "ee_velocity_filter_tau")) {
    return e;
  }
  if (fails(range_problem(c.clik_velocity_feedforward, c.clik_velocity_feedforward >= 0.0),
            "clik_velocity_feedforward")) {
    return e;
  }
  if (fails(finite_problem(c.ee_rotation), "ee_rotation")) return e;
  const bool not_rotation =
      (c.ee_rotation.transpose() * c.ee_rotation - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      c.ee_rotation.determinant() <= 0.0;
  if (fails(not_rotation ? Problem::kNotARotation : Problem::kNone, "ee_rotation")) return e;
  const JointLimits& l = c.limits;
  if (fails(finite_problem(l.q_min), "limits.q_min") || fails(finite_problem(l.q_max), "limits.q_max") ||
      fails(finite_problem(l.dq_min), "limits.dq_min") || fails(finite_problem(l.dq_max), "limits.dq_max") ||
      fails(finite_problem(l.ddq_min), "limits.ddq_min") || fails(finite_problem(l.ddq_max), "limits.ddq_max")) {
    return e;
  }
  // min <= max everywhere; zero velocity must be admissible (a stop must be commandable) and the accelerations must
  // allow both speeding up and braking.
  if (fails((l.q_min.array() > l.q_max.array()).any() ? Problem::kEmptyRange : Problem::kNone, "limits.q_min") ||
      fails((l.dq_min.array() > 0.0).any() ? Problem::kOutOfRange : Problem::kNone, "limits.dq_min") ||
      fails((l.dq_max.array() < 0.0).any() ? Problem::kOutOfRange : Problem::kNone, "limits.dq_max") ||
      fails((l.dq_min.array() >= l.dq_max.array()).any() ? Problem::kEmptyRange : Problem::kNone, "limits.dq_min") ||
      fails((l.ddq_min.array() >= 0.0).any() ? Problem::kOutOfRange : Problem::kNone, "limits.ddq_min") ||
      fails((l.ddq_max.array() <= 0.0).any() ? Problem::kOutOfRange : Problem::kNone, "limits.ddq_max")) {
    return e;
  }
  if (fails(range_problem(c.limit_margin, c.limit_margin >= 0.0 && c.limit_margin < 0.5), "limit_margin")) return e;
  if (fails(finite_problem(c.q_posture), "q_posture")) return e;
  const bool posture_inside =
      !(c.q_posture.array() < l.q_min.array()).any() && !(c.q_posture.array() > l.q_max.array()).any();
  if (fails(posture_inside ? Problem::kNone : Problem::kOutsideLimits, "q_posture")) return e;
  if (fails(positive_problem(c.impedance_kp), "impedance_kp") ||
      fails(positive_problem(c.impedance_kd), "impedance_kd") || fails(positive_problem(c.tau_max), "tau_max")) {
    return e;
  }
  if (fails(component_problem(dynamics::validate(c.gravity)), "gravity")) return e;
  if (fails(positive_problem(c.base_tracking_weight), "base_tracking_weight") ||
      fails(positive_problem(c.posture_weight), "posture_weight")) {
    return e;
  }
  const bool target_known = c.level2_target == Level2Target::kBrakeAware || c.level2_target == Level2Target::kOneStep;
  if (fails(target_known ? Problem::kNone : Problem::kUnknownValue, "level2_target")) return e;
  if (fails(range_problem(c.level2_gain, c.level2_gain > 0.0 && c.level2_gain * c.dt <= 1.0), "level2_gain")) {
    return e;
  }
  if (fails(component_problem(validate(c.workspace)), "workspace")) return e;
  if (fails(component_problem(world::validate(c.obstacles)), "obstacles")) return e;
  if (fails(component_problem(validate(collision_config(c))), "collision")) return e;
  if (fails(positive_problem(c.resync_arm), "resync_arm") ||
      fails(positive_problem(c.resync_base_pos), "resync_base_pos") ||
      fails(positive_problem(c.resync_base_yaw), "resync_base_yaw")) {
    return e;
  }
  return e;
}

// ---- tick helpers -----------------------------------------------------------------------------------------------

ArmVec arm_vec(const hal::ArmArray& a) noexcept { return Eigen::Map<const ArmVec>(a.data()); }

void write_arm_array(const ArmVec& v, hal::ArmArray& a) noexcept {
  for (int i = 0; i < kArmDof; ++i) a[to_index(i)] = v.coeff(i);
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
    l.dq_max[i] = s * mobile_base::kVelMax[to_index(i)];
    l.ddq_max[i] = s * mobile_base::kAccMax[to_index(i)];
  }
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = to_index(i);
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

Status Controller::configure(const ControllerConfig& c, ControllerConfigError* error) noexcept {
  ControllerConfigError e = first_config_error(c);
  // Last: the solver keeps its previous settings on failure, and everything else has passed.
  if (e.problem == Problem::kNone && !ok(solver_.configure(c.hqp))) e = {Problem::kRejected, "hqp"};
  if (error != nullptr) *error = e;
  if (e.problem != Problem::kNone) return Status::kInvalidConfig;

  config_ = c;
  (void)collision_.configure(collision_config(c));          // validated above
  (void)arm_collision_.configure(arm_collision_config(c));  // the same checks (arm_points is not checked)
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

/// One tick's measured state, the kinematics at it and the level-1 task (steps 1-3 of the file comment).
struct Controller::Tick {
  ArmVec q_arm;                  ///< measured q_a [rad]
  ArmVec dq_arm;                 ///< measured arm joint rates [rad/s]
  JointVec q;                    ///< measured q [m, m, rad | rad]
  JointVec dq;                   ///< measured rates (base twist -> world-frame rates) [m/s, m/s, rad/s | rad/s]
  kinematics::Pose ee;           ///< EE pose at q (frame W)
  WholeBodyJacobian jac;         ///< 6x10 EE Jacobian at q (frame W)
  kinematics::ArmFrames frames;  ///< the arm's frames at q, reused for the gravity torques at the same q_a
  TaskVec error;                 ///< [x_d - x_a (m); rotation vector of R_d R_a^T (rad)]
  TaskVec v1;                    ///< level-1 target v1 (eq. 5 plus the feed-forward)
};

Status Controller::step(const ControllerInput& in, ControllerOutput& out) noexcept {
  const std::uint32_t asserts_before = eigen_assert_count();
  out.status = step_impl(in, out);
  out.faults.eigen_assert = eigen_assert_count() != asserts_before;
  return out.status;
}

Status Controller::step_impl(const ControllerInput& in, ControllerOutput& out) noexcept {
  out.faults = ControllerFaults{};
  out.hqp_outcome = hqp::Outcome::kInvalidInput;
  out.hqp_flags = hqp::Flags{};
  out.hqp_iterations = 0;
  ControllerFaults& f = out.faults;

  // 1. Input checks: not ready, or a bad state or reference -> safe command.
  const bool arm_q_usable = check_input(in, f);
  if (f.safe_stop()) {
    write_safe_command(in, arm_q_usable, out);
    return f.not_ready ? Status::kNotInitialized : Status::kInvalidArgument;
  }
  Tick t;
  measure(in, t);
  keep_q_star_consistent(in, t, f);
  // 2. FK + Jacobian at the measured q.
  compute_kinematics(t);
  // 3.-4. Level 1 (the EE, eq. 5) and level 2 (base + arm posture).
  set_level1(in, t);
  set_level2(in);
  // 5. One box per joint; the base's tightened by the obstacle dampers.
  set_joint_box(f);
  add_base_obstacle_limits(in, t, out);
  add_arm_point_rows(in, t, out);
  // 6. HQP -> dq* (a failed solve is a safe stop), then q* += dq* dt.
  if (const Status solve_status = solve_hqp(out); !ok(solve_status)) {
    write_safe_command(in, true, out);
    return solve_status;
  }
  integrate();
  // 7. Eq. 8 torques and the base twist; the diagnostics.
  out.mode = Mode::kTracking;
  out.dq = dq_star_;
  out.q = q_star_;
  write_arm_command(in, t, out);
  write_base_command(in, out);
  write_diagnostics(t, out);
  return Status::kOk;
}

bool Controller::check_input(const ControllerInput& in, ControllerFaults& f) noexcept {
  const bool arm_finite = arm_state_finite(in.arm);
  const bool base_finite = base_state_finite(in.base);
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
  return arm_q_usable;
}

void Controller::measure(const ControllerInput& in, Tick& t) const noexcept {
  t.q_arm = arm_vec(in.arm.q);
  t.dq_arm = arm_vec(in.arm.dq);
  // Measured state: q, dq (base twist -> world-frame rates).
  t.q << in.base.x, in.base.y, in.base.yaw, t.q_arm;
  t.dq << kinematics::base_rates_from_twist(in.base.yaw, BaseVec(in.base.vx, in.base.vy, in.base.wz)), t.dq_arm;
}

void Controller::keep_q_star_consistent(const ControllerInput& in, const Tick& t, ControllerFaults& f) noexcept {
  const ControllerConfig& c = config_;
  if (resync_pending_) {
    resynchronize(in.base, in.arm);
    dq_star_.setZero();
    filter_primed_ = false;
    base_reference_primed_ = false;
    solver_.reset_warm_start();
    resync_pending_ = false;
    f.resynchronized = true;
    return;
  }
  const double arm_div = (q_star_.tail<kArmDof>() - t.q_arm).cwiseAbs().maxCoeff();
  const double pos_div = std::hypot(q_star_.coeff(0) - in.base.x, q_star_.coeff(1) - in.base.y);
  const double yaw_div = std::fabs(wrap_angle(q_star_.coeff(2) - in.base.yaw));
  if (arm_div > c.resync_arm || pos_div > c.resync_base_pos || yaw_div > c.resync_base_yaw) {
    // The robot is not where q* says (pushed, blocked, odometry jump): restart q* and dq* from what it actually
    // does, so the acceleration box is relative to the real motion (a blocked base is not "still at full speed").
    resynchronize(in.base, in.arm);
    dq_star_ = t.dq.cwiseMax(c.limits.dq_min).cwiseMin(c.limits.dq_max);
    f.resynchronized = true;
  }
}

void Controller::compute_kinematics(Tick& t) const noexcept {
  kinematics::pose_jacobian(config_.mount, t.q, config_.ee_tip, t.ee, t.jac, t.frames);
}

void Controller::set_level1(const ControllerInput& in, Tick& t) noexcept {
  const ControllerConfig& c = config_;
  // Level 1 (eq. 5 plus an optional feed-forward): v1 = ff xd_d + Kv (xd_d - xd_a) + Kp (x_d - x_a), 6-D.
  TaskVec ee_velocity;
  ee_velocity.noalias() = t.jac * t.dq;
  if (!filter_primed_) {
    ee_velocity_filtered_ = ee_velocity;
    filter_primed_ = true;
  } else {
    ee_velocity_filtered_ += filter_alpha_ * (ee_velocity - ee_velocity_filtered_);
  }
  t.error.head<3>() = in.reference.ee_position - t.ee.position;
  t.error.tail<3>() = rotation_log(c.ee_rotation * t.ee.rotation.transpose());
  TaskVec xd_d;
  xd_d << in.reference.ee_velocity, Vec3::Zero();
  t.v1 = c.clik_velocity_feedforward * xd_d + c.clik_kv.cwiseProduct(xd_d - ee_velocity_filtered_) +
         c.clik_kp.cwiseProduct(t.error);

  auto& l1 = problem_.level<0>();
  l1.a = t.jac;
  l1.b = t.v1;
}

void Controller::set_level2(const ControllerInput& in) noexcept {
  const ControllerConfig& c = config_;
  // Level 2: H_b (base) + H_a (arm posture) toward their goals, eq. 7 divided by dt (same minimiser, better scaled)
  // or the brake-aware target (level2_target.hpp).
  auto& l2 = problem_.level<1>();
  l2.a.setZero();
  l2.b.setZero();
  const BaseVec base_goal_rate = base_reference_rate(in.reference);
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
}

BaseVec Controller::base_reference_rate(const ReferenceSample& reference) noexcept {
  const JointLimits& bl = box_limits_;
  // The base reference's rate (finite difference over one tick, within the velocity limits): with it the base
  // follows a moving reference without the lag v / K of a pure first-order approach. Eq. 7 has it implicitly
  // (its e / dt contains the reference's step). 0 on the first tick after reset() or a safe stop.
  BaseVec base_goal_rate = BaseVec::Zero();
  if (base_reference_primed_) {
    base_goal_rate = reference.base_pose - last_base_reference_;
    base_goal_rate.coeffRef(2) = wrap_angle(base_goal_rate.coeff(2));
    base_goal_rate =
        (base_goal_rate / config_.dt).cwiseMax(bl.dq_min.head<kBaseDof>()).cwiseMin(bl.dq_max.head<kBaseDof>());
  }
  last_base_reference_ = reference.base_pose;
  base_reference_primed_ = true;
  return base_goal_rate;
}

double Controller::level2_row(int i, double weight, double error, double goal_rate) const noexcept {
  // Weighted velocity target (row i of b) of coordinate i for the row weight, the error (goal - q*) and the goal's
  // own rate.
  const double dt = config_.dt;
  if (config_.level2_target == Level2Target::kOneStep) return weight * error / dt;
  const double decel = (error > 0.0) ? -box_limits_.ddq_min.coeff(i) : box_limits_.ddq_max.coeff(i);  // toward the goal
  return weight * (goal_rate + brake_aware_rate(error, config_.level2_gain, decel, dt));
}

void Controller::set_joint_box(ControllerFaults& f) noexcept {
  const JointLimits& bl = box_limits_;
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
      bi.brake_aware = config_.brake_aware_position_limits;
    }
    const JointBox box = joint_box(bi, config_.dt);
    problem_.lo.coeffRef(i) = box.lo;
    problem_.hi.coeffRef(i) = box.hi;
    f.limits_conflict = f.limits_conflict || box.conflict;
  }
}

void Controller::add_base_obstacle_limits(const ControllerInput& in, const Tick& t, ControllerOutput& out) noexcept {
  // Obstacle dampers of the base footprint, from the measured base pose (the real footprint, not q*).
  out.base_obstacle_rows = 0;
  if (config_.obstacles.count <= 0) return;
  const BaseVec base_pose(in.base.x, in.base.y, in.base.yaw);
  if (!ok(collision_.build(base_pose, t.frames, config_.obstacles, collision_rows_))) return;
  BaseVec lo = problem_.lo.head<kBaseDof>(), hi = problem_.hi.head<kBaseDof>();
  const BaseObstacleBoxResult br = tighten_base_box(collision_rows_, lo, hi);
  problem_.lo.head<kBaseDof>() = lo;
  problem_.hi.head<kBaseDof>() = hi;
  out.base_obstacle_rows = br.rows_applied;
  out.faults.obstacle_braking_short = br.short_of_braking;
}

void Controller::add_arm_point_rows(const ControllerInput& in, const Tick& t, ControllerOutput& out) noexcept {
  // Arm-point dampers as HQP rows C dq <= d (same dq = [world-frame base rates, arm rates] as the HQP), from the
  // measured pose. The base rows of this build are left to add_base_obstacle_limits (the box).
  problem_.row_count = 0;
  out.arm_point_rows = 0;
  if (!config_.arm_point_rows || config_.obstacles.count <= 0) return;
  const BaseVec base_pose(in.base.x, in.base.y, in.base.yaw);
  if (!ok(arm_collision_.build(base_pose, t.frames, config_.obstacles, arm_collision_rows_))) return;
  int n = 0;
  for (int i = 0; i < arm_collision_rows_.count; ++i) {
    if (arm_collision_rows_.info[to_index(i)].body == CollisionBody::kBase) continue;
    problem_.c.row(n) = arm_collision_rows_.c.row(i);
    problem_.d.coeffRef(n) = arm_collision_rows_.d.coeff(i);
    ++n;
  }
  problem_.row_count = n;
  out.arm_point_rows = n;
}

Status Controller::solve_hqp(ControllerOutput& out) noexcept {
  ControllerFaults& f = out.faults;
  problem_.x_tie.setZero();  // remaining freedom (if any): smallest velocity
  const Status solve_status = solver_.solve(problem_, result_);
  out.hqp_outcome = result_.outcome;
  out.hqp_flags = result_.flags;
  out.hqp_iterations = result_.iterations;
  if (!ok(solve_status) || !result_.x.allFinite()) {
    f.hqp_failed = true;
    return ok(solve_status) ? Status::kInvalidArgument : solve_status;
  }
  f.hqp_iteration_limit = result_.flags.iteration_limit;
  f.limits_conflict = f.limits_conflict || result_.flags.box_repaired;
  return Status::kOk;
}

void Controller::integrate() noexcept {
  // Integrate q* (the paper's integrated HQP state).
  dq_star_ = result_.x;
  q_star_ += dq_star_ * config_.dt;
}

void Controller::write_arm_command(const ControllerInput& in, const Tick& t, ControllerOutput& out) const noexcept {
  const ControllerConfig& c = config_;
  // Eq. 8: joint impedance + gravity compensation at the measured arm position.
  dynamics::gravity_torque(c.gravity, t.frames, out.gravity);
  const ArmVec dq_arm_star = dq_star_.tail<kArmDof>();
  const ArmVec q_arm_star = q_star_.tail<kArmDof>();
  ArmVec tau = c.impedance_kd.cwiseProduct(dq_arm_star - t.dq_arm) + c.impedance_kp.cwiseProduct(q_arm_star - t.q_arm) +
               out.gravity;
  const ArmVec tau_clamped = tau.cwiseMax(-c.tau_max).cwiseMin(c.tau_max);
  out.faults.torque_saturated = (tau_clamped.array() != tau.array()).any();
  out.arm.timestamp = in.now;
  write_arm_array(q_arm_star, out.arm.q);
  write_arm_array(dq_arm_star, out.arm.dq);
  write_arm_array(tau_clamped, out.arm.tau);
  out.arm.hold = 0;
}

void Controller::write_base_command(const ControllerInput& in, ControllerOutput& out) const noexcept {
  // World-frame rates -> body twist at the measured heading (the frame the base executes it in).
  const BaseVec twist = kinematics::base_twist_from_rates(in.base.yaw, dq_star_.head<kBaseDof>());
  out.base.timestamp = in.now;
  out.base.vx = twist.coeff(0);
  out.base.vy = twist.coeff(1);
  out.base.wz = twist.coeff(2);
  out.base.stop = 0;
}

void Controller::write_diagnostics(const Tick& t, ControllerOutput& out) const noexcept {
  out.task_error = t.error;
  out.level1_target = t.v1;
  out.level1_residual = (t.jac * dq_star_ - t.v1).squaredNorm();
  out.ee_position = t.ee.position;
}

}  // namespace wbl::control
