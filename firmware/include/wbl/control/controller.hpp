#pragma once
/// @file controller.hpp
/// The 1 kHz whole-body controller step (paper §2.3, §3.2.1): measured state (HAL) + T-KMP reference sample in,
/// joint velocities dq*, the arm's joint-impedance command (eq. 8) and the base twist out.
///
/// Per tick:
///  1. validate the input (valid flags, NaN/Inf; the reference's EE and base positions inside config.workspace,
///     wbl/control/workspace.hpp) -> on failure: safe command (base stop, arm hold with gravity compensation only)
///     and a fault flag;
///  2. FK + 6x10 Jacobian at the measured q (wbl/kinematics);
///  3. level 1 (eq. 5): J dq = Kv (xd_d - xd_a) + Kp (x_d - x_a), 6-D: EE position toward x_d, EE orientation
///     toward the fixed config.ee_rotation (angular velocity target 0);
///  4. level 2: base rows toward q_b,d (yaw error wrapped; zero rows when base tracking is off: the paper's
///     "without" ablation) and arm posture rows toward q_a,init, weighted. Velocity targets (level2_target.hpp):
///     by default brake-aware, v = v_goal + sign(e) min(K |e|, brake speed), e = goal - q*, v_goal the base
///     reference's rate (0 for the posture); with Level2Target::kOneStep the paper's eq. 7 divided by dt, e / dt.
///     Deviation from eq. 7, and why: e / dt asks every period to cover the whole remaining error in that period.
///     Under the acceleration limits the joints arrive at speed and overshoot, and with the EE held by level 1 the
///     base and the arm share the EE's nullspace, so they keep trading places: in a closed-loop kinematic run with
///     the EE held and the base goal turned 0.3-0.8 rad, the yaw swings +-0.16-0.71 rad with a period of 1.2-2.7 s
///     and never settles (weights 1:1 and 10:1). The brake-aware target with the same gain K on every row
///     keeps eq. 7's rest point (the minimiser of eq. 6 on the held EE's manifold) and reaches it as exp(-K t)
///     without overshoot: within 0.02 rad of it in under 2.1 s, then still (tests/control/level2_target_test.cpp).
///     A target that is e / dt capped only by the braking curve (K = 1/dt) also settles, but elsewhere: its square
///     root weights the rows unequally (yaw 0.11 rad instead of eq. 6's 0.31 rad for a 0.5 rad turn with 1:1);
///  5. one box per joint: arm position over one step (q_a* + dq dt in [q_min, q_max], optionally brake-aware),
///     velocity limits, acceleration limits relative to the previous dq*; conflicts resolved by priority
///     (acceleration > velocity > position) to the nearest feasible value and flagged;
///  6. HQP (wbl/hqp) -> dq*; integrate q* += dq* dt;
///  7. eq. 8: tau = Kd (dq_a* - dq_a) + Kp (q_a* - q_a) + g_a(q_a) (Gaz et al. 2019 parameters), clamped to the
///     Panda torque limits; base: dq_b* (world rates) -> body twist (vx, vy, wz) with the measured yaw.
///
/// q* consistency. q* is the paper's integrated HQP state: level 2 and the arm position bound use q*, level 1 uses
/// the measured state (FK and J dq_measured). q* := measured q and dq* := 0 at reset(); afterwards q* only integrates
/// dq* (so the impedance reference is smooth), except that it is resynchronised to the measured state (flag
/// `resynchronized`; dq* := the measured rates clamped to the velocity limits, so the acceleration box is relative
/// to the real motion) when |q_a* - q_a| > resync_arm on any joint, the base
/// position differs by more than resync_base_pos or the yaw by more than resync_base_yaw (a push, a stalled base,
/// odometry jumps); and after every safe stop (then also dq* := 0, since the robot was commanded to stop). The arm
/// part of a resynchronised q* is clamped into the position limits.
///
/// No heap, no exceptions; step() is allocation-free and bounded (the HQP's iteration bound).
#include <cstdint>

#include "wbl/control/collision_rows.hpp"
#include "wbl/control/controller_config_error.hpp"
#include "wbl/control/workspace.hpp"
#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/hal/messages.hpp"
#include "wbl/hqp/hqp.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/reference_sample.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::control {

