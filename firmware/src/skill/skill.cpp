#include "wbl/skill/skill.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/model/plausibility.hpp"

namespace wbl::skill {
namespace {

// [m] W: a point no target is near, so the first target of that role always makes an update.
const Vec3 kNothingEncoded = Vec3::Constant(1e6);

[[nodiscard]] bool state_usable(const hal::BaseState& b, const hal::ArmState& a) noexcept {
  if (b.valid == 0 || a.valid == 0) return false;
  if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.yaw)) return false;
  for (double q : a.q) {
    if (!std::isfinite(q)) return false;
  }
  return true;
}

[[nodiscard]] JointVec joint_vector(const hal::BaseState& b, const hal::ArmState& a) noexcept {
  JointVec q;
  q << b.x, b.y, b.yaw, Eigen::Map<const ArmVec>(a.q.data());
  return q;
}

}  // namespace

namespace {

/// The configuration against the model: the EE speed cap admits the demonstrated pick velocity, and kernel-length
/// overrides obey the rule the model parser applies to the model's own lengths
/// (model/plausibility.hpp): the T-KMP's at least kMinLengthToSpacing x the reference spacing span / (N - 1) (below
/// it the mean falls back to the prior between reference points) and at most kMaxLengthToExtent x the span; the
/// M-KMP's at least kMinMkmpLength and at most kMaxLengthToExtent x the largest distance between its inputs.
Status check_against_model(const SkillConfig& config, const model::ModelImage& model, SkillError* err) noexcept {
  namespace pl = model::plausible;
  auto refuse = [err](const char* field, double lo, double hi, double found) noexcept {
    if (err != nullptr) {
      *err = SkillError{};
      err->problem = SkillProblem::kKernelLengthForModel;
      err->field = field;
      err->min = lo;
      err->max = hi;
      err->found = found;
    }
    return Status::kInvalidConfig;
  };
  // The demonstrated pick velocity is every pick's goal velocity (goal_policy.cpp): a cap below it could never be
  // met at the via time (the governed clock would slow the pick instead), so the configuration is refused.
  const double pick_speed = model.task.contact_velocity.norm();
  if (config.grasp && config.clock.ee_speed_cap < pick_speed) {
    if (err != nullptr) {
      *err = SkillError{};
      err->problem = SkillProblem::kOutOfRange;
      err->field = "ee_speed_cap";
      err->min = pick_speed;
      err->max = model::plausible::kMaxEeSpeed;
      err->found = config.clock.ee_speed_cap;
    }
    return Status::kInvalidConfig;
  }
  const auto& t = model.tkmp;
  if (config.tkmp_length_scale > 0.0 && t.count >= 2) {
    const double span = t.points[to_index(t.count - 1)].s(0) - t.points[0].s(0);
    const double lo = std::max(pl::kMinTkmpLength, pl::kMinLengthToSpacing * span / (t.count - 1));
    const double hi = pl::kMaxLengthToExtent * span;
    const double l = config.tkmp_length_scale;
    if (!(l >= lo && l <= hi)) return refuse("tkmp_length_scale", lo, hi, l);
  }
  const auto& m = model.mkmp;
  if (config.mkmp_length_scale > 0.0 && m.count >= 2) {
    double extent = 0.0;
    for (int i = 0; i < m.count; ++i) {
      for (int j = 0; j < i; ++j) {
        extent = std::max(extent, (m.points[to_index(i)].s - m.points[to_index(j)].s).norm());
      }
    }
    const double lo = pl::kMinMkmpLength;
    const double hi = extent > 0.0 ? pl::kMaxLengthToExtent * extent : 1e300;
    const double l = config.mkmp_length_scale;
    if (!(l >= lo && l <= hi)) return refuse("mkmp_length_scale", lo, hi, l);
  }
  return Status::kOk;
}

}  // namespace

