#include "wbl/kmp/reactive_reference.hpp"

#include <cmath>

#include "wbl/index.hpp"

namespace wbl::kmp {

namespace {

constexpr ObservedMask kPosBits = 0x7u << tkmp_index::kPos;
constexpr ObservedMask kVelBits = 0x7u << tkmp_index::kVel;
constexpr ObservedMask kBaseBits = 0x7u << tkmp_index::kBase;

[[nodiscard]] bool positive_finite(double v) noexcept { return std::isfinite(v) && v > 0.0; }

[[nodiscard]] bool finite3(const Vec3& v) noexcept {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

/// Diagonal via covariance for the [p, v, b] layout.
[[nodiscard]] TkmpCov diag_cov(double var_p, double var_v, double var_b) noexcept {
  TkmpCov c = TkmpCov::Zero();
  for (int i = 0; i < 3; ++i) {
    c.coeffRef(tkmp_index::kPos + i, tkmp_index::kPos + i) = var_p;
    c.coeffRef(tkmp_index::kVel + i, tkmp_index::kVel + i) = var_v;
    c.coeffRef(tkmp_index::kBase + i, tkmp_index::kBase + i) = var_b;
  }
  return c;
}

}  // namespace

Status ReactiveReference::init(const Config& config, Tkmp& tkmp, const Mkmp& mkmp) noexcept {
  if (!positive_finite(config.pass_variance_position) || !positive_finite(config.pass_variance_velocity) ||
      !positive_finite(config.pass_variance_base) || !positive_finite(config.anchor_variance_position) ||
      !positive_finite(config.anchor_variance_velocity) || !positive_finite(config.anchor_variance_base) ||
      !std::isfinite(config.anchor_min_separation) || !(config.anchor_min_separation >= 0.0)) {
    return Status::kInvalidConfig;
  }
  if (!tkmp.initialized() || !mkmp.initialized()) return Status::kNotInitialized;
  config_ = config;
  tkmp_ = &tkmp;
  mkmp_ = &mkmp;
  tkmp_->clear_vias();
  start_via_ = kNoVia;
  anchor_via_ = kNoVia;
  goal_via_.fill(kNoVia);
  settle_via_.fill(kNoVia);
  return Status::kOk;
}

Status ReactiveReference::start(double t0, const Vec3& ee0, const BaseVec& base0, const Vec3& ee_velocity0) noexcept {
  if (tkmp_ == nullptr) return Status::kNotInitialized;
  if (!std::isfinite(t0) || !finite3(ee0) || !finite3(ee_velocity0) || !std::isfinite(base0.x()) ||
      !std::isfinite(base0.y()) || !std::isfinite(base0.z())) {
    return Status::kInvalidArgument;
  }
  if (t0 < tkmp_->input_min().coeff(0) || t0 > tkmp_->input_max().coeff(0)) return Status::kOutOfDomain;
  Tkmp::Via v;
  v.s.coeffRef(0) = t0;
  v.mu.segment<3>(tkmp_index::kPos) = ee0;
  v.mu.segment<3>(tkmp_index::kVel) = ee_velocity0;
  v.mu.segment<3>(tkmp_index::kBase) = base0;
  v.sigma = diag_cov(config_.pass_variance_position, config_.pass_variance_velocity, config_.pass_variance_base);
  v.observed = kPosBits | kBaseBits | (config_.start_pins_velocity ? kVelBits : 0u);
  // A start is a reset: all previous via-points go. Every argument was checked above, so the insertion can only
  // fail numerically (positive variances make S positive definite in exact arithmetic).
  tkmp_->clear_vias();
  start_via_ = kNoVia;
  anchor_via_ = kNoVia;
  goal_via_.fill(kNoVia);
  settle_via_.fill(kNoVia);
  return tkmp_->insert_via(v, &start_via_);
}

bool ReactiveReference::time_free(double t, ViaId ignore_a, ViaId ignore_b) const noexcept {
  if (t < tkmp_->input_min().coeff(0) || t > tkmp_->input_max().coeff(0)) return false;
  for (int i = 0; i < tkmp_->via_count(); ++i) {
    const ViaId id = tkmp_->via_id(i);
    if (id == ignore_a || id == ignore_b || id == anchor_via_) continue;
    Tkmp::Via v;
    if (tkmp_->get_via(id, v) != Status::kOk) continue;
    if (std::abs(v.s.coeff(0) - t) < config_.anchor_min_separation) return false;
  }
  return true;
}

bool ReactiveReference::anchor_allowed(double t_now, ViaId ignore_a, ViaId ignore_b) const noexcept {
  return config_.continuity_anchor && time_free(t_now, ignore_a, ignore_b);
}

Status ReactiveReference::make_anchor(double t_now, Tkmp::Via& via) const noexcept {
  Tkmp::Input s;
  s.coeffRef(0) = t_now;
  Tkmp::Output now;
  const Status st = tkmp_->predict_mean(s, now);
  if (st != Status::kOk) return st;
  via.s = s;
  via.mu = now;  // the reference the controller is tracking right now: p, v and base
  via.sigma =
      diag_cov(config_.anchor_variance_position, config_.anchor_variance_velocity, config_.anchor_variance_base);
  via.observed = kAllObserved;
  return Status::kOk;
}

Status ReactiveReference::commit(Tkmp::Edit* edits, int count, ViaId* ids) noexcept {
  const Status st = tkmp_->apply(edits, count, ids);
  if (st != Status::kOk) return st;
  // A kUpsert may have replaced another via-point at the same time: forget stale handles.
  Tkmp::Via tmp;
  auto refresh = [this, &tmp](ViaId& h) {
    if (h != kNoVia && tkmp_->get_via(h, tmp) != Status::kOk) h = kNoVia;
  };
  refresh(start_via_);
  refresh(anchor_via_);
  for (ViaId& g : goal_via_) refresh(g);
  for (ViaId& g : settle_via_) refresh(g);
  return Status::kOk;
}

Status ReactiveReference::set_goal(double t_now, const Goal& goal, GoalResult* result) noexcept {
  if (tkmp_ == nullptr) return Status::kNotInitialized;
  if (goal.id < 0 || goal.id >= kReactiveGoalCapacity) return Status::kInvalidArgument;
  if (!std::isfinite(t_now) || !std::isfinite(goal.t_via) || !finite3(goal.ee_position) || !finite3(goal.ee_velocity)) {
    return Status::kInvalidArgument;
  }
  if (goal.velocity != GoalVelocity::kDontCare && goal.velocity != GoalVelocity::kGiven) {
    return Status::kInvalidArgument;
  }
  if (goal.t_via < tkmp_->input_min().coeff(0) || goal.t_via > tkmp_->input_max().coeff(0)) {
    return Status::kOutOfDomain;
  }
  // Algorithm 1 step 2: base pose for the new EE target from the M-KMP (prior-backed outside the demos).
  MkmpOutput base;
  QueryInfo minfo;
  if (goal.base_given) {
    if (!goal.base_pose.allFinite()) return Status::kInvalidArgument;
    base = goal.base_pose;
    minfo.outside_span = false;
  } else {
    const Status ms = mkmp_->predict_mean(goal.ee_position, base, &minfo);
    if (ms != Status::kOk) return ms;
  }
  if (!std::isfinite(goal.base_settle) || goal.base_settle < 0.0 || !finite3(goal.settle_ee_position)) {
    return Status::kInvalidArgument;
  }
  const ViaId old = goal_via_[to_index(goal.id)];
  const ViaId old_settle = settle_via_[to_index(goal.id)];
  // Continuity at t_now, in the same atomic update. The goal's old settle via-point is handled first and the anchor
  // edit before the goal, so that neither kUpsert matches a via-point this update replaces (the anchor never meets
  // the old settle point, the goal never the old or the new anchor: anchor_min_separation).
  // The goal's previous via-point may sit at t_now itself (a reference clock resting at a reached target): then
  // a new anchor would land on it, so the anchor takes over its slot and the goal becomes a new via-point.
  bool old_at_now = false;
  if (old != kNoVia) {
    Tkmp::Via ov;
    old_at_now =
        tkmp_->get_via(old, ov) == Status::kOk && std::abs(ov.s.coeff(0) - t_now) < config_.anchor_min_separation;
  }
  Tkmp::Edit ae{};
  bool anchored = false;
  bool anchor_took_old = false;
  if (std::abs(goal.t_via - t_now) >= config_.anchor_min_separation && anchor_allowed(t_now, old, old_settle)) {
    const Status as = make_anchor(t_now, ae.via);
    if (as != Status::kOk) return as;
    if (anchor_via_ != kNoVia) {
      ae.kind = ViaEditKind::kReplace;
      ae.target = anchor_via_;
    } else if (old_at_now) {
      ae.kind = ViaEditKind::kReplace;
      ae.target = old;
      anchor_took_old = true;
    } else {
      ae.kind = ViaEditKind::kUpsert;
      ae.target = kNoVia;
    }
    anchored = true;
  }
  // Steps 3-4: the desired point and its covariance.
  Tkmp::Edit ge{};
  ge.kind = (old != kNoVia && !anchor_took_old) ? ViaEditKind::kReplace : ViaEditKind::kUpsert;
  ge.target = anchor_took_old ? kNoVia : old;
  ge.via.s.coeffRef(0) = goal.t_via;
  ge.via.mu.segment<3>(tkmp_index::kPos) = goal.ee_position;
  ge.via.mu.segment<3>(tkmp_index::kVel) = goal.ee_velocity;
  ge.via.mu.segment<3>(tkmp_index::kBase) = base;
  ge.via.sigma = diag_cov(config_.pass_variance_position, config_.pass_variance_velocity, config_.pass_variance_base);
  ge.via.observed = kPosBits | kBaseBits | (goal.velocity == GoalVelocity::kGiven ? kVelBits : 0u);
  // The base settle via-point (Goal::base_settle): replaced with the goal, or removed when this goal asks for none.
  // Settle points are optional: one that has no room is skipped, and a goal that needs room takes it from another
  // goal's settle point, so settle points never cost a goal its via-point.
  const double t_settle = goal.t_via - goal.base_settle;
  const int added = (anchored && ae.kind == ViaEditKind::kUpsert ? 1 : 0) + (ge.kind == ViaEditKind::kUpsert ? 1 : 0);
  const int without_settle = tkmp_->via_count() + added - (old_settle != kNoVia ? 1 : 0);
  const bool settle = goal.base_settle >= config_.anchor_min_separation &&
                      t_settle - t_now >= config_.anchor_min_separation && without_settle + 1 <= Tkmp::kViaCapacity &&
                      time_free(t_settle, old, old_settle);
  int evicted = -1;
  if (without_settle > Tkmp::kViaCapacity) {
    for (int k = 0; k < kReactiveGoalCapacity && evicted < 0; ++k)
      if (k != goal.id && settle_via_[to_index(k)] != kNoVia) evicted = k;
  }
  std::array<Tkmp::Edit, 4> edits{};
  int n = 0;
  if (evicted >= 0) {
    edits[0].kind = ViaEditKind::kRemove;
    edits[0].target = settle_via_[to_index(evicted)];
    ++n;
  }
  int settle_edit = -1;
  if (settle || old_settle != kNoVia) {
    settle_edit = n;
    Tkmp::Edit& se = edits[to_index(n++)];
    se.target = old_settle;
    if (settle) {
      se.kind = old_settle != kNoVia ? ViaEditKind::kReplace : ViaEditKind::kUpsert;
      se.via.s.coeffRef(0) = t_settle;
      se.via.mu.setZero();
      se.via.mu.segment<3>(tkmp_index::kBase) = base;
      se.via.sigma =
          diag_cov(config_.pass_variance_position, config_.pass_variance_velocity, config_.pass_variance_base);
      se.via.observed = kBaseBits;
      if (goal.settle_hand) {
        se.via.mu.segment<3>(tkmp_index::kPos) = goal.settle_ee_position;
        se.via.observed |= kPosBits;
      }
    } else {
      se.kind = ViaEditKind::kRemove;
    }
  }
  const int anchor_edit = anchored ? n : -1;
  if (anchored) edits[to_index(n++)] = ae;
  const int goal_edit = n;
  edits[to_index(n++)] = ge;
  // Step 5: re-solve (Schur update against the learned base system).
  std::array<ViaId, 4> ids{};
  const Status st = commit(edits.data(), n, ids.data());
  if (st != Status::kOk) return st;
  goal_via_[to_index(goal.id)] = ids[to_index(goal_edit)];
  settle_via_[to_index(goal.id)] = settle ? ids[to_index(settle_edit)] : kNoVia;
  if (evicted >= 0) settle_via_[to_index(evicted)] = kNoVia;
  if (anchored) anchor_via_ = ids[to_index(anchor_edit)];
  if (result != nullptr) {
    result->base_pose = base;
    result->base_outside_demos = minfo.outside_span;
    result->anchored = anchored;
    result->via = ids[to_index(goal_edit)];
    result->settled = settle;
  }
  return Status::kOk;
}

Status ReactiveReference::clear_goal(double t_now, int id) noexcept {
  if (tkmp_ == nullptr) return Status::kNotInitialized;
  if (id < 0 || id >= kReactiveGoalCapacity || !std::isfinite(t_now)) return Status::kInvalidArgument;
  const ViaId old = goal_via_[to_index(id)];
  if (old == kNoVia) return Status::kNotFound;
  const ViaId old_settle = settle_via_[to_index(id)];
  std::array<Tkmp::Edit, 3> edits{};
  int n = 0;
  edits[0].kind = ViaEditKind::kRemove;
  edits[0].target = old;
  ++n;
  if (old_settle != kNoVia) {
    edits[1].kind = ViaEditKind::kRemove;
    edits[1].target = old_settle;
    ++n;
  }
  int anchor_edit = -1;
  if (anchor_allowed(t_now, old, old_settle)) {
    Tkmp::Edit& ae = edits[to_index(n)];
    const Status as = make_anchor(t_now, ae.via);
    if (as != Status::kOk) return as;
    ae.kind = anchor_via_ != kNoVia ? ViaEditKind::kReplace : ViaEditKind::kUpsert;
    ae.target = anchor_via_;
    anchor_edit = n++;
  }
  std::array<ViaId, 3> ids{};
  const Status st = commit(edits.data(), n, ids.data());
  if (st != Status::kOk) return st;
  goal_via_[to_index(id)] = kNoVia;
  settle_via_[to_index(id)] = kNoVia;
  if (anchor_edit >= 0) anchor_via_ = ids[to_index(anchor_edit)];
  return Status::kOk;
}

Status ReactiveReference::sample(double t, ReferenceSample& out, QueryInfo* info) const noexcept {
  if (tkmp_ == nullptr) return Status::kNotInitialized;
  Tkmp::Input s;
  s.coeffRef(0) = t;
  Tkmp::Output xi;
  QueryInfo qi;
  const Status st = tkmp_->predict_mean(s, xi, &qi);
  if (st != Status::kOk) return st;
  out.t = t;
  out.ee_position = xi.segment<3>(tkmp_index::kPos);
  out.ee_velocity = qi.clamped ? Vec3::Zero() : Vec3(xi.segment<3>(tkmp_index::kVel));
  out.base_pose = xi.segment<3>(tkmp_index::kBase);
  if (info != nullptr) *info = qi;
  return Status::kOk;
}

bool ReactiveReference::goal_active(int id) const noexcept {
  if (tkmp_ == nullptr || id < 0 || id >= kReactiveGoalCapacity) return false;
  const ViaId h = goal_via_[to_index(id)];
  Tkmp::Via tmp;
  return h != kNoVia && tkmp_->get_via(h, tmp) == Status::kOk;
}

}  // namespace wbl::kmp
