#pragma once
/// @file clock_schedule.hpp
/// The person's schedule for the governed reference clock (reference_clock.hpp): due points (t, tau), each "the
/// reference is at tau by run time t". A goal the person times (an observation's via_time) keeps its learned phase
/// where it has one: a timed pick is the demonstrated grasp (TaskKnowledge::tau_pick), a timed place the
/// demonstrated release (tau_place), each due at the person's time; a timed reach whose time, played at the
/// nominal rate, lies beyond the end of the span comes to kReachSpanEndMargin before the span end, due at the
/// person's time (goal_policy.hpp). The clock then plays the demonstration slower where the person's schedule is
/// longer than the demonstrated one, instead of a hand-set SkillConfig::time_rate per scenario.
///
/// The schedule, from (now, tau_now), is piecewise linear in run time through the due points ahead (in time order),
/// each segment's slope in [0, nominal] (a due point that would need a faster clock is reached late), and at the
/// nominal rate after the last one. The clock's cap this tick is the first segment's slope: it aims at the next due
/// point from wherever the clock stands, so a clock the speed caps held back catches up (at most at the nominal
/// rate). A due point is retired once the clock or the run time reaches it. With no due point, every mapping is the
/// nominal rate's, with the arithmetic a fixed rate uses (tau_now + nominal x ahead).
///
/// One due point per goal id (the object, the place point), kScheduleSlots; fixed size, no allocation.
#include <array>

#include "wbl/hal/messages.hpp"

namespace wbl::skill {

inline constexpr int kScheduleSlots = 2;  ///< one due point per goal id (goal_policy.hpp: object 0, place 1)
/// [-] slowest scheduled rate: a person's time that would play the learned motion more than 5x slower than
/// demonstrated is past what the skill spans (the goal is refused, GoalRefusal::kViaOutsideSpan)
inline constexpr double kMinScheduleRate = 0.2;

struct DuePoint {
  hal::TimeUs t = 0;  ///< [us] run time
  double tau = 0.0;   ///< [s] reference time
  bool set = false;
};

class ClockSchedule {
 public:
  /// nominal: SkillConfig::time_rate, (0, 2].
  void reset(double nominal) noexcept {
    nominal_ = nominal;
    for (DuePoint& d : due_) d = DuePoint{};
  }
  [[nodiscard]] double nominal() const noexcept { return nominal_; }
  [[nodiscard]] bool empty() const noexcept;
  [[nodiscard]] const DuePoint& due(int slot) const noexcept { return due_[static_cast<unsigned>(slot)]; }

  /// slot in [0, kScheduleSlots) (the goal id).
  void set(int slot, hal::TimeUs t, double tau) noexcept { due_[static_cast<unsigned>(slot)] = DuePoint{t, tau, true}; }
  void clear(int slot) noexcept { due_[static_cast<unsigned>(slot)] = DuePoint{}; }
  /// Retires the due points the clock (tau_now) or the run time (now) has reached.
  void retire(hal::TimeUs now, double tau_now) noexcept;
  /// True if a due point (t, tau) in `slot` keeps the order of the other slots' due points (earlier in run time
  /// means earlier in reference time), so that the schedule stays monotonic.
  [[nodiscard]] bool keeps_order(int slot, hal::TimeUs t, double tau) const noexcept;

  /// [-] the rate the schedule allows this tick: the slope to the next due point, in [0, nominal].
  [[nodiscard]] double rate_cap(hal::TimeUs now, double tau_now) const noexcept;
  /// [s] reference time the schedule reaches at run time t >= now.
  [[nodiscard]] double tau_at(hal::TimeUs now, double tau_now, hal::TimeUs t) const noexcept;
  /// [-] the schedule's rate where it passes reference time tau (the segment that reaches tau; nominal past the
  /// last due point).
  [[nodiscard]] double rate_at_tau(hal::TimeUs now, double tau_now, double tau) const noexcept;
  /// [us] run time at which the schedule reaches reference time tau (now for tau <= tau_now).
  [[nodiscard]] hal::TimeUs time_at(hal::TimeUs now, double tau_now, double tau) const noexcept;

 private:
  /// The segments ahead: visits (t_end [us], tau_end, slope) in run-time order; fn returns true to stop.
  template <class Fn>
  void segments(hal::TimeUs now, double tau_now, Fn&& fn) const noexcept;

  double nominal_ = 1.0;
  std::array<DuePoint, kScheduleSlots> due_{};
};

}  // namespace wbl::skill