Status Skill::init(const SkillConfig& config, const model::ModelImage& model, kmp::Tkmp& tkmp, kmp::Mkmp& mkmp,
                   InitError* err) noexcept {
  auto fail = [err, this](InitStage stage, Status s) noexcept {
    initialized_ = false;
    started_ = false;
    if (err != nullptr) {
      err->stage = stage;
      err->status = s;
    }
    return s;
  };
  initialized_ = false;
  started_ = false;
  SkillError ce;
  if (const Status s = validate(config, &ce); s != Status::kOk) {
    if (err != nullptr) err->config = ce;
    return fail(InitStage::kConfig, s);
  }
  if (const Status s = check_against_model(config, model, err != nullptr ? &err->config : nullptr); s != Status::kOk) {
    return fail(InitStage::kConfig, s);
  }
  kmp::KmpConfig tcfg{};
  tcfg.hyper = model.tkmp_hyper;
  if (config.tkmp_length_scale > 0.0) tcfg.hyper.length_scale = config.tkmp_length_scale;
  if (const Status s = tkmp.init(tcfg, model.tkmp); s != Status::kOk) return fail(InitStage::kTkmp, s);
  kmp::KmpConfig mcfg{};
  mcfg.hyper = model.mkmp_hyper;
  if (config.mkmp_length_scale > 0.0) mcfg.hyper.length_scale = config.mkmp_length_scale;
  if (const Status s = mkmp.init(mcfg, model.mkmp, model.mkmp_prior); s != Status::kOk) {
    return fail(InitStage::kMkmp, s);
  }
  if (const Status s = reference_.init(kmp::ReactiveReference::Config{}, tkmp, mkmp); s != Status::kOk) {
    return fail(InitStage::kReference, s);
  }
  control::ControllerConfig cc;
  cc.mount = config.mount;
  cc.base_tracking = config.base_tracking;
  cc.base_tracking_weight = config.base_weight;
  cc.posture_weight = config.posture_weight;
  cc.limit_margin = config.limit_margin;
  cc.impedance_kp = config.impedance_kp;
  cc.impedance_kd = config.impedance_kd;
  cc.obstacles = config.obstacles;  // the base footprint keeps clear of the same map the placement uses
  cc.workspace = skill_workspace(config.obstacles);  // the room; the goal policy refuses targets outside it
  cc.collision.footprint = config.footprint;
  if (const Status s = controller_.configure(cc, err != nullptr ? &err->controller : nullptr); s != Status::kOk) {
    return fail(InitStage::kController, s);
  }
  world::BasePlacementConfig pc;
  pc.footprint = config.footprint;
  pc.mount = config.mount;
  pc.hand_rotation = cc.ee_rotation;
  pc.clearance = config.base_clearance;
  pc.reach.cone = kPlacementCone;
  if (const Status s = placement_.configure(pc); s != Status::kOk) return fail(InitStage::kPlacement, s);
  pc.reach.wrist_max -= kPickReachMargin;
  if (const Status s = pick_placement_.configure(pc); s != Status::kOk) return fail(InitStage::kPlacement, s);
  world::BaseRouteConfig rc;
  rc.footprint = config.footprint;
  rc.clearance = config.base_clearance;
  if (const Status s = routes_.configure(rc); s != Status::kOk) return fail(InitStage::kPlacement, s);

  config_ = config;
  tkmp_ = &tkmp;
  mkmp_ = &mkmp;
  task_ = TaskKnowledge{};
  task_.pick_position = model.task.pick_position;
  task_.place_position = model.task.place_position;
  task_.contact_velocity = model.task.contact_velocity;
  task_.tau_pick = model.task.t_pick;  // the T-KMP is indexed by demonstration time
  task_.tau_place = model.task.t_place;
  task_.tau_begin = tkmp.input_min().coeff(0);
  task_.tau_end = tkmp.input_max().coeff(0);
  port_ = &inline_port_;
  initialized_ = true;
  if (err != nullptr) *err = InitError{};
  return Status::kOk;
}

