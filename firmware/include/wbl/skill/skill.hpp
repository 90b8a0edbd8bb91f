#pragma once
/// @file skill.hpp
/// The reactive whole-body skill, one 1 kHz step: HAL messages in (base and arm state, target observations, time)
/// -> Algorithm 1 (goal policy, M-KMP, via-point, T-KMP re-solve with a continuity anchor) -> the reference sample
/// at the reference time -> the whole-body controller (HQP + joint impedance, eq. 5-8) and the gripper policy ->
/// commands out, with a status, named faults, events and counters. The simulator's runner and the robot's control
/// tick both drive exactly this step; neither adds behaviour of its own.
///
/// One tick, in this order (Skill::step = control() then update(); the robot calls them around its HAL writes so
/// the command goes out before the reactive update is computed):
///  control(): 1. the reference time tau of this tick (tau advances by the governed clock's rate x period per
///                tick, plus skipped periods: reference_clock.hpp; the rate is time_rate unless a speed cap or the
///                robot's lag slows it);
///             2. ReferencePort::begin_tick(tau) (an asynchronous port adopts a finished update here);
///             3. xi(tau) (Algorithm 1 step 6); its EE velocity is converted from d p / d tau to run time
///                (x this tick's rate), which is also the velocity convention of the run log;
///             4. Controller::step (HQP + eq. 8), then the gripper policy on the measured EE, then the clock's
///                rate for the next advance (from xi(tau), xi(tau + look-ahead) and the measured EE);
///  update():  5. a new target observation (at most one per tick) -> goal policy (goal_policy.hpp) -> the update,
///                anchored at the NEXT tick's reference time, so the reference the next tick samples is continuous
///                with this one (the anchor pins position, velocity and base there);
///             6. tau for the next tick.
/// Start (Skill::start): the reference starts where the robot is: one via-point at the span start with the actual
/// (forward-kinematics) EE position and the odometry base pose; the controller's q* is the measured state.
///
/// No heap, no exceptions. The KMPs are the application's (static storage); the skill binds them at init().
#include <array>
#include <cstdint>

#include "wbl/control/controller.hpp"
#include "wbl/hal/messages.hpp"
#include "wbl/kmp/kmp.hpp"
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/model/model.hpp"
#include "wbl/reference_sample.hpp"
#include "wbl/skill/clock_schedule.hpp"
#include "wbl/skill/goal_policy.hpp"
#include "wbl/skill/gripper_policy.hpp"
#include "wbl/skill/reference_clock.hpp"
#include "wbl/skill/reference_port.hpp"
#include "wbl/skill/route_overlay_slot.hpp"
#include "wbl/skill/skill_config.hpp"
#include "wbl/status.hpp"

