#include "wbl/sim/base_shaper.hpp"

#include <algorithm>
#include <cmath>

namespace wbl::sim {

Status BaseShaperConfig::validate() const noexcept {
  const double v[] = {max_linear_speed, max_angular_speed, max_linear_accel, max_angular_accel, wheel_radius, lab,
                      max_wheel_speed};
  for (double x : v) {
    if (!(std::isfinite(x) && x > 0.0)) return Status::kInvalidConfig;
  }
  return watchdog_us > 0 ? Status::kOk : Status::kInvalidConfig;
}

Status BaseShaper::configure(const BaseShaperConfig& cfg) noexcept {
  if (!ok(cfg.validate())) return Status::kInvalidConfig;
  cfg_ = cfg;
  reset();
  return Status::kOk;
}

void BaseShaper::reset() noexcept {
  cmd_ = hal::BaseCommand{};
  have_cmd_ = false;
  last_cmd_us_ = 0;
  out_ = BaseTwist{};
  faults_ = BaseShaperFaults{};
}

void BaseShaper::command(const hal::BaseCommand& cmd, hal::TimeUs now_us) noexcept {
  cmd_ = cmd;
  if (!(std::isfinite(cmd_.vx) && std::isfinite(cmd_.vy) && std::isfinite(cmd_.wz))) cmd_.stop = 1;
  have_cmd_ = true;
  last_cmd_us_ = now_us;
}

const BaseTwist& BaseShaper::update(hal::TimeUs now_us, double dt_s) noexcept {
  faults_ = BaseShaperFaults{};
  faults_.watchdog = !have_cmd_ || (now_us - last_cmd_us_) > cfg_.watchdog_us;
  if (faults_.watchdog || cmd_.stop != 0) {
    out_ = BaseTwist{};  // wheels set to zero at once, as the real controller does
    return out_;
  }
  // Linear: acceleration on the norm, then speed on the norm.
  double dvx = cmd_.vx - out_.vx;
  double dvy = cmd_.vy - out_.vy;
  const double dv = std::sqrt(dvx * dvx + dvy * dvy);
  const double dv_max = cfg_.max_linear_accel * dt_s;
  if (dv > dv_max) {
    dvx *= dv_max / dv;
    dvy *= dv_max / dv;
    faults_.accel_limited = true;
  }
  double vx = out_.vx + dvx;
  double vy = out_.vy + dvy;
  const double speed = std::sqrt(vx * vx + vy * vy);
  if (speed > cfg_.max_linear_speed) {
    vx *= cfg_.max_linear_speed / speed;
    vy *= cfg_.max_linear_speed / speed;
    faults_.speed_limited = true;
  }
  // Angular: separately.
  double dw = cmd_.wz - out_.wz;
  const double dw_max = cfg_.max_angular_accel * dt_s;
  if (std::abs(dw) > dw_max) {
    dw = std::copysign(dw_max, dw);
    faults_.accel_limited = true;
  }
  double wz = std::clamp(out_.wz + dw, -cfg_.max_angular_speed, cfg_.max_angular_speed);
  if (std::abs(out_.wz + dw) > cfg_.max_angular_speed) faults_.speed_limited = true;
  // Exactly-zero components are applied at once (limitCommand quirk, Robotnik summit_xl_controller).
  if (cmd_.vx == 0.0) vx = 0.0;
  if (cmd_.vy == 0.0) vy = 0.0;
  if (cmd_.wz == 0.0) wz = 0.0;
  // Wheel-speed limit: mecanum inverse kinematics, common rescale (setJointVelocityReferenceBetweenLimits).
  const double lw = cfg_.lab * wz;
  const double w_max = std::max({std::abs(vx + vy + lw), std::abs(vx - vy - lw), std::abs(vx + vy - lw),
                                 std::abs(vx - vy + lw)}) / cfg_.wheel_radius;
  if (w_max > cfg_.max_wheel_speed) {
    const double k = cfg_.max_wheel_speed / w_max;
    vx *= k;
    vy *= k;
    wz *= k;
    faults_.speed_limited = true;
  }
  out_ = BaseTwist{vx, vy, wz};
  return out_;
}

}  // namespace wbl::sim