Status Skill::start(const SkillInput& in) noexcept {
  if (!initialized_) return Status::kNotInitialized;
  if (!state_usable(in.base, in.arm)) return Status::kInvalidArgument;
  if (const Status s = controller_.reset(in.base, in.arm); s != Status::kOk) return s;
  kinematics::Pose ee;
  kinematics::pose(config_.mount, joint_vector(in.base, in.arm), controller_.config().ee_tip, ee);
  const BaseVec base0(in.base.x, in.base.y, in.base.yaw);
  if (const Status s = port_->start(task_.tau_begin, ee.position, base0); s != Status::kOk) return s;
  tau_ = task_.tau_begin;
  ee_measured_ = ee.position;
  gripper_.reset(config_.grasp_tolerance, config_.release_tolerance);
  clock_.reset(config_.time_rate, config_.clock);
  schedule_.reset(config_.time_rate);
  last_clock_ = ClockTick{};
  hold_tau_ = ReferenceClock::kNoHold;
  gripper_.set_object_goal(false, task_.pick_position, task_.tau_pick);
  gripper_.set_place_point(task_.place_position);
  // What the reference encodes before any target: a reaching skill plays the demonstration, which passes the
  // demonstrated pick point A. A grasping skill must close within grasp_tolerance of the object and open within
  // release_tolerance of the place point, and the learned mean passes A and B only within a few centimetres
  // (3.7 cm at A for the shipped model), so its first object and place targets always get their via-points.
  encoded_object_ = config_.grasp ? kNothingEncoded : task_.pick_position;
  encoded_object_tau_ = task_.tau_pick;
  encoded_place_ = config_.grasp ? kNothingEncoded : task_.place_position;
  encoded_place_tau_ = task_.tau_place;
  pending_place_tau_ = -1.0;
  encoded_pick_base_valid_ = false;
  for (RouteOverlaySlot& o : overlays_) o.clear();
  have_object_sequence_ = have_place_sequence_ = false;
  counters_ = SkillCounters{};
  started_ = true;
  return Status::kOk;
}

void Skill::write_safe(const SkillInput& in, SkillOutput& out) noexcept {
  out.base = hal::BaseCommand{};
  out.base.timestamp = in.now;
  out.base.stop = 1;
  out.arm = hal::ArmCommand{};
  out.arm.timestamp = in.now;
  out.arm.hold = 1;
  out.arm.gripper = gripper_.holding() ? 1 : 0;  // never drop what is held
}

void Skill::count(const SkillOutput& out) noexcept {
  SkillCounters& c = counters_;
  const control::ControllerFaults& f = out.control.faults;
  ++c.ticks;
  c.safe_stop_ticks += out.control.mode == control::Mode::kSafeStop ? 1 : 0;
  c.limits_conflict_ticks += f.limits_conflict ? 1 : 0;
  c.iteration_limit_ticks += f.hqp_iteration_limit ? 1 : 0;
  c.resync_ticks += f.resynchronized ? 1 : 0;
  c.torque_saturated_ticks += f.torque_saturated ? 1 : 0;
  c.eigen_assert_ticks += f.eigen_assert ? 1 : 0;
  c.reference_errors += out.faults.reference_error ? 1 : 0;
  c.past_span_ticks += out.faults.reference_past_span ? 1 : 0;
  c.hqp_iteration_sum += static_cast<std::uint64_t>(std::max(0, out.control.hqp_iterations));
  c.max_hqp_iterations = std::max(c.max_hqp_iterations, out.control.hqp_iterations);
  c.clock_speed_limited_ticks += last_clock_.speed_limited ? 1 : 0;
  c.clock_lag_limited_ticks += last_clock_.lag_limited ? 1 : 0;
  c.clock_scheduled_ticks += last_clock_.scheduled ? 1 : 0;
}

