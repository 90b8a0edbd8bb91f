#include "wbl/skill/goal_policy.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/world/demonstration_novelty.hpp"
#include "wbl/world/wall_crossing.hpp"

namespace wbl::skill {
namespace {

/// [m] the base placement's metric (base_placement.hpp, its default yaw weight) between two base poses.
[[nodiscard]] double base_distance(const BaseVec& a, const BaseVec& b) noexcept {
  const double yaw =
      world::BasePlacementConfig{}.yaw_weight * std::remainder(a.z() - b.z(), 2.0 * kinematics::panda::kPi);
  return std::sqrt((a.x() - b.x()) * (a.x() - b.x()) + (a.y() - b.y()) * (a.y() - b.y()) + yaw * yaw);
}

/// [-] d tau / d t where the reference clock passes tau_via: the schedule's rate there (with the goal's own due
/// point, if it sets one), the nominal rate without a schedule.
[[nodiscard]] double rate_at_via(const GoalContext& ctx, const PlannedGoal& g, double tau_via) noexcept {
  if (ctx.schedule == nullptr) return ctx.time_rate;
  ClockSchedule with = *ctx.schedule;
  if (g.due_given) with.set(g.goal.id, g.due, tau_via);
  return with.rate_at_tau(ctx.now, ctx.tau_now, tau_via);
}

/// The reference time of a goal the person timed (clock_schedule.hpp): the learned phase for a pick or a place,
/// due at the person's time, when the schedule reaches that phase no earlier than the person's time; a reach whose
/// time maps past kReachSpanEndMargin before the span end comes to that margin, due at the person's time; else the
/// schedule's reference time at the person's time. kOutOfDomain with tau_via <= 0 for a time in the past, > 0 for
/// one the learned span cannot be slowed to (kMinScheduleRate) or that breaks the order of the other due point.
[[nodiscard]] Status timed_via(const hal::TargetObservation& obs, const GoalContext& ctx, const TaskKnowledge& task,
                               bool pick, bool place, double& tau_via, PlannedGoal& g) noexcept {
  tau_via = 0.0;
  if (!(obs.via_time > ctx.now)) return Status::kOutOfDomain;
  const double ahead = (static_cast<double>(obs.via_time) - static_cast<double>(ctx.now)) * 1e-6;  // [s] run time
  if (ctx.schedule == nullptr) {
    tau_via = ctx.tau_now + ctx.time_rate * ahead;
    return Status::kOk;
  }
  const double scheduled = ctx.schedule->tau_at(ctx.now, ctx.tau_now, obs.via_time);
  const double phase = pick ? task.tau_pick : place ? task.tau_place : -1.0;
  double due_tau = -1.0;
  if (phase >= 0.0 && phase < scheduled && phase - ctx.tau_anchor >= ctx.time_rate * kMinPickLead) {
    due_tau = phase;
  } else if (!pick && !place && scheduled > task.tau_end - kReachSpanEndMargin) {
    due_tau = task.tau_end - kReachSpanEndMargin;
  }
  if (due_tau < 0.0) {
    tau_via = scheduled;
    return Status::kOk;
  }
  tau_via = due_tau;
  if (!(due_tau > ctx.tau_anchor)) return Status::kOutOfDomain;
  if ((due_tau - ctx.tau_now) / ahead < kMinScheduleRate) return Status::kOutOfDomain;
  const int slot = place ? kPlaceGoalId : kObjectGoalId;
  if (!ctx.schedule->keeps_order(slot, obs.via_time, due_tau)) return Status::kOutOfDomain;
  g.due_given = true;
  g.due = obs.via_time;
  return Status::kOk;
}

}  // namespace

Status plan_goal(const hal::TargetObservation& obs, const GoalContext& ctx, const SkillConfig& config,
                 const TaskKnowledge& task, const Vec3& encoded, const kmp::Mkmp& mkmp, world::BasePlacement& placement,
                 PlannedGoal& out, GoalRefusal* refusal, world::BaseRoutePlanner* routes,
                 world::BasePlacement* pick_placement) noexcept {
  auto refuse = [refusal](Status s, GoalRefusal r) noexcept {
    if (refusal != nullptr) *refusal = r;
    return s;
  };
  if (refusal != nullptr) *refusal = GoalRefusal::kNone;
  const Vec3 target(obs.x, obs.y, obs.z);
  if (!target.allFinite()) return refuse(Status::kInvalidArgument, GoalRefusal::kNonFinite);
  // Where the robot may go: the same box the controller holds every reference sample to (Skill::init).
  if (!control::contains_ee(skill_workspace(config.obstacles), target)) {
    return refuse(Status::kOutOfDomain, GoalRefusal::kOutsideWorkspace);
  }
  const auto role = static_cast<hal::TargetRole>(obs.role);
  const auto intent = static_cast<hal::TargetIntent>(obs.intent);
  if ((role != hal::TargetRole::kObject && role != hal::TargetRole::kPlace) ||
      (intent != hal::TargetIntent::kDefault && intent != hal::TargetIntent::kReach &&
       intent != hal::TargetIntent::kPick)) {
    return refuse(Status::kInvalidArgument, GoalRefusal::kBadRole);
  }
  PlannedGoal g{};
  if (role == hal::TargetRole::kObject) {
    if (intent == hal::TargetIntent::kPick && !config.grasp) {
      return refuse(Status::kInvalidArgument, GoalRefusal::kPickNotInSkill);
    }
    g.pick = intent == hal::TargetIntent::kPick ||
             (intent == hal::TargetIntent::kDefault && config.grasp && !ctx.holding && !ctx.placed);
  }
  // Algorithm 1 step 1: has the desired EE position changed from what the reference encodes (or is it asked for
  // at a given time)?
  g.changed = (target - encoded).norm() > kUnchangedTolerance || obs.via_time != 0 || ctx.tau_via_given > 0.0;
  g.goal.id = role == hal::TargetRole::kObject ? kObjectGoalId : kPlaceGoalId;
  g.goal.ee_position = target;
  if (!g.changed) {
    out = g;
    return Status::kOk;
  }

  // Via time in reference time.
  double tau_via = 0.0;
  if (ctx.tau_via_given > 0.0) {
    tau_via = ctx.tau_via_given;  // the skill's own re-plan, already in reference time
  } else if (obs.via_time != 0) {
    const Status ts = timed_via(obs, ctx, task, g.pick, role == hal::TargetRole::kPlace, tau_via, g);
    if (ts != Status::kOk) return refuse(ts, tau_via > 0.0 ? GoalRefusal::kViaOutsideSpan : GoalRefusal::kViaInPast);
  } else if (role == hal::TargetRole::kPlace) {
    tau_via = task.tau_place;
  } else if (g.pick && task.tau_pick - ctx.tau_anchor >= ctx.time_rate * kMinPickLead) {
    tau_via = task.tau_pick;
  } else {
    const double lead = std::clamp((target - ctx.ee_position).norm() / kAutoReachSpeed, kMinReachLead, kMaxReachLead);
    tau_via = ctx.tau_now + ctx.time_rate * lead;
    // Late in the span the automatic via time comes forward to kReachSpanEndMargin before the span end (the
    // governed clock keeps the faster approach within the speed caps), as long as that leaves kMinReachLead of
    // run time at the nominal rate; otherwise it stays, and a via time past the span end is refused below.
    const double latest = task.tau_end - kReachSpanEndMargin;
    if (tau_via > latest && latest - ctx.tau_now >= ctx.time_rate * kMinReachLead) tau_via = latest;
  }
  if (!(tau_via > ctx.tau_anchor)) return refuse(Status::kOutOfDomain, GoalRefusal::kViaInPast);
  if (tau_via < task.tau_begin || tau_via > task.tau_end) {
    return refuse(Status::kOutOfDomain, GoalRefusal::kViaOutsideSpan);
  }
  // A pick the skill times later than the demonstrated one needs the demonstrated pick-to-place interval after it
  // (the skill then moves the place via-point, skill.cpp): without it the object would be carried to the span end.
  if (g.pick && obs.via_time == 0 && tau_via > task.tau_pick &&
      tau_via + (task.tau_place - task.tau_pick) > task.tau_end) {
    return refuse(Status::kOutOfDomain, GoalRefusal::kViaOutsideSpan);
  }
  g.goal.t_via = tau_via;
  if (g.pick) {
    g.velocity = task.contact_velocity;
    g.goal.velocity = kmp::GoalVelocity::kGiven;
    g.goal.ee_velocity = task.contact_velocity / rate_at_via(ctx, g, tau_via);  // d p / d tau
  } else if (role == hal::TargetRole::kObject) {
    // A reach arrives: the EE is at rest at the via-point, not flown through at whatever speed the adapted
    // reference has there.
    g.goal.velocity = kmp::GoalVelocity::kGiven;
    g.goal.ee_velocity.setZero();
  }

  // Algorithm 1 step 2: the base pose for the new EE target (the preference), then the nearest feasible pose.
  MkmpOutput base;
  kmp::QueryInfo info;
  const Status ms = mkmp.predict_mean(target, base, &info);
  if (ms != Status::kOk) return refuse(ms, GoalRefusal::kMkmpFailed);
  g.base_preference = base;
  g.outside_demos = info.outside_span;
  (void)world::demonstration_novelty(mkmp, target, g.novelty);  // a status message only: 0 if it cannot say
  // A preference on the far side of a wall from the target (the M-KMP extrapolates beyond the room) would lead the
  // placement to a clear pose outside the room: search from the target's own floor point instead.
  BaseVec search_from = base;
  if (world::crosses_a_wall(target.head<2>(), base.head<2>(), config.obstacles)) {
    search_from.head<2>() = target.head<2>();
  }
  // Unreachable: the caller reports why (the placement's reason, the preference, the novelty).
  auto unreachable = [&](Status s, world::PlacementReason reason) noexcept {
    out.placement = reason;
    out.base_preference = base;
    out.novelty = g.novelty;
    return refuse(s, GoalRefusal::kUnreachable);
  };
  world::PlacementResult placed;
  world::BasePlacement& placer = g.pick && pick_placement != nullptr ? *pick_placement : placement;
  const Status pst = placer.place(search_from, target, config.obstacles, placed);
  if (pst != Status::kOk) return unreachable(pst, placed.reason);
  const world::Vec2 here = ctx.base_pose.head<2>(), there = placed.pose.head<2>(), goal = target.head<2>();
  if (world::crosses_a_wall(here, there, config.obstacles) || world::crosses_a_wall(there, goal, config.obstacles)) {
    return unreachable(Status::kOutOfDomain, world::PlacementReason::kBeyondAWall);
  }
  g.goal.base_given = true;
  g.goal.base_pose = placed.pose;
  g.base_moved = placed.distance;
  // Only a pick or a place, and only with the time to get there first: a reach is a short, direct approach (its
  // via time is at most kMaxReachLead ahead), and a settle point too soon after now would rush the base.
  const bool settle_goal = g.pick || role == hal::TargetRole::kPlace;
  // The way there (base_route.hpp): from the route's origin around the tables the straight line would cross.
  const BaseVec from_base = ctx.route_from_given ? ctx.route_from_base : ctx.base_pose;
  world::BaseRoute route;
  if (routes != nullptr) {
    const Status rs = routes->plan(from_base.head<2>(), placed.pose.head<2>(), config.obstacles, route);
    if (rs != Status::kOk) return unreachable(rs, world::PlacementReason::kNoRoute);
  }
  if (settle_goal && (placed.distance > kBaseSettleMoved || route.count > 0) &&
      tau_via - ctx.tau_anchor >= kBaseSettleMinLead) {
    g.goal.base_settle = kBaseSettleLead;
  }
  // A reach whose base turns or moves far from where it stands: the T-KMP's EE and base channels, adapted to
  // their via-points separately, reach them on different schedules (the base overtakes the hand or lags it by
  // tens of cm), and the arm in between is wound towards its joint limits. Its window carries the hand in the
  // base's frame for the whole approach instead (route_overlay.hpp), from rest to rest at the via time.
  const bool reach_window = !settle_goal && base_distance(ctx.base_pose, placed.pose) > kReachWindowMoved;
  // A goal the base must settle at, or go around a table for, gets a route window: the T-KMP's own base motion
  // towards a pose this far from the demonstrations swings off the straight way (route_overlay.hpp).
  if (route.count > 0 || g.goal.base_settle > 0.0 || reach_window) {
    const double from_tau = ctx.route_from_given ? std::max(ctx.route_from_tau, ctx.tau_anchor) : ctx.tau_anchor;
    RouteWindow& w = g.route;
    // The window opens where the T-KMP is pinned: at the update's anchor, or at the pick a place route starts from.
    w.tau_begin = from_tau;
    if (settle_goal) {
      w.tau_end = g.goal.base_settle > 0.0 ? tau_via - g.goal.base_settle : tau_via - kRouteFinalLead;
      if (!(w.tau_end > w.tau_begin)) return unreachable(Status::kOutOfDomain, world::PlacementReason::kNoRoute);
      w.goal_base = placed.pose;
      // The hand ends the route above the target, where the settle via-point holds it (when the goal settles).
      const Vec3 above = target + Vec3(0.0, 0.0, kRouteSettleLift);
      if (g.goal.base_settle > 0.0) {
        g.goal.settle_hand = true;
        g.goal.settle_ee_position = above;
      }
      w.goal_hand_offset = hand_offset(placed.pose, above);
      w.carry_height = above.z();
      for (int i = 0; i < config.obstacles.count; ++i) {
        const world::Obstacle& o = config.obstacles.boxes[to_index(i)];
        if (o.kind == world::ObstacleKind::kTable) w.carry_height = std::max(w.carry_height, o.top_z + kRouteHandLift);
      }
      w.blend = kRouteBlend;
      w.tau_hold = tau_via;
    } else {
      // A reach: the route ends at the via-point itself, at rest, where the T-KMP is pinned too; no blends (the
      // window starts where the anchor pins the T-KMP, and a reach starts from the rest of the previous one).
      w.tau_end = tau_via;
      if (!(w.tau_end > w.tau_begin)) return unreachable(Status::kOutOfDomain, world::PlacementReason::kNoRoute);
      w.goal_base = placed.pose;
      w.goal_hand_offset = hand_offset(placed.pose, target);
      w.carry_height = 0.0;  // no lift: the hand's height goes straight from where it is to the target's
      w.blend = 0.0;
      w.tau_hold = 0.0;
    }
    g.routed = true;
    g.route_corners = route.count;
    g.route_length = route.length;
  }
  out = g;
  return Status::kOk;
}

}  // namespace wbl::skill