/// Joint limits of the whole body, q = [x, y, yaw, q1..q7]. Base position is unconstrained (paper §2.3).
struct JointLimits {
  ArmVec q_min;     ///< [rad] arm position limits
  ArmVec q_max;     ///< [rad]
  JointVec dq_min;  ///< [m/s, m/s, rad/s | rad/s] base world-frame rates, arm joint rates
  JointVec dq_max;
  JointVec ddq_min;  ///< [m/s^2, m/s^2, rad/s^2 | rad/s^2]
  JointVec ddq_max;

  /// Panda (Franka FCI docs) + base (1.5 m/s, 3 rad/s, 3 m/s^2, 3 rad/s^2). The base's linear limits are applied
  /// per world axis scaled by 1/sqrt(2), so the body-frame speed (any heading) stays within 1.5 m/s and 3 m/s^2.
  [[nodiscard]] static JointLimits panda_on_mobile_base() noexcept;
};

/// Level-2 velocity target of each coordinate from its error e = goal - q* (wbl/control/level2_target.hpp).
enum class Level2Target : std::uint8_t {
  /// Default, a deviation from the paper: v = v_goal + sign(e) min(K |e|, brake speed within the acceleration limit),
  /// v_goal = the base reference's rate (0 for the posture rows). Settles at eq. 7's rest point without overshoot.
  kBrakeAware = 0,
  /// The paper's eq. 7 divided by dt: v = e / dt (the whole error in one period). With a held EE and a base goal
  /// the arm must compensate, it overshoots under the acceleration limits and does not settle (a limit cycle).
  kOneStep,
};

/// Controller configuration. Defaults = the paper's values (§3.2.1) except where a field says otherwise.
/// Validated once by Controller::configure().
struct ControllerConfig {
  double dt = kControlPeriodS;  ///< [s] control period, (0, 0.1]
  kinematics::MountConfig mount{};
  kinematics::Tip ee_tip = kinematics::Tip::kHandTcp;  ///< the EE point

  TaskVec clik_kp = TaskVec::Constant(4.0);  ///< [1/s] eq. 5 Kp (position 0-2, orientation 3-5), > 0
  TaskVec clik_kv = TaskVec::Constant(1.0);  ///< [-] eq. 5 Kv, > 0
  /// [s] first-order low-pass time constant on the measured EE velocity xd_a used by the Kv term (0 = raw, as in
  /// eq. 5). With a velocity-perfect (kinematic) plant xd_a equals the last command and eq. 5 with Kv = 1 has a pole
  /// at z = -1 (the command alternates every tick); the filter moves it to z = 1 - 2 dt/tau. >= 0.
  double ee_velocity_filter_tau = 0.01;
  /// [-] weight of a velocity feed-forward xd_d added to eq. 5: v1 = ff xd_d + Kv (xd_d - xd_a) + Kp e. With ff = 0
  /// (the paper's eq. 5) a reference moving at constant speed v is tracked with a lag of v/Kp (3 cm at 0.12 m/s with
  /// Kp = 4), because the Kv term vanishes once xd_a = xd_d; ff = 1 makes that steady-state lag zero. >= 0.
  double clik_velocity_feedforward = 1.0;
  Mat3 ee_rotation = default_ee_rotation();  ///< fixed EE orientation target in W (orthonormal, det +1)

  bool base_tracking = true;           ///< false: H_b rows are zero (the paper's "without" ablation)
  ArmVec q_posture = ready_posture();  ///< q_a,init [rad], inside the position limits
  /// Level-2 row weights (> 0): H_b and H_a scaled. The paper's selection matrices are 1 and 1; a larger base weight
  /// keeps the base closer to the learned pose at the price of arm posture (level 1 is unaffected).
  double base_tracking_weight = 1.0;
  double posture_weight = 1.0;
  /// How level 2 turns its position errors into velocity targets (see Level2Target). Default: brake-aware.
  Level2Target level2_target = Level2Target::kBrakeAware;
  /// [1/s] gain K of the brake-aware target (time constant 1/K of the approach to the level-2 rest point),
  /// (0, 1/dt]. With K = 2 the approach is linear (and the rest point exactly eq. 7's) for errors up to
  /// 2 decel / K^2: 1.5 rad of base yaw, 1.05 m of base position, >= 3.7 rad on the arm joints; beyond that the
  /// braking curve caps it.
  double level2_gain = 2.0;