namespace wbl::skill {

/// What the skill reads in one tick.
struct SkillInput {
  hal::TimeUs now = 0;               ///< [us] this tick (same clock as the observations)
  std::uint32_t missed_periods = 0;  ///< control periods skipped right before this tick (robot loop overruns)
  hal::BaseState base{};
  hal::ArmState arm{};
  bool have_target = false;  ///< `target` holds a new observation (TargetInput::read returned kOk)
  hal::TargetObservation target{};
};

/// One Algorithm-1 decision: a target that became a goal (applied or queued), or was refused.
struct GoalEvent {
  hal::TimeUs now = 0;         ///< [us] tick at which the target was taken
  double tau_anchor = 0.0;     ///< [s] reference time at which the update takes over
  std::uint32_t sequence = 0;  ///< observation sequence number
  hal::TargetRole role = hal::TargetRole::kObject;
  int goal_id = 0;
  Vec3 target = Vec3::Zero();  ///< [m] W
  bool pick = false;
  bool changed = true;           ///< false: the reference already encodes the target, no update was made
  double tau_via = 0.0;          ///< [s] reference time of the via-point
  hal::TimeUs due = 0;           ///< [us] run time at which the clock's schedule reaches tau_via (clock_schedule.hpp)
  Vec3 velocity = Vec3::Zero();  ///< [m/s] W run-time EE velocity asked at the via-point (pick)
  BaseVec base_pose = BaseVec::Zero();        ///< the via-point's base pose [m, m, rad] W (placed)
  BaseVec base_preference = BaseVec::Zero();  ///< the M-KMP pose before placement [m, m, rad] W
  double base_moved = 0.0;    ///< [m] placement's distance from the M-KMP pose (metric of base_placement.hpp)
  double novelty = 0.0;       ///< [0, 1] distance of the target from the demonstrations (normalised eq. 4)
  int route_corners = 0;      ///< corners of the base route to the via-point's base pose (0: none)
  double route_length = 0.0;  ///< [m] of that route
  world::PlacementReason placement = world::PlacementReason::kNone;  ///< kUnreachable: why
  bool outside_demos = false;
  Status status = Status::kOk;  ///< kOk = applied (inline) or queued (asynchronous port)
  GoalRefusal refusal = GoalRefusal::kNone;
  double jump_position = 0.0;  ///< [m] |x_d(tau_anchor) new - old| (synchronous ports), continuity check
  double jump_velocity = 0.0;  ///< [m/s] run-time EE velocity jump at tau_anchor
};

/// Named faults of one tick (the controller's own are in SkillOutput::control.faults).
struct SkillFaults {
  bool not_started = false;          ///< control() before a successful start(): safe command
  bool reference_error = false;      ///< xi(tau) could not be sampled: safe command
  bool reference_past_span = false;  ///< tau beyond the T-KMP span: the final pose is held (velocity 0)
  bool target_refused = false;       ///< this tick's target was refused (GoalEvent::refusal)
  bool update_failed = false;        ///< this tick's T-KMP update failed; the previous reference stays
  [[nodiscard]] bool any() const noexcept {
    return not_started || reference_error || reference_past_span || target_refused || update_failed;
  }
};

/// Everything one tick produces. Always holds commands that are safe to send.
struct SkillOutput {
  hal::BaseCommand base{};      ///< body twist, or stop
  hal::ArmCommand arm{};        ///< q*, dq*, tau (eq. 8), hold, gripper
  ReferenceSample reference{};  ///< tracked this tick: x_d [m], xd_d [m/s] in RUN time, q_b,d; t = tau
  double tau = 0.0;             ///< [s] reference time of this tick
  double time_rate = 0.0;       ///< [-] d tau / d t this tick
  control::ControllerOutput control{};
  SkillFaults faults{};
  Status status = Status::kNotInitialized;  ///< control()'s return value
  bool reference_switched = false;          ///< an asynchronous port adopted an update at this tick
  bool grasped_now = false;                 ///< the gripper closed at a pick target this tick
  bool released_now = false;                ///< the gripper opened at the place point this tick
  bool holding = false;                     ///< the gripper holds the object (after this tick)
  bool goal_event = false;                  ///< update() took a target this tick: `event` describes it
  GoalEvent event{};
};

/// Counters over the run (since start()).
struct SkillCounters {
  std::uint64_t ticks = 0;
  std::uint64_t safe_stop_ticks = 0;
  std::uint64_t limits_conflict_ticks = 0;
  std::uint64_t iteration_limit_ticks = 0;
  std::uint64_t resync_ticks = 0;
  std::uint64_t torque_saturated_ticks = 0;
  std::uint64_t eigen_assert_ticks = 0;
  std::uint64_t reference_errors = 0;
  std::uint64_t past_span_ticks = 0;
  std::uint64_t targets = 0;  ///< observations taken
  std::uint64_t updates = 0;  ///< T-KMP updates applied (or queued)
  std::uint64_t refused = 0;  ///< targets refused or updates failed
  std::uint64_t hqp_iteration_sum = 0;
  int max_hqp_iterations = 0;
  std::uint64_t clock_speed_limited_ticks = 0;  ///< the reference clock ran below time_rate for a speed cap
  std::uint64_t clock_lag_limited_ticks = 0;    ///< ... because the robot lagged the reference
  std::uint64_t clock_scheduled_ticks = 0;      ///< ... to keep the person's schedule (clock_schedule.hpp)
  /// Route windows dropped while still fading out (RouteOverlaySlot::dropped: more than kRouteRetiringCapacity
  /// replaced at once): each is a reference step.
  std::uint32_t route_windows_dropped = 0;
};

/// Which part of Skill::init failed.
enum class InitStage : std::uint8_t { kNone = 0, kConfig, kTkmp, kMkmp, kReference, kController, kPlacement };

[[nodiscard]] constexpr const char* to_string(InitStage s) noexcept {
  switch (s) {
    case InitStage::kNone: return "none";
    case InitStage::kConfig: return "skill configuration";
    case InitStage::kTkmp: return "T-KMP init";
    case InitStage::kMkmp: return "M-KMP init";
    case InitStage::kReference: return "reactive reference init";
    case InitStage::kController: return "controller configuration";
    case InitStage::kPlacement: return "base placement configuration";
  }
  return "unknown";
}

struct InitError {
  InitStage stage = InitStage::kNone;
  Status status = Status::kOk;
  SkillError config{};                          ///< kConfig: the field at fault
  control::ControllerConfigError controller{};  ///< kController: the controller configuration's field at fault
};

class Skill {
 public:
  Skill() noexcept = default;
  Skill(const Skill&) = delete;
  Skill& operator=(const Skill&) = delete;

  /// Validates `config`, builds both KMPs from the model (O(n^3): before the loop) with the configured kernel
  /// lengths, configures the controller. The skill keeps references to `tkmp` and `mkmp` (application storage).
  /// On failure the skill is not ready and *err names the stage (and the field, for the configuration).
  [[nodiscard]] Status init(const SkillConfig& config, const model::ModelImage& model, kmp::Tkmp& tkmp, kmp::Mkmp& mkmp,
                            InitError* err = nullptr) noexcept;
  /// Computes the reactive update on `port` (e.g. a worker thread) instead of inline. Call before start().
  void use_reference_port(ReferencePort& port) noexcept { port_ = &port; }

