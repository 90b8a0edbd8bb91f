#pragma once
/// @file reactive_reference.hpp
/// Reactive whole-body reference generation (paper Algorithm 1, §2.2.2, §2.4): when the task target changes, the
/// M-KMP gives the base pose for the new EE target, one via-point is inserted into (or replaced in) the T-KMP, and
/// the T-KMP is re-solved -- all inside one control tick, bounded, without allocation -- while the reference at the
/// current time stays continuous (continuity anchor), so the controller never stops its clock (unlike paper §3.2.2).
///
/// Via-points held in the T-KMP: the start point (start()), the continuity anchor (replaced by every update) and
/// up to kReactiveGoalCapacity goals (one per goal id; a moved object replaces that goal's previous via-point),
/// each with an optional base-only settle via-point (Goal::base_settle) that is replaced and removed with it.
///
/// Continuity design. Each set_goal()/clear_goal() at t_now evaluates the current reference xi(t_now) (p, v, base)
/// and inserts it as an "anchor" via-point at t_now with tiny variance, in the SAME atomic update as the goal
/// (replacing the previous anchor). The re-solved trajectory therefore passes xi(t_now) in position, velocity and
/// base: the jump is ~ anchor_variance / Sigma_ref times the goal displacement (tests: < 1 mm, < 1 cm/s). No blend
/// state, no time warping; the anchor costs one 9-row via column block per update. The anchor is skipped when
/// t_now is outside the span or another via-point lies within anchor_min_separation of t_now (that via-point
/// already pins the reference there; two pinned points closer than that would fight).
///
/// Variances ("pass" = the paper's 1e-6). KMP variances are relative to the GMR covariance (Huang et al., IJRR 2019):
/// the paper
/// used 1e-6 in cm-scale units; in SI units (Sigma_ref ~ 1e-4 m^2) 1e-6 misses the via by ~1.5 cm, so the
/// defaults are 1e-10 (m^2, (m/s)^2, rad^2): the miss is ~1e-6 of the displacement, and the Schur complement stays
/// well conditioned in double (cond ~ 1e10 worst case). "Don't care" rows are dropped, never given 1e6.
#include <array>
#include <cstdint>

#include "wbl/config.hpp"
#include "wbl/kmp/kmp.hpp"
#include "wbl/reference_sample.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::kmp {

enum class GoalVelocity : std::uint8_t {
  kDontCare,  ///< reaching: the EE velocity at the via-point is left free (rows dropped)
  kGiven,     ///< picking: pass the via-point with Goal::ee_velocity (e.g. the demonstrated contact velocity)
};

/// A task target (Algorithm 1 input s'*): EE position to reach at reference time t_via.
struct Goal {
  int id = 0;                       ///< 0 <= id < kReactiveGoalCapacity; the same id replaces its via-point
  Vec3 ee_position = Vec3::Zero();  ///< [m] frame W
  double t_via = 0.0;               ///< [s] T-KMP time at which the EE passes ee_position, in [t_1, t_N]
  GoalVelocity velocity = GoalVelocity::kDontCare;
  Vec3 ee_velocity = Vec3::Zero();  ///< [m/s] frame W (kGiven only), d p / d tau (reference time)
  /// true: use base_pose for the via-point's base rows (the caller placed the base, e.g. projected the M-KMP pose
  /// to a feasible one); false: Algorithm 1 step 2, the M-KMP pose for ee_position.
  bool base_given = false;
  BaseVec base_pose = BaseVec::Zero();  ///< [x m, y m, yaw rad] frame W (base_given only)
  /// [s] reference time, >= 0. > 0: the base reaches its via pose this long before t_via and stays near it (a
  /// second, base-only via-point of this goal at t_via - base_settle), so the arm makes the last approach from an
  /// (almost) standing base. Used when the demonstrated base motion around the goal does not fit the placed pose.
  /// Skipped (GoalResult::settled = false) when t_via - base_settle is not at least anchor_min_separation after t_now,
  /// when another goal's via-point is that close to it, or when the T-KMP via buffer has no room for it; a goal
  /// that needs room takes it from another goal's settle point. The base stays near the pose between the two
  /// via-points only if base_settle is short against the T-KMP kernel length (about one length or less): over a
  /// longer window the KMP falls back towards the demonstration in between.
  double base_settle = 0.0;
  /// true: the settle via-point also holds the EE at settle_ee_position (EE velocity free), so that the hand too
  /// comes to the goal from a known point (a base that arrived by a route, route_overlay.hpp, brings the hand there).
  bool settle_hand = false;
  Vec3 settle_ee_position = Vec3::Zero();  ///< [m] frame W (settle_hand only)
};