Status Skill::control(const SkillInput& in, SkillOutput& out) noexcept {
  out.faults = SkillFaults{};
  out.goal_event = false;
  out.grasped_now = out.released_now = false;
  out.reference_switched = false;
  if (!started_) {
    out.faults.not_started = true;
    out.control = control::ControllerOutput{};
    write_safe(in, out);
    out.status = Status::kNotInitialized;
    return out.status;
  }
  // 1. This tick's reference time: skipped periods advance it with run time.
  const double rate = clock_.rate();
  tau_ += rate * kControlPeriodS * static_cast<double>(in.missed_periods);
  out.tau = tau_;
  out.time_rate = rate;
  // 2.-3. Adopt a finished update; xi(tau).
  out.reference_switched = port_->begin_tick(tau_);
  ReferenceSample ref;
  if (port_->sample(tau_, ref) != Status::kOk) {
    out.faults.reference_error = true;
    ref.ee_position.setConstant(std::nan(""));  // the controller turns this into its safe command
  } else {
    for (RouteOverlaySlot& o : overlays_) (void)o.open(tau_, ref, routes_, config_.obstacles);
    overlay(tau_, ref);
  }
  out.faults.reference_past_span = tau_ > task_.tau_end;
  const ReferenceSample ref_tau = ref;  // d p / d tau, for the clock
  ref.ee_velocity *= rate;              // d p / d tau -> run time
  ref.t = tau_;
  out.reference = ref;
  // 4. Controller (HQP + eq. 8), then the gripper on the measured EE.
  control_in_.now = in.now;
  control_in_.base = in.base;
  control_in_.arm = in.arm;
  control_in_.reference = ref;
  out.status = controller_.step(control_in_, out.control);
  out.base = out.control.base;
  out.arm = out.control.arm;
  if (out.control.mode == control::Mode::kTracking) {
    ee_measured_ = out.control.ee_position;
    const GripperTick g = gripper_.tick(ee_measured_, tau_);
    out.grasped_now = g.grasped_now;
    out.released_now = g.released_now;
    // The clock's rate for the next advance: this sample and one a look-ahead further (clamped to the span).
    const double tau_ahead = std::min(tau_ + config_.clock.look_ahead, task_.tau_end);
    ReferenceSample ahead = ref_tau;
    double span = tau_ahead - tau_;
    if (!(span > 0.0) || port_->sample(tau_ahead, ahead) != Status::kOk) span = 0.0;
    if (span > 0.0) overlay(tau_ahead, ahead);
    const double to_hold = hold_tau_ < ReferenceClock::kNoHold ? hold_tau_ - tau_ : ReferenceClock::kNoHold;
    schedule_.retire(in.now, tau_);
    if (!out.faults.reference_error) {
      last_clock_ =
          clock_.update(ref_tau, ahead, span, ee_measured_, kControlPeriodS, to_hold, schedule_.rate_cap(in.now, tau_));
    }
  } else {
    last_clock_ = ClockTick{};
  }
  out.arm.gripper = gripper_.holding() ? 1 : 0;
  out.holding = gripper_.holding();
  count(out);
  return out.status;
}

void Skill::overlay(double tau, ReferenceSample& ref) noexcept {
  for (const RouteOverlaySlot& o : overlays_) o.apply(tau, ref);
}

void Skill::take_target(const SkillInput& in, SkillOutput& out) noexcept {
  const hal::TargetObservation& obs = in.target;
  if (obs.valid == 0) return;
  const bool place = obs.role == static_cast<std::uint8_t>(hal::TargetRole::kPlace);
  std::uint32_t& last = place ? place_sequence_ : object_sequence_;
  bool& have_last = place ? have_place_sequence_ : have_object_sequence_;
  if (have_last && obs.sequence == last) return;  // already taken (a source that re-reports its latest value)
  have_last = true;
  last = obs.sequence;
  ++counters_.targets;
  apply_target(obs, in, out);
}

