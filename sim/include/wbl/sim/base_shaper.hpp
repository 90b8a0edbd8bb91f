#pragma once
/// @file base_shaper.hpp
/// The real base's command shaping (Robotnik SummitXLController::limitCommand): linear
/// acceleration clipped on the norm of (vx, vy), then linear speed on the same norm; yaw rate clipped separately; a
/// component commanded exactly 0 is applied at once (no deceleration ramp); wheel-speed rescale; command watchdog.
#include "wbl/hal/messages.hpp"
#include "wbl/status.hpp"

namespace wbl::sim {

struct BaseShaperConfig {
  double max_linear_speed = 1.5;         ///< [m/s] on |(vx, vy)|
  double max_angular_speed = 3.0;        ///< [rad/s]
  double max_linear_accel = 3.0;         ///< [m/s^2] on |(dvx, dvy)|
  double max_angular_accel = 3.0;        ///< [rad/s^2]
  double wheel_radius = 0.125;           ///< [m] controller wheel diameter 0.25 m
  double lab = 0.43;                     ///< [m] L/2 + W/2
  double max_wheel_speed = 27.27;        ///< [rad/s] per wheel; all four scaled by the same factor
  hal::TimeUs watchdog_us = 500000;      ///< [us] no command for this long -> all wheels stop
  [[nodiscard]] Status validate() const noexcept;
};

/// Shaped body twist (frame B), the set-point of the base velocity controller.
struct BaseTwist {
  double vx = 0.0;  ///< [m/s] frame B
  double vy = 0.0;  ///< [m/s] frame B
  double wz = 0.0;  ///< [rad/s]
};

struct BaseShaperFaults {
  bool watchdog = false;       ///< no command within watchdog_us: stopped
  bool speed_limited = false;  ///< speed or wheel clip active this update
  bool accel_limited = false;  ///< acceleration clip active this update
};

class BaseShaper {
 public:
  [[nodiscard]] Status configure(const BaseShaperConfig& cfg) noexcept;
  void reset() noexcept;
  /// Records a new command (the last one wins until the next update).
  void command(const hal::BaseCommand& cmd, hal::TimeUs now_us) noexcept;
  /// One controller update of length dt_s at time now_us; returns the shaped twist.
  const BaseTwist& update(hal::TimeUs now_us, double dt_s) noexcept;
  [[nodiscard]] const BaseTwist& output() const noexcept { return out_; }
  [[nodiscard]] const BaseShaperFaults& faults() const noexcept { return faults_; }

 private:
  BaseShaperConfig cfg_{};
  hal::BaseCommand cmd_{};
  bool have_cmd_ = false;
  hal::TimeUs last_cmd_us_ = 0;
  BaseTwist out_{};
  BaseShaperFaults faults_{};
};

}  // namespace wbl::sim