  /// The start (file comment). kInvalidArgument for an invalid/non-finite state, kNotInitialized before init().
  [[nodiscard]] Status start(const SkillInput& in) noexcept;

  /// Steps 1-4 (file comment). Always writes sendable commands. kOk, or the controller's / the reference's error
  /// (the command is then the safe state).
  [[nodiscard]] Status control(const SkillInput& in, SkillOutput& out) noexcept;
  /// Steps 5-6: the reactive update for in.target (if any) and the next tick's reference time.
  void update(const SkillInput& in, SkillOutput& out) noexcept;
  /// control() then update().
  Status step(const SkillInput& in, SkillOutput& out) noexcept {
    const Status s = control(in, out);
    update(in, out);
    return s;
  }

  [[nodiscard]] bool ready() const noexcept { return initialized_; }
  [[nodiscard]] bool started() const noexcept { return started_; }
  [[nodiscard]] const SkillConfig& config() const noexcept { return config_; }
  [[nodiscard]] const TaskKnowledge& task() const noexcept { return task_; }
  [[nodiscard]] const SkillCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const control::Controller& controller() const noexcept { return controller_; }
  [[nodiscard]] const kmp::ReactiveReference& reference() const noexcept { return reference_; }
  [[nodiscard]] const kmp::Mkmp& mkmp() const noexcept { return *mkmp_; }
  [[nodiscard]] double tau() const noexcept { return tau_; }
  [[nodiscard]] const GripperPolicy& gripper() const noexcept { return gripper_; }
  /// Where the reference stands for each role (the point a new target is compared with).
  [[nodiscard]] const Vec3& encoded_object() const noexcept { return encoded_object_; }
  [[nodiscard]] const Vec3& encoded_place() const noexcept { return encoded_place_; }

 private:
  void write_safe(const SkillInput& in, SkillOutput& out) noexcept;
  void count(const SkillOutput& out) noexcept;
  void take_target(const SkillInput& in, SkillOutput& out) noexcept;
  /// Algorithm 1 for one observation (already known to be new): plan, update the reference, tell the gripper.
  /// tau_via_given > 0: the via time in reference time (the skill's re-plan of the place point).
  void apply_target(const hal::TargetObservation& obs, const SkillInput& in, SkillOutput& out,
                    double tau_via_given = -1.0) noexcept;

  SkillConfig config_{};
  TaskKnowledge task_{};
  bool initialized_ = false;
  bool started_ = false;
  kmp::Tkmp* tkmp_ = nullptr;
  kmp::Mkmp* mkmp_ = nullptr;
  kmp::ReactiveReference reference_{};
  world::BasePlacement placement_{};
  world::BasePlacement pick_placement_{};  ///< the same, kPickReachMargin inside the shell (goal_policy.hpp)
  world::BaseRoutePlanner routes_{};
  /// the object goal's and the place goal's base route windows (route_overlay.hpp)
  std::array<RouteOverlaySlot, 2> overlays_{};
  InlineReference inline_port_{reference_};
  ReferencePort* port_ = &inline_port_;
  control::Controller controller_{};
  control::ControllerInput control_in_{};
  GripperPolicy gripper_{};
  ReferenceClock clock_{};
  ClockSchedule schedule_{};  ///< due points of the goals the person timed
  ClockTick last_clock_{};
  double hold_tau_ = ReferenceClock::kNoHold;  ///< [s] tau at which the clock rests (a reaching skill's reach)
  double tau_ = 0.0;
  Vec3 ee_measured_ = Vec3::Zero();
  Vec3 encoded_object_ = Vec3::Zero();
  double encoded_object_tau_ = 0.0;  ///< [s] reference time at which the reference passes encoded_object_
  /// [m, m, rad] W: the placed base pose of the object's pick goal (a place route starts there while the pick is
  /// ahead); valid while encoded_pick_base_valid_
  BaseVec encoded_pick_base_ = BaseVec::Zero();
  bool encoded_pick_base_valid_ = false;
  Vec3 encoded_place_ = Vec3::Zero();
  double encoded_place_tau_ = 0.0;                          ///< [s] reference time of the place via-point
  BaseVec encoded_place_base_ = BaseVec::Zero();            ///< [m, m, rad] W: the place goal's placed base pose
  void overlay(double tau, ReferenceSample& ref) noexcept;  ///< the route windows on a T-KMP sample at tau
  /// [s] a re-timed pick moved the place: its via-point goes to this reference time on the next tick without a
  /// target (one T-KMP update per tick); < 0 = none pending
  double pending_place_tau_ = -1.0;
  std::uint32_t object_sequence_ = 0, place_sequence_ = 0;
  bool have_object_sequence_ = false, have_place_sequence_ = false;
  SkillCounters counters_{};
};

}  // namespace wbl::skill