  JointLimits limits = JointLimits::panda_on_mobile_base();
  /// true: the position bound also leaves room to brake at the acceleration limit
  /// (dq dt + dq^2/(2 ddq_max) <= distance to the limit), so position, velocity and acceleration limits stay
  /// jointly feasible. false: the paper's one-step bound only.
  bool brake_aware_position_limits = true;
  /// [-] fraction of the velocity and acceleration limits kept in reserve, [0, 0.5). The arm servos to q* (the
  /// integrated command), so any lag of the joint behind q* adds to the velocity the joint needs; commanding at
  /// exactly the hardware limit leaves no room to take that lag back, and a rounding-level lag then grows until the
  /// plant clamps (seen in reactive_reaching). 1 % of headroom lets the lag close instead.
  double limit_margin = 0.01;

  ArmVec impedance_kp = ArmVec::Constant(20.0);  ///< [Nm/rad] eq. 8 stiffness, > 0
  ArmVec impedance_kd = ArmVec::Constant(8.0);   ///< [Nm s/rad] eq. 8 damping, > 0
  ArmVec tau_max = panda_tau_max();              ///< [Nm] |tau| clamp, > 0
  dynamics::GravityModel gravity{};

  /// q* resynchronisation thresholds (q* := measured when exceeded; flagged). > 0.
  double resync_arm = 0.2;       ///< [rad] any |q_a* - q_a|
  double resync_base_pos = 0.3;  ///< [m]   |(x*, y*) - (x, y)|
  double resync_base_yaw = 0.3;  ///< [rad] |wrap(yaw* - yaw)|

  hqp::Settings hqp{};

  /// [m] W: where the reference may lead. The desired EE position (x, y, z) and the desired base position (x, y) of
  /// every reference sample must lie in this box (inclusive); a sample outside it is a safe stop
  /// (ControllerFaults::reference_outside_workspace). Default: the model plausibility workspace
  /// (wbl/model/plausibility.hpp); the skill gives its room (skill::skill_workspace). Finite, min < max.
  Workspace workspace{};

  /// Obstacles the robot keeps clear of (frame W; none by default). Each footprint corner near an obstacle gets a
  /// velocity damper (collision.base: influence, security distance, gain) that bounds the base joints in the HQP
  /// box (base_obstacle_box.hpp), so the EE task is solved with the base kept clear; the arm points' dampers are
  /// HQP rows (arm_point_rows below).
  world::ObstacleMap obstacles{};
  /// Footprint and dampers; `collision.mount` is replaced by `mount`. The base rows always tighten the base box.
  CollisionRowsConfig collision{};
  /// The arm points' dampers (collision.points: elbow, wrist centre, link7, flange, hand TCP against tables, and
  /// walls if collision.points_vs_walls) as general inequality rows at the HQP's highest priority, above the EE
  /// task (wbl/hqp/hqp.hpp): the hand slows to a stop at the security distance above a table top whatever the
  /// reference asks. Off: no arm rows (the box-only HQP, as before these rows existed).
  bool arm_point_rows = true;

  [[nodiscard]] static Mat3 default_ee_rotation() noexcept;  ///< hand TCP orientation at q_a,init, base yaw 0
  [[nodiscard]] static ArmVec ready_posture() noexcept;      ///< libfranka ready pose
  [[nodiscard]] static ArmVec panda_tau_max() noexcept;      ///< Panda torque limits
};

/// One controller input: the HAL's latest state and the T-KMP sample for the current time.
struct ControllerInput {
  hal::TimeUs now = 0;          ///< [us] time of this tick (command timestamps)
  hal::BaseState base{};        ///< pose of B in W, twist in B
  hal::ArmState arm{};          ///< joint positions/velocities
  ReferenceSample reference{};  ///< x_d, xd_d, q_b,d (frame W)
};

/// What the controller did this tick.
enum class Mode : std::uint8_t {
  kTracking = 0,  ///< normal: HQP command
  kSafeStop,      ///< bad input or not ready: base stop, arm hold with gravity compensation
};

