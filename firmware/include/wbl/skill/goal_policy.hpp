#pragma once
/// @file goal_policy.hpp
/// Which T-KMP goal a perceived target means (the rules the skill applies before Algorithm 1 steps 2-5):
///  - where: a target outside the skill's workspace (skill_workspace(SkillConfig::obstacles): the room the walls
///    enclose, within the model plausibility bounds; skill_config.hpp) is refused at once (kOutOfDomain,
///    kOutsideWorkspace), the same box the controller holds every reference sample to;
///  - goal ids: the object has goal 0, the place point goal 1; a later target of the same role replaces the
///    earlier one's via-point (ReactiveReference: one via-point per goal id);
///  - "changed" (Algorithm 1 step 1): a target within kUnchangedTolerance of the point the reference already
///    encodes (the demonstrated pick point A / place point B, or the last goal of that role), with no via time
///    asked for, makes no update;
///  - intent: an object is picked when the person asks for a pick, or by default when the skill grasps
///    (SkillConfig::grasp), holds nothing and has not placed the object yet (after the place the task is done: a
///    moved object is reached, not carried off again); otherwise it is reached. A pick asked of a reaching skill is
///    refused;
///  - via time: the time the observation asks for (on the observation's clock), mapped to reference time by the
///    clock's schedule (clock_schedule.hpp: a timed pick or place keeps its learned phase, due at the person's time;
///    a timed reach past the span end comes to kReachSpanEndMargin before it, due at the person's time; a time
///    that would slow the clock below kMinScheduleRate is refused), else the learned phase: the
///    demonstrated pick time for a pick (when it is at least kMinPickLead ahead; a pick moved later is timed like
///    a reach, and refused when the demonstrated pick-to-place interval after it would pass the span end), the
///    demonstrated place time for the place point, and for a reach the
///    later of now + kMinReachLead and the time a kAutoReachSpeed approach would take, capped at now +
///    kMaxReachLead, and no later than
///    kReachSpanEndMargin before the span end while that still leaves kMinReachLead (the governed clock keeps
///    the faster approach within the speed caps); a via time in the past or outside the T-KMP span is refused
///    (never clamped silently);
///  - pick velocity: the demonstrated contact velocity [m/s] in run time, given to the T-KMP as d p / d tau =
///    v / r, r the schedule's rate at the via time (the reference plays at r there, so the robot passes at v in run
///    time); a reach arrives at
///    rest (velocity 0 at its via-point), a place point leaves the velocity free;
///  - base pose: the M-KMP pose for the target (Algorithm 1 step 2) is the preference; the base goes to the nearest
///    pose whose footprint clears every obstacle by SkillConfig::base_clearance and from which the target lies in
///    the arm's reach shell, in front of the arm (wbl/world/base_placement.hpp). A target for which no such pose
///    exists is refused before anything moves (kOutOfDomain, with the placement's reason), and so is a target
///    whose placed pose, or the target itself, lies beyond a wall as seen from the robot (the straight line from
///    the measured base to the placed pose, or from there to the target, crosses a wall: wall_crossing.hpp);
///  - base settle: for a pick or a place point whose placed base pose lies more than kBaseSettleMoved from the
///    M-KMP pose, with its via time at least kBaseSettleMinLead ahead, the base is asked to stand at the placed
///    pose from kBaseSettleLead before the via time (Goal::base_settle); reaches never settle;
///  - base route: when the straight way from where the base comes from (the measured base; for a place point planned
///    while a pick is still ahead, the pick's placed pose) to the placed pose would cross a table, the base goes
///    around it (wbl/world/base_route.hpp, at most kBaseRouteCapacity corners; none: refused, kNoRoute). A routed
///    goal, and any goal that settles, gets a route window (route_overlay.hpp; a straight one when nothing is in
///    the way) that ends at the goal's settle time (a routed pick or place always settles when its via time leaves
///    the lead for it; otherwise kRouteFinalLead before the via time), with the hand held kRouteSettleLift above
///    the target there (the settle via-point holds it, Goal::settle_hand), and opens at the route's origin time,
///    where the T-KMP is pinned (the update's anchor; for a place route, the pick's via-point); the governed clock
///    keeps the base within its speed cap when the window is short;
///  - how far the target lies outside the demonstrations (eq. 4's M-KMP variance, normalised: 0 on them, 1 where
///    they carry no information) is reported with the goal.
#include <cstdint>

#include "wbl/hal/messages.hpp"
#include "wbl/kmp/kmp.hpp"
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/skill/clock_schedule.hpp"
#include "wbl/skill/route_overlay.hpp"
#include "wbl/skill/skill_config.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"
#include "wbl/world/base_placement.hpp"
#include "wbl/world/base_route.hpp"