void Skill::apply_target(const hal::TargetObservation& obs, const SkillInput& in, SkillOutput& out,
                         double tau_via_given) noexcept {
  const bool place = obs.role == static_cast<std::uint8_t>(hal::TargetRole::kPlace);
  GoalEvent& ev = out.event;
  ev = GoalEvent{};
  out.goal_event = true;
  ev.now = in.now;
  ev.sequence = obs.sequence;
  ev.role = place ? hal::TargetRole::kPlace : hal::TargetRole::kObject;
  ev.target = Vec3(obs.x, obs.y, obs.z);
  GoalContext ctx;
  ctx.now = in.now;
  ctx.tau_now = tau_;
  ctx.tau_anchor = tau_ + clock_.rate() * kControlPeriodS;
  ctx.time_rate = config_.time_rate;
  ctx.schedule = &schedule_;  // the person's times map to reference time through the clock's schedule
  ctx.tau_via_given = tau_via_given;
  ctx.ee_position = ee_measured_;
  ctx.base_pose = BaseVec(in.base.x, in.base.y, in.base.yaw);
  // A new object target while holding means the person took the object (gripper_policy.hpp: the gripper opens), so
  // the object's goal is planned as for an empty hand: a pick of the object where it now is.
  ctx.holding = gripper_.holding() && place;
  ctx.placed = gripper_.placed();
  ev.tau_anchor = ctx.tau_anchor;
  // A place point planned while the pick is still ahead: its base route starts where the base stands for the pick.
  if (place && encoded_pick_base_valid_ && !gripper_.holding() && !gripper_.placed() &&
      encoded_object_tau_ > ctx.tau_anchor) {
    ctx.route_from_given = true;
    ctx.route_from_base = encoded_pick_base_;
    ctx.route_from_tau = encoded_object_tau_;
  }
  PlannedGoal plan;
  GoalRefusal refusal = GoalRefusal::kNone;
  const Status ps = plan_goal(obs, ctx, config_, task_, place ? encoded_place_ : encoded_object_, *mkmp_, placement_,
                              plan, &refusal, &routes_, &pick_placement_);
  ev.goal_id = plan.goal.id;
  ev.pick = plan.pick;
  ev.novelty = plan.novelty;
  ev.base_preference = plan.base_preference;
  if (ps != Status::kOk) {
    ev.status = ps;
    ev.refusal = refusal;
    ev.placement = plan.placement;
    out.faults.target_refused = true;
    ++counters_.refused;
    return;
  }
  ev.changed = plan.changed;
  ev.tau_via = plan.goal.t_via;
  ev.velocity = plan.velocity;
  ev.base_pose = plan.goal.base_pose;
  ev.base_moved = plan.base_moved;
  ev.route_corners = plan.route_corners;
  ev.route_length = plan.route_length;
  ev.outside_demos = plan.outside_demos;
  if (plan.changed) {
    ReferenceSample before{}, after{};
    const bool measure = port_->synchronous() && port_->sample(ctx.tau_anchor, before) == Status::kOk;
    kmp::GoalResult result;
    const Status us = port_->update(ctx.tau_anchor, plan.goal, &result);
    ev.status = us;
    if (us != Status::kOk) {
      ev.refusal = GoalRefusal::kUpdateFailed;
      out.faults.update_failed = true;
      ++counters_.refused;
      return;
    }
    ++counters_.updates;
    // The goal's due point replaces the one its goal id had (a goal the person did not time has none; the skill's
    // re-plan of the place at the same reference time keeps the person's).
    const DuePoint& had = schedule_.due(plan.goal.id);
    if (plan.due_given) {
      schedule_.set(plan.goal.id, plan.due, plan.goal.t_via);
    } else if (!(tau_via_given > 0.0 && had.set && had.tau == plan.goal.t_via)) {
      schedule_.clear(plan.goal.id);
    }
    ev.due = schedule_.time_at(in.now, tau_, plan.goal.t_via);
    // The window this goal had fades out from the anchor (the T-KMP is pinned there, not the overlay).
    overlays_[place ? 1 : 0].replace(ctx.tau_anchor, plan.routed ? &plan.route : nullptr, kRouteBlend);
    counters_.route_windows_dropped = overlays_[0].dropped() + overlays_[1].dropped();  // replace() is where they drop
    // A reaching skill arrives and stays: the clock comes to rest at a reach's via time until the next goal
    // (reference_clock.hpp); a grasping skill passes a reach at rest and goes on with its task.
    hold_tau_ = (!config_.grasp && !place && !plan.pick) ? plan.goal.t_via : ReferenceClock::kNoHold;
    if (measure && port_->sample(ctx.tau_anchor, after) == Status::kOk) {
      ev.jump_position = (after.ee_position - before.ee_position).norm();
      ev.jump_velocity = (after.ee_velocity - before.ee_velocity).norm() * clock_.rate();
    }
  }
  if (place) {
    encoded_place_ = ev.target;
    if (plan.changed) {
      encoded_place_tau_ = plan.goal.t_via;
      encoded_place_base_ = plan.goal.base_pose;
    }
    gripper_.set_place_point(ev.target);
  } else {
    encoded_object_ = ev.target;
    if (plan.changed) encoded_object_tau_ = plan.goal.t_via;
    gripper_.set_object_goal(plan.pick, ev.target, encoded_object_tau_);
    const bool pick_moved = plan.pick && plan.changed;
    if (pick_moved) encoded_pick_base_ = plan.goal.base_pose;
    encoded_pick_base_valid_ = plan.pick && (plan.changed || encoded_pick_base_valid_);
    // A pick the skill timed later than the demonstration (the person took the object from the hand, or moved it
    // as the gripper closed) keeps the demonstrated pick-to-place interval: the place via-point moves with it. A
    // pick the person timed keeps the person's schedule.
    const double place_after = plan.goal.t_via + (task_.tau_place - task_.tau_pick);
    const bool place_known = encoded_place_ != kNothingEncoded;  // no place asked for yet: none to move
    if (plan.pick && plan.changed && obs.via_time == 0 && place_known && place_after > encoded_place_tau_) {
      pending_place_tau_ = place_after;
    }
    // The place's base route starts at the pick's pose: the place is planned again when the pick moved and the
    // place has a route window, or now needs one (the straight way from the new pick pose crosses a table).
    if (pick_moved && place_known && pending_place_tau_ < 0.0 && encoded_place_tau_ > plan.goal.t_via) {
      world::BaseRoute r;
      const bool needs = routes_.plan(encoded_pick_base_.head<2>(), encoded_place_base_.head<2>(), config_.obstacles,
                                      r) != Status::kOk ||
                         r.count > 0;
      if (needs || overlays_[1].armed() || overlays_[1].active()) pending_place_tau_ = encoded_place_tau_;
    }
  }
}

void Skill::update(const SkillInput& in, SkillOutput& out) noexcept {
  if (!started_) return;
  // 5. Algorithm 1 for a new target, anchored at the next tick's reference time.
  if (in.have_target) take_target(in, out);
  if (pending_place_tau_ >= 0.0 && !out.goal_event && port_->idle()) {  // never supersede the pick's update
    // The moved place via-point (apply_target), as a place observation at its reference time.
    hal::TargetObservation moved{};
    moved.timestamp = in.now;
    moved.sequence = place_sequence_;
    moved.x = encoded_place_.x();
    moved.y = encoded_place_.y();
    moved.z = encoded_place_.z();
    moved.valid = 1;
    moved.role = static_cast<std::uint8_t>(hal::TargetRole::kPlace);
    moved.intent = static_cast<std::uint8_t>(hal::TargetIntent::kDefault);
    const double tau_via = pending_place_tau_;
    pending_place_tau_ = -1.0;
    apply_target(moved, in, out, tau_via);
  }
  out.holding = gripper_.holding();
  // 6. The next tick's reference time.
  tau_ += clock_.rate() * kControlPeriodS;
  if (tau_ > hold_tau_) tau_ = hold_tau_;  // rounding at the end of the braking curve
}

}  // namespace wbl::skill
