#pragma once
/// @file control_tick.hpp
/// The robot's 1 kHz tick: a thin HAL adapter around the firmware skill step (wbl::skill::Skill), run by the loop
/// runner (absolute deadlines, loop_runner.hpp). Per tick, in the skill's own order:
///   HAL read (base, arm, at most one target observation) -> Skill::control -> HAL write (base, arm + gripper)
///   -> Skill::update (Algorithm 1, anchored at the next tick) -> the observer (logging).
/// The command goes out before the reactive update is computed. Nothing here decides anything the simulator's
/// runner does not: both drive the same step in the same order.
///
/// Run time. The skill's clock is the tick's slot time, start + slot x T (TickInfo::slot): skipped periods advance
/// the reference with real time (Skill input missed_periods), so the task never slows down behind the clock.
/// tick_clock() is that clock as a hal::Clock (for a target source that must agree with the skill's time).
#include <cstdint>

#include "wbl/hal/interfaces.hpp"
#include "wbl/rt/loop_runner.hpp"
#include "wbl/skill/skill.hpp"
#include "wbl/status.hpp"

namespace wbl::rt {

/// Sees every tick after the update (logging, traces). Called on the tick thread: bounded, allocation-free.
class TickObserver {
 public:
  virtual ~TickObserver() = default;
  virtual void on_tick(const TickInfo& info, const skill::SkillInput& in, const skill::SkillOutput& out) noexcept = 0;
};

struct ControlTickConfig {
  hal::TimeUs start_us = 0;                    ///< [us] run time of slot 0 (the skill was started at it)
  std::uint32_t period_us = kControlPeriodUs;  ///< [us] T (must match the runner's period)
  std::int64_t max_ticks = 0;                  ///< > 0: the body stops the loop after this many ticks
  [[nodiscard]] Status validate() const noexcept;
};

/// Counters of the run (read after the loop, or between ticks from the same thread).
struct ControlTickStats {
  std::int64_t ticks = 0;
  std::int64_t hal_read_errors = 0;
  std::int64_t hal_write_errors = 0;
  std::int64_t skill_errors = 0;        ///< Skill::control != kOk (the safe command was still written)
  std::int64_t target_read_errors = 0;  ///< TargetInput::read errors other than kNotFound
};

/// The tick's time as a hal::Clock: start + slot x T of the tick in progress.
class TickClock final : public hal::Clock {
 public:
  [[nodiscard]] hal::TimeUs now_us() const noexcept override { return now_; }
  void set(hal::TimeUs t) noexcept { now_ = t; }

 private:
  hal::TimeUs now_ = 0;
};

class ControlTick final : public TickBody {
 public:
  ControlTick(hal::BaseIo& base, hal::ArmIo& arm, hal::TargetInput& target, skill::Skill& skill,
              TickObserver* observer = nullptr) noexcept
      : base_(base), arm_(arm), target_(target), skill_(skill), observer_(observer) {}

  /// kInvalidConfig on a bad config. The skill must be started (Skill::start) before the loop runs.
  [[nodiscard]] Status configure(const ControlTickConfig& config) noexcept;

  /// One tick (see the file comment). RT-safe: bounded, no allocation, no lock, no blocking call of its own.
  TickAction tick(const TickInfo& info) noexcept override;
  /// Safe state: base stop, arm hold (the gripper keeps what it holds).
  void on_watchdog(const TickTiming& last) noexcept override;

  [[nodiscard]] const ControlTickStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const skill::SkillInput& last_input() const noexcept { return in_; }
  [[nodiscard]] const skill::SkillOutput& last_output() const noexcept { return out_; }
  [[nodiscard]] const TickClock& tick_clock() const noexcept { return clock_; }

 private:
  hal::BaseIo& base_;
  hal::ArmIo& arm_;
  hal::TargetInput& target_;
  skill::Skill& skill_;
  TickObserver* observer_;
  ControlTickConfig config_{};
  bool configured_ = false;
  TickClock clock_{};
  skill::SkillInput in_{};
  skill::SkillOutput out_{};
  ControlTickStats stats_{};
};

}  // namespace wbl::rt