/// What one set_goal() did (for logs/tests).
struct GoalResult {
  BaseVec base_pose = BaseVec::Zero();  ///< M-KMP base pose for the target [x m, y m, yaw rad], frame W
  bool base_outside_demos = false;      ///< the target was outside the M-KMP reference bounding box (prior used)
  bool anchored = false;                ///< a continuity anchor was inserted at t_now
  ViaId via = kNoVia;                   ///< the goal's via-point in the T-KMP
  bool settled = false;                 ///< a base settle via-point was set (Goal::base_settle)
};

class ReactiveReference {
 public:
  struct Config {
    double pass_variance_position = 1e-10;    ///< [m^2] goal/start EE position
    double pass_variance_velocity = 1e-10;    ///< [(m/s)^2] goal EE velocity (GoalVelocity::kGiven)
    double pass_variance_base = 1e-10;        ///< [m^2] base x, y and [rad^2] yaw
    bool continuity_anchor = true;            ///< insert the anchor at t_now on every update
    double anchor_variance_position = 1e-10;  ///< [m^2]
    double anchor_variance_velocity = 1e-10;  ///< [(m/s)^2]
    double anchor_variance_base = 1e-10;      ///< [m^2], [rad^2]
    double anchor_min_separation = 1e-2;      ///< [s] no anchor this close to another via-point (>= replace tol.)
    bool start_pins_velocity = false;         ///< start(): also pin the EE velocity to start()'s ee_velocity
  };

  /// Binds the two KMPs (owned by the application, static storage; both must be initialised) and removes every
  /// T-KMP via-point. kInvalidConfig (non-positive/non-finite variance), kNotInitialized.
  [[nodiscard]] Status init(const Config& config, Tkmp& tkmp, const Mkmp& mkmp) noexcept;

  /// Adapts the reference to the robot's actual initial state (KMP's "new initial point"): removes all via-points
  /// and inserts one at t0 with the EE position and base pose (and, if start_pins_velocity, the EE velocity).
  [[nodiscard]] Status start(double t0, const Vec3& ee0, const BaseVec& base0,
                             const Vec3& ee_velocity0 = Vec3::Zero()) noexcept;

  /// Algorithm 1 steps 1-5 for a new or moved target: base pose from the M-KMP (or goal.base_pose), one via-point
  /// (p, [v], base)
  /// inserted or replaced, continuity anchor at t_now, T-KMP re-solved; one tick, no allocation. On any error the
  /// reference is unchanged. kInvalidArgument (id out of range, NaN/Inf), kOutOfDomain (t_via outside the span),
  /// kCapacityExceeded, kNotPositiveDefinite, kNotInitialized.
  [[nodiscard]] Status set_goal(double t_now, const Goal& goal, GoalResult* result = nullptr) noexcept;

  /// Removes goal `id` (continuity kept at t_now). kNotFound if the goal is not set.
  [[nodiscard]] Status clear_goal(double t_now, int id) noexcept;

  /// Per-tick query (Algorithm 1 step 6): xi(t). Outside [t_1, t_N] the time is clamped (info->clamped) and the
  /// EE velocity is reported as zero (the held position does not move).
  [[nodiscard]] Status sample(double t, ReferenceSample& out, QueryInfo* info = nullptr) const noexcept;

  [[nodiscard]] bool goal_active(int id) const noexcept;
  [[nodiscard]] const Config& config() const noexcept { return config_; }

 private:
  /// t inside the span and no via-point but ignore_a, ignore_b and the anchor within anchor_min_separation of it.
  [[nodiscard]] bool time_free(double t, ViaId ignore_a, ViaId ignore_b) const noexcept;
  [[nodiscard]] bool anchor_allowed(double t_now, ViaId ignore_a, ViaId ignore_b) const noexcept;
  [[nodiscard]] Status make_anchor(double t_now, Tkmp::Via& via) const noexcept;
  [[nodiscard]] Status commit(Tkmp::Edit* edits, int count, ViaId* ids) noexcept;

  Config config_{};
  Tkmp* tkmp_ = nullptr;
  const Mkmp* mkmp_ = nullptr;
  ViaId start_via_ = kNoVia;
  ViaId anchor_via_ = kNoVia;
  std::array<ViaId, kReactiveGoalCapacity> goal_via_{};
  std::array<ViaId, kReactiveGoalCapacity> settle_via_{};  ///< each goal's base settle via-point (or kNoVia)
};

}  // namespace wbl::kmp