/// Named fault / event flags of one tick. "Safe-stop" causes first, then degraded-but-running events.
struct ControllerFaults {
  bool not_ready = false;             ///< configure()/reset() not done -> safe stop
  bool state_invalid = false;         ///< BaseState.valid == 0 or ArmState.valid == 0 -> safe stop
  bool state_non_finite = false;      ///< NaN/Inf in the measured state -> safe stop
  bool reference_non_finite = false;  ///< NaN/Inf in the reference sample -> safe stop
  bool hqp_failed = false;            ///< the solver rejected the problem -> safe stop
  bool limits_conflict = false;       ///< some joint's box was empty: nearest feasible value used (running)
  bool hqp_iteration_limit = false;   ///< solver hit its bound: best feasible iterate used (running)
  bool resynchronized = false;        ///< q* was reset to the measured state this tick (running)
  bool torque_saturated = false;      ///< some |tau| was clamped to tau_max (running)
  /// an obstacle damper asked the base to slow down faster than its acceleration limit allows: the base brakes at
  /// the limit instead and may come closer than the security distance (running)
  bool obstacle_braking_short = false;
  bool eigen_assert = false;  ///< an Eigen assertion fired during the step (running; investigate)
  /// the reference sample's EE position or base position lies outside ControllerConfig::workspace -> safe stop;
  /// tracking resumes (q* resynchronised, dq* = 0) at the first sample back inside
  bool reference_outside_workspace = false;

  /// Any flag that forced the safe command.
  [[nodiscard]] bool safe_stop() const noexcept {
    return not_ready || state_invalid || state_non_finite || reference_non_finite || reference_outside_workspace ||
           hqp_failed;
  }
  [[nodiscard]] bool any() const noexcept {
    return safe_stop() || limits_conflict || hqp_iteration_limit || resynchronized || torque_saturated ||
           obstacle_braking_short || eigen_assert;
  }
};

/// Everything one tick produces. Always holds a command that is safe to send (even when step() returns an error).
struct ControllerOutput {
  JointVec dq = JointVec::Zero();           ///< dq* [m/s, m/s, rad/s | rad/s]: base world-frame rates, arm joint rates
  JointVec q = JointVec::Zero();            ///< q* after this tick's integration [m, m, rad | rad]
  hal::ArmCommand arm{};                    ///< q_a*, dq_a*, tau (eq. 8); hold = 1 in safe stop
  hal::BaseCommand base{};                  ///< body twist from dq_b*; stop = 1 in safe stop
  Status status = Status::kNotInitialized;  ///< the value step() returned
  Mode mode = Mode::kSafeStop;
  ControllerFaults faults{};
  hqp::Outcome hqp_outcome = hqp::Outcome::kInvalidInput;
  hqp::Flags hqp_flags{};
  int hqp_iterations = 0;
  // Diagnostics (frame W).
  TaskVec task_error = TaskVec::Zero();     ///< [x_d - x_a (m); rotation vector of R_d R_a^T (rad)]
  TaskVec level1_target = TaskVec::Zero();  ///< v1 of eq. 5
  double level1_residual = 0.0;             ///< ||J dq* - v1||^2
  Vec3 ee_position = Vec3::Zero();          ///< measured EE position [m]
  int base_obstacle_rows = 0;               ///< obstacle dampers that bounded the base this tick
  int arm_point_rows = 0;                   ///< arm-point dampers passed to the HQP as rows this tick
  ArmVec gravity = ArmVec::Zero();          ///< g_a(q) [Nm] at the measured (or held) arm position
};

/// Fixed-size state between ticks (q*, dq*, filter state, last good measurement) and the solver workspace.
class Controller {
 public:
  Controller() noexcept = default;

  /// Validates and stores `config` (min <= max everywhere, positive gains/thresholds/dt, finite values, orthonormal
  /// ee_rotation, posture inside the limits, valid mount, gravity model, workspace and HQP settings). On failure
  /// returns kInvalidConfig, keeps the previous configuration and sets *error (if non-null) to the first check that
  /// failed and its field; on success *error is reset to kNone. A new configuration requires reset() again.
  [[nodiscard]] Status configure(const ControllerConfig& config, ControllerConfigError* error = nullptr) noexcept;

  /// Initialises q* := measured q and dq* := 0. kNotInitialized before configure(); kInvalidArgument if the state is
  /// invalid or non-finite (nothing changed).
  [[nodiscard]] Status reset(const hal::BaseState& base, const hal::ArmState& arm) noexcept;

