#include "wbl/rt/control_tick.hpp"

namespace wbl::rt {

Status ControlTickConfig::validate() const noexcept {
  return period_us == 0 || max_ticks < 0 ? Status::kInvalidConfig : Status::kOk;
}

Status ControlTick::configure(const ControlTickConfig& config) noexcept {
  if (const Status s = config.validate(); !ok(s)) return s;
  config_ = config;
  configured_ = true;
  stats_ = ControlTickStats{};
  clock_.set(config.start_us);
  return Status::kOk;
}

TickAction ControlTick::tick(const TickInfo& info) noexcept {
  ++stats_.ticks;
  const hal::TimeUs now = config_.start_us + static_cast<hal::TimeUs>(info.slot) * config_.period_us;
  clock_.set(now);
  in_.now = now;
  in_.missed_periods = info.missed_before;
  // 1. Inputs. A failed read leaves valid = 0, which the skill's controller turns into the safe command.
  if (!ok(base_.read(in_.base))) {
    ++stats_.hal_read_errors;
    in_.base.valid = 0;
  }
  if (!ok(arm_.read(in_.arm))) {
    ++stats_.hal_read_errors;
    in_.arm.valid = 0;
  }
  const Status ts = target_.read(in_.target);
  in_.have_target = ok(ts);
  if (!ok(ts) && ts != Status::kNotFound) ++stats_.target_read_errors;
  // 2. The skill's control part; the command goes out first.
  if (!configured_) {
    out_ = skill::SkillOutput{};
    out_.base.stop = 1;
    out_.arm.hold = 1;
  } else if (!ok(skill_.control(in_, out_))) {
    ++stats_.skill_errors;
  }
  if (!ok(base_.write(out_.base))) ++stats_.hal_write_errors;
  if (!ok(arm_.write(out_.arm))) ++stats_.hal_write_errors;
  if (!configured_) return TickAction::kStop;
  // 3. The reactive update in the slack after the output.
  skill_.update(in_, out_);
  if (observer_ != nullptr) observer_->on_tick(info, in_, out_);
  if (config_.max_ticks > 0 && stats_.ticks >= config_.max_ticks) return TickAction::kStop;
  return TickAction::kContinue;
}

void ControlTick::on_watchdog(const TickTiming& last) noexcept {
  const auto now = static_cast<hal::TimeUs>(last.end > 0 ? last.end / kNanosPerMicro : 0);
  hal::BaseCommand b{};
  b.timestamp = now;
  b.stop = 1;
  hal::ArmCommand a{};
  a.timestamp = now;
  a.hold = 1;
  a.gripper = out_.arm.gripper;
  if (!ok(base_.write(b))) ++stats_.hal_write_errors;
  if (!ok(arm_.write(a))) ++stats_.hal_write_errors;
}

}  // namespace wbl::rt
