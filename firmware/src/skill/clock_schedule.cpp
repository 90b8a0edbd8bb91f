#include "wbl/skill/clock_schedule.hpp"

#include <algorithm>
#include <cmath>

namespace wbl::skill {
namespace {

/// [s] later - earlier, in doubles: exact below 2^53 us (285 years), and no wrap-around for a time before `earlier`
/// or far beyond it.
[[nodiscard]] double seconds(hal::TimeUs later, hal::TimeUs earlier) noexcept {
  return (static_cast<double>(later) - static_cast<double>(earlier)) * 1e-6;
}

}  // namespace

bool ClockSchedule::empty() const noexcept {
  for (const DuePoint& d : due_) {
    if (d.set) return false;
  }
  return true;
}

void ClockSchedule::retire(hal::TimeUs now, double tau_now) noexcept {
  for (DuePoint& d : due_) {
    if (d.set && (d.t <= now || !(d.tau > tau_now))) d = DuePoint{};
  }
}

bool ClockSchedule::keeps_order(int slot, hal::TimeUs t, double tau) const noexcept {
  for (std::size_t i = 0; i < due_.size(); ++i) {
    const DuePoint& d = due_[i];
    if (!d.set || static_cast<int>(i) == slot) continue;
    if ((d.t < t) != (d.tau < tau) || d.t == t) return false;
  }
  return true;
}

template <class Fn>
void ClockSchedule::segments(hal::TimeUs now, double tau_now, Fn&& fn) const noexcept {
  // Due points ahead in run-time order (kScheduleSlots is tiny: a selection pass per segment).
  hal::TimeUs t_prev = now;
  double tau_prev = tau_now;
  for (std::size_t n = 0; n < due_.size(); ++n) {
    const DuePoint* next = nullptr;
    for (const DuePoint& d : due_) {
      if (d.set && d.t > t_prev && (next == nullptr || d.t < next->t)) next = &d;
    }
    if (next == nullptr) break;
    const double span = seconds(next->t, t_prev);
    const double slope = std::clamp((next->tau - tau_prev) / span, 0.0, nominal_);
    const double tau_end = tau_prev + slope * span;
    if (fn(next->t, tau_end, slope)) return;
    t_prev = next->t;
    tau_prev = tau_end;
  }
  (void)fn(t_prev, tau_prev, -1.0);  // the open end: the nominal rate from (t_prev, tau_prev)
}

double ClockSchedule::rate_cap(hal::TimeUs now, double tau_now) const noexcept {
  double cap = nominal_;
  segments(now, tau_now, [&](hal::TimeUs, double, double slope) noexcept {
    if (slope >= 0.0) cap = slope;
    return true;
  });
  return cap;
}

double ClockSchedule::tau_at(hal::TimeUs now, double tau_now, hal::TimeUs t) const noexcept {
  double tau = tau_now;
  hal::TimeUs t_from = now;
  double tau_from = tau_now;
  segments(now, tau_now, [&](hal::TimeUs t_end, double tau_end, double slope) noexcept {
    if (slope < 0.0) {  // past the last due point (or none: the fixed rate's arithmetic)
      tau = tau_from + nominal_ * seconds(t, t_from);
      return true;
    }
    if (t <= t_end) {
      tau = tau_from + slope * seconds(t, t_from);
      return true;
    }
    t_from = t_end;
    tau_from = tau_end;
    return false;
  });
  return tau;
}

double ClockSchedule::rate_at_tau(hal::TimeUs now, double tau_now, double tau) const noexcept {
  double rate = nominal_;
  segments(now, tau_now, [&](hal::TimeUs, double tau_end, double slope) noexcept {
    if (slope < 0.0) return true;
    if (tau <= tau_end) {
      rate = slope;
      return true;
    }
    return false;
  });
  return rate;
}

hal::TimeUs ClockSchedule::time_at(hal::TimeUs now, double tau_now, double tau) const noexcept {
  if (!(tau > tau_now)) return now;
  auto after = [](hal::TimeUs from, double s) noexcept {
    return from + static_cast<hal::TimeUs>(std::llround(std::max(s, 0.0) * 1e6));
  };
  hal::TimeUs t = now;
  hal::TimeUs t_from = now;
  double tau_from = tau_now;
  segments(now, tau_now, [&](hal::TimeUs t_end, double tau_end, double slope) noexcept {
    if (slope < 0.0) {
      t = after(t_from, (tau - tau_from) / nominal_);
      return true;
    }
    if (tau <= tau_end && slope > 0.0) {
      t = after(t_from, (tau - tau_from) / slope);
      return true;
    }
    t_from = t_end;
    tau_from = tau_end;
    return false;
  });
  return t;
}

}  // namespace wbl::skill