  /// One control tick. Always writes a sendable command into `out`.
  /// Returns kOk (mode kTracking; running flags may be set), kNotInitialized (not configured/reset: safe stop),
  /// kInvalidArgument (bad state/reference, or a reference outside config().workspace: safe stop) or the solver's
  /// error (safe stop, faults.hqp_failed).
  [[nodiscard]] Status step(const ControllerInput& in, ControllerOutput& out) noexcept;

  [[nodiscard]] const ControllerConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool ready() const noexcept { return configured_ && initialized_; }
  [[nodiscard]] const JointVec& q_star() const noexcept { return q_star_; }
  [[nodiscard]] const JointVec& dq_star() const noexcept { return dq_star_; }
  /// The HQP problem the last step() built (level 1 CLIK, level 2 base + posture, the box): read-only, for
  /// benchmarks and diagnostics (wbl_bench_hqp replays a scenario's sequence of them).
  [[nodiscard]] const hqp::WholeBodyHqpProblem& last_problem() const noexcept { return problem_; }

 private:
  struct Tick;  // one tick's measured state, kinematics and level-1 task (controller.cpp)

  void resynchronize(const hal::BaseState& base, const hal::ArmState& arm) noexcept;
  // The steps of one tick (file comment), in the order step_impl() calls them.
  [[nodiscard]] Status step_impl(const ControllerInput& in, ControllerOutput& out) noexcept;
  [[nodiscard]] bool check_input(const ControllerInput& in, ControllerFaults& f) noexcept;
  void measure(const ControllerInput& in, Tick& t) const noexcept;
  void keep_q_star_consistent(const ControllerInput& in, const Tick& t, ControllerFaults& f) noexcept;
  void compute_kinematics(Tick& t) const noexcept;
  void set_level1(const ControllerInput& in, Tick& t) noexcept;
  void set_level2(const ControllerInput& in) noexcept;
  [[nodiscard]] BaseVec base_reference_rate(const ReferenceSample& reference) noexcept;
  [[nodiscard]] double level2_row(int i, double weight, double error, double goal_rate) const noexcept;
  void set_joint_box(ControllerFaults& f) noexcept;
  void add_base_obstacle_limits(const ControllerInput& in, const Tick& t, ControllerOutput& out) noexcept;
  void add_arm_point_rows(const ControllerInput& in, const Tick& t, ControllerOutput& out) noexcept;
  [[nodiscard]] Status solve_hqp(ControllerOutput& out) noexcept;
  void integrate() noexcept;
  void write_arm_command(const ControllerInput& in, const Tick& t, ControllerOutput& out) const noexcept;
  void write_base_command(const ControllerInput& in, ControllerOutput& out) const noexcept;
  void write_diagnostics(const Tick& t, ControllerOutput& out) const noexcept;
  void write_safe_command(const ControllerInput& in, bool arm_q_usable, ControllerOutput& out) noexcept;

  ControllerConfig config_{};
  JointLimits box_limits_ = JointLimits::panda_on_mobile_base();  ///< config_.limits with limit_margin applied
  double filter_alpha_ = 1.0;
  bool configured_ = false;
  bool initialized_ = false;
  bool resync_pending_ = false;  // after a safe stop: restart from the measured state with dq* = 0
  JointVec q_star_ = JointVec::Zero();
  JointVec dq_star_ = JointVec::Zero();
  TaskVec ee_velocity_filtered_ = TaskVec::Zero();
  bool filter_primed_ = false;
  BaseVec last_base_reference_ = BaseVec::Zero();  ///< q_b,d of the previous tick (its rate is the feed-forward)
  bool base_reference_primed_ = false;
  ArmVec last_good_arm_q_ = ArmVec::Zero();
  bool have_good_arm_q_ = false;
  CollisionRowBuilder collision_{};  ///< base rows only (the box tightening)
  CollisionRows collision_rows_{};
  /// Base and arm-point rows (the arm points' rows become HQP rows): a builder of its own, so the arm rows never
  /// take the base rows' places in the capacity-limited buffer above.
  CollisionRowBuilder arm_collision_{};
  CollisionRows arm_collision_rows_{};
  hqp::WholeBodyHqp solver_{};
  hqp::WholeBodyHqpProblem problem_{};
  hqp::WholeBodyHqpResult result_{};
};

}  // namespace wbl::control