namespace wbl::skill {

inline constexpr int kObjectGoalId = 0;
inline constexpr int kPlaceGoalId = 1;
inline constexpr double kUnchangedTolerance = 0.005;  ///< [m] target moves smaller than this are not changes
// Automatic reach via times are short on purpose: a via-point much more than a T-KMP kernel length (2 s) after the
// update's anchor lets the reference fall back to the demonstration in between and swing out to the target late;
// the governed reference clock keeps the shorter approach within the speed caps.
inline constexpr double kMinReachLead = 1.5;    ///< [s] run time: automatic reach via time at least this far
inline constexpr double kAutoReachSpeed = 0.5;  ///< [m/s] automatic reach via time: distance / this speed
/// [s] run time: ... but at most the T-KMP kernel length ahead (SkillConfig's 2 s default), so that the reference
/// goes to the target instead of falling back to the demonstration first; the governed clock keeps a longer
/// distance within the speed caps
inline constexpr double kMaxReachLead = 2.0;
/// [s] run time: a moved pick keeps the demonstrated pick time only if that is at least this far ahead (an object
/// nudged as the gripper closes cannot be reached in the few ticks left; the pick is then timed like a reach)
inline constexpr double kMinPickLead = 0.5;
/// [s] reference time: an automatic reach via time is at least this far before the span end (a via-point closer to
/// the end makes the KMP overshoot: its kernel has no data beyond the end to hold the reference)
inline constexpr double kReachSpanEndMargin = 1.0;
/// [m] placement metric (base_placement.hpp): a placed base pose this far from the M-KMP's (the demonstrations')
/// pose for the target means the demonstrated base motion around the goal does not fit it (it may swing the
/// footprint into the table the placement kept it clear of): the base then settles at the placed pose
/// kBaseSettleLead before the via time and the arm makes the last approach from a standing base
inline constexpr double kBaseSettleMoved = 0.15;
inline constexpr double kBaseSettleLead = 1.5;  ///< [s] reference time (Goal::base_settle)
/// [s] reference time: a settle is asked for only when the via time is at least this far after the update's anchor
inline constexpr double kBaseSettleMinLead = 2.0 * kBaseSettleLead;

/// [m] a pick's base pose keeps the target this far inside the reach shell's outer radius (wrist_max): at full
/// stretch the arm cannot carry the hand on at the demonstrated contact velocity through the grasp
inline constexpr double kPickReachMargin = 0.03;
/// [rad] the base is placed with the target at most this far off the arm's forward direction (the shell accepts
/// +-90 deg, world/arm_reach.hpp): at the cone's edge joint 1 stands near +-90 deg, and the next target's approach
/// winds the arm into its joint 5/6 limits, where the velocity-level hierarchy holds it (a strict level 1 cannot
/// leave a limit that blocks it)
inline constexpr double kPlacementCone = 1.0471975511965976;  // 60 deg
/// [m] placement metric (base_placement.hpp): a reach that moves the base this far from where it stands gets a
/// route window (goal_policy.cpp)
inline constexpr double kReachWindowMoved = 0.3;
inline constexpr double kRouteFinalLead = 1.0;  ///< [s] reference time: window end before an unsettled via time
inline constexpr double kRouteHandLift = 0.2;   ///< [m] carried hand height above the highest table top
inline constexpr double kRouteBlend = 1.0;      ///< [s] reference time: RouteWindow::blend
/// [m] a routed goal's settle via-point holds the hand this far above the target (Goal::settle_hand)
inline constexpr double kRouteSettleLift = 0.08;

/// What the demonstrations say about the task (model metadata), in reference time.
struct TaskKnowledge {
  Vec3 pick_position = Vec3::Zero();      ///< [m] W, demonstrated pick point A
  Vec3 place_position = Vec3::Zero();     ///< [m] W, demonstrated place point B
  Vec3 contact_velocity = Vec3::Zero();   ///< [m/s] W, demonstrated EE velocity at the pick
  double tau_pick = 0.0;                  ///< [s] T-KMP time of the demonstrated pick
  double tau_place = 0.0;                 ///< [s] T-KMP time of the demonstrated place
  double tau_begin = 0.0, tau_end = 0.0;  ///< [s] T-KMP span
};

/// Why a target was not turned into a goal (GoalEvent::refusal).
enum class GoalRefusal : std::uint8_t {
  kNone = 0,
  kNonFinite,       ///< NaN/Inf in the observation
  kBadRole,         ///< role or intent not one of the enumerators
  kPickNotInSkill,  ///< a pick asked of a reaching skill (SkillConfig::grasp off)
  kViaInPast,       ///< the requested via time is not after the update's anchor
  kViaOutsideSpan,  ///< the via time maps outside the T-KMP span
  kMkmpFailed,      ///< the M-KMP could not give a base pose
  kUnreachable,     ///< no base pose clears the obstacles with the target in reach (PlannedGoal::placement says why)
  kUpdateFailed,    ///< the T-KMP update failed (status in the event); the previous reference stays
  /// the target lies outside the skill's workspace (skill_workspace(SkillConfig::obstacles), skill_config.hpp);
  /// checked right after kNonFinite (appended last: the other values keep their numbers)
  kOutsideWorkspace,
};

[[nodiscard]] constexpr const char* to_string(GoalRefusal r) noexcept {
  switch (r) {
    case GoalRefusal::kNone: return "none";
    case GoalRefusal::kNonFinite: return "non-finite target";
    case GoalRefusal::kBadRole: return "unknown role or intent";
    case GoalRefusal::kPickNotInSkill: return "pick asked of a reaching skill";
    case GoalRefusal::kViaInPast: return "via time not in the future";
    case GoalRefusal::kViaOutsideSpan: return "via time outside the learned span";
    case GoalRefusal::kMkmpFailed: return "no base pose from the M-KMP";
    case GoalRefusal::kUnreachable: return "unreachable";
    case GoalRefusal::kUpdateFailed: return "T-KMP update failed";
    case GoalRefusal::kOutsideWorkspace: return "target outside the workspace";
  }
  return "unknown";
}

/// The situation a target arrives in.
struct GoalContext {
  hal::TimeUs now = 0;                  ///< [us] this tick
  double tau_now = 0.0;                 ///< [s] reference time of this tick (observation times map from here)
  double tau_anchor = 0.0;              ///< [s] reference time at which an update takes over (the next tick's)
  double time_rate = 1.0;               ///< [-] d tau / d t
  Vec3 ee_position = Vec3::Zero();      ///< [m] W, measured EE
  BaseVec base_pose = BaseVec::Zero();  ///< [m, m, rad] W, measured base
  bool holding = false;                 ///< the gripper holds the object
  bool placed = false;                  ///< the skill has placed the object (its pick-and-place is done)
  /// Where a base route starts (base_route.hpp): false: the measured base at tau_anchor; true: the fields below
  /// (the skill sets them for a place point planned while its pick is still ahead).
  bool route_from_given = false;
  BaseVec route_from_base = BaseVec::Zero();  ///< [m, m, rad] W
  double route_from_tau = 0.0;                ///< [s] reference time
  /// The clock's schedule (due points of the goals the person timed); nullptr: the clock plays at time_rate.
  const ClockSchedule* schedule = nullptr;
  /// [s] > 0: the via time is already in reference time (the skill's own re-plan of the place point); the
  /// observation's via_time is not used.
  double tau_via_given = -1.0;
};

/// A planned goal.
struct PlannedGoal {
  bool changed = false;          ///< false: the reference already encodes this target, no update needed
  bool pick = false;             ///< object goal that closes the gripper
  kmp::Goal goal{};              ///< for ReferencePort::update (base pose given)
  Vec3 velocity = Vec3::Zero();  ///< [m/s] W, run-time EE velocity requested at the via-point (pick only)
  bool outside_demos = false;    ///< the M-KMP input lies outside its reference bounding box (prior used)
  double novelty = 0.0;          ///< [0, 1] the target's distance from the demonstrations (normalised eq. 4 variance)
  BaseVec base_preference = BaseVec::Zero();                         ///< the M-KMP pose [m, m, rad] before placement
  world::PlacementReason placement = world::PlacementReason::kNone;  ///< why the target is unreachable
  double base_moved = 0.0;  ///< [m] placement's metric distance from the M-KMP pose
  bool routed = false;      ///< the base goes around a table: `route` is the window (route_overlay.hpp)
  RouteWindow route{};
  int route_corners = 0;      ///< of the route planned from the route's origin
  double route_length = 0.0;  ///< [m] of that route
  /// The goal's due point for the clock's schedule (clock_schedule.hpp): (due, goal.t_via); false: none.
  bool due_given = false;
  hal::TimeUs due = 0;  ///< [us] run time
};

/// Plans the goal for `obs` (see the file comment); `routes` (configured) plans base routes, nullptr: none;
/// `pick_placement` (configured), if given, places the base for picks (a shell kPickReachMargin inside the other:
/// the hand still moves on at the contact velocity after the via time), nullptr: `placement` does. `encoded` is the
/// point the reference already encodes for the observation's role. kOk (goal planned or unchanged), or kInvalidArgument
/// / kOutOfDomain / the M-KMP's status with *refusal set; the goal is not written (for kUnreachable, out.placement,
/// out.base_preference and out.novelty say why).
[[nodiscard]] Status plan_goal(const hal::TargetObservation& obs, const GoalContext& ctx, const SkillConfig& config,
                               const TaskKnowledge& task, const Vec3& encoded, const kmp::Mkmp& mkmp,
                               world::BasePlacement& placement, PlannedGoal& out, GoalRefusal* refusal,
                               world::BaseRoutePlanner* routes = nullptr,
                               world::BasePlacement* pick_placement = nullptr) noexcept;

}  // namespace wbl::skill
