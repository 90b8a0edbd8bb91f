#include "wbl/skill/reference_clock.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/control/joint_box.hpp"

namespace wbl::skill {
namespace {

// The largest rate at which a reference derivative of magnitude `per_tau` [unit / s of tau] stays within `cap`
// [unit / s].
[[nodiscard]] double rate_for(double cap, double per_tau, double nominal) noexcept {
  return per_tau * nominal > cap ? cap / per_tau : nominal;
}

}  // namespace

ClockTick ReferenceClock::update(const ReferenceSample& now, const ReferenceSample& ahead, double ahead_span,
                                 const Vec3& ee_measured, double dt, double to_hold, double schedule_cap) noexcept {
  ClockTick t{};
  double cap = nominal_;
  cap = std::min(cap, rate_for(limits_.ee_speed_cap, now.ee_velocity.norm(), nominal_));
  if (ahead_span > 0.0) {
    cap = std::min(cap, rate_for(limits_.ee_speed_cap, ahead.ee_velocity.norm(), nominal_));
    const double base_per_tau = (ahead.base_pose.head<2>() - now.base_pose.head<2>()).norm() / ahead_span;
    const double yaw_per_tau = std::fabs(ahead.base_pose.coeff(2) - now.base_pose.coeff(2)) / ahead_span;
    cap = std::min(cap, rate_for(limits_.base_speed_cap, base_per_tau, nominal_));
    cap = std::min(cap, rate_for(limits_.yaw_rate_cap, yaw_per_tau, nominal_));
  }
  t.speed_limited = cap < nominal_;
  if (schedule_cap < cap) {
    cap = schedule_cap;
    t.scheduled = true;
  }
  const double lag = (now.ee_position - ee_measured).norm();
  if (!(lag <= limits_.lag_tolerance)) {  // NaN lag: cap becomes NaN and is stopped below
    cap *= limits_.lag_tolerance / lag;
    t.lag_limited = true;
  }
  if (to_hold < kNoHold) {
    // The fastest rate from which the clock still stops at the hold point within rate_accel (the same braking
    // curve as the joints' position limits).
    const double brake = control::brake_speed(to_hold, limits_.rate_accel, dt);
    if (brake < cap) {
      cap = brake;
      t.holding = true;
    }
  }
  if (!std::isfinite(cap) || cap < 0.0) cap = 0.0;  // a non-finite sample: stop the clock (the controller stops too)
  t.rate_cap = cap;
  const double step = limits_.rate_accel * dt;
  if (cap > rate_) {
    rate_ = std::min(cap, rate_ + step);
  } else if (cap < rate_) {
    rate_ = std::max(cap, rate_ - step);
  }
  return t;
}

}  // namespace wbl::skill
