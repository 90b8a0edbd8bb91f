#pragma once
/// @file reference_clock.hpp
/// The governed reference clock (Algorithm 1's time input): the T-KMP time tau advances at a rate r = d tau / d t
/// in [0, r_nominal] instead of a fixed time_rate. r_nominal is SkillConfig::time_rate (the person's schedule); the
/// clock slows where the reference would ask for more than the speed caps, and where the robot lags the reference,
/// and comes back to r_nominal once neither holds. It never jumps: |dr/dt| <= rate_accel.
///
/// Per tick, with the reference's derivatives in reference time (the T-KMP gives d p / d tau; the base rate is the
/// finite difference over the look-ahead):
///   r_cap = min(r_nominal, ee_cap / |dp/dtau|, base_cap / |d(x, y)/dtau|, yaw_cap / |dyaw/dtau|)
/// over this tick's sample and one `look_ahead` [s of tau] ahead (so the clock starts braking before a fast bump
/// of the reference, not in it), times lag_tolerance / lag when the EE lags its reference by more than
/// lag_tolerance (a blocked or slowed robot: the reference waits for it, as a phase variable that stops under
/// perturbation does, Ijspeert et al., Neural Computation 2013). Then r moves toward r_cap by at most
/// rate_accel x period. A hold point (a reaching skill's reached target, Skill) caps it further by the braking
/// curve toward it (control::brake_speed, about sqrt(2 rate_accel (tau_hold - tau))), so the clock comes to rest
/// there without a step. The person's schedule (clock_schedule.hpp) caps it at the slope to the next due point.
///
/// While r stays at r_nominal the reference plays exactly as with a fixed time_rate (same arithmetic).
#include "wbl/reference_sample.hpp"
#include "wbl/types.hpp"

namespace wbl::skill {

struct ReferenceClockLimits {
  double ee_speed_cap = 1.0;    ///< [m/s] EE reference speed in run time (the Panda's Cartesian limit is 1.7 m/s)
  double base_speed_cap = 1.0;  ///< [m/s] base reference speed (the base's limit is 1.5 m/s)
  double yaw_rate_cap = 1.0;    ///< [rad/s] base reference yaw rate (the base's limit is 3 rad/s)
  double rate_accel = 2.0;      ///< [1/s] |dr/dt|: r goes from 1 to 0 in 0.5 s at most
  double lag_tolerance = 0.05;  ///< [m] EE-reference distance above which the clock slows
  double look_ahead = 0.5;      ///< [s] of reference time
};

/// What one clock update saw (diagnostics).
struct ClockTick {
  double rate_cap = 0.0;       ///< [-] the rate the limits allow this tick
  bool speed_limited = false;  ///< a speed cap is below r_nominal
  bool lag_limited = false;    ///< the robot lags the reference by more than lag_tolerance
  bool holding = false;        ///< braking for (or resting at) a hold point
  bool scheduled = false;      ///< the person's schedule (clock_schedule.hpp) is below r_nominal
};

class ReferenceClock {
 public:
  /// r_nominal in (0, 2], limits validated by the skill configuration.
  void reset(double nominal_rate, const ReferenceClockLimits& limits) noexcept {
    nominal_ = nominal_rate;
    limits_ = limits;
    rate_ = nominal_rate;
  }
  [[nodiscard]] double rate() const noexcept { return rate_; }
  [[nodiscard]] double nominal_rate() const noexcept { return nominal_; }

  /// One update from the reference sample at tau (`now`, velocity still d p / d tau), the sample at tau +
  /// look_ahead (`ahead`), the look-ahead actually used [s] (shorter at the span end; 0 = no ahead sample) and
  /// the measured EE [m, W]. The new rate applies from the next advance of tau.
  /// `to_hold` [s of tau]: the reference time left to a hold point (infinity: none). `schedule_cap` [-]: the rate
  /// the person's schedule asks for this tick (ClockSchedule::rate_cap; r_nominal or more: no schedule).
  ClockTick update(const ReferenceSample& now, const ReferenceSample& ahead, double ahead_span, const Vec3& ee_measured,
                   double dt, double to_hold = kNoHold, double schedule_cap = kNoHold) noexcept;
  static constexpr double kNoHold = 1e300;

 private:
  double nominal_ = 1.0;
  double rate_ = 1.0;
  ReferenceClockLimits limits_{};
};

}  // namespace wbl::skill
