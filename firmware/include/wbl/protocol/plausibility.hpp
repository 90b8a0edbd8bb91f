#pragma once
/// @file plausibility.hpp
/// Physical plausibility of what crosses the gateway link, as pure functions shared by both ends: the controller's
/// LinkMonitor checks every measured state (ARM_STATE, BASE_ODOM), the GatewayNode every command (ARM_CMD,
/// BASE_CMD). A frame with a correct CRC and counter can still carry a value no robot produces: a spoofing or
/// babbling node, a sensor fault, a gateway bug. Such a frame is refused without consuming its counter (so the
/// genuine frame with the same counter is still accepted) and faults the link.
///
/// Checks (limits from the Panda and MOCA datasheet tables, kinematics/panda.hpp and kinematics/mobile_base.hpp):
///   state   : joint positions within the limits +- q_margin; |dq| <= dq_max (1 + rate_margin); a joint step since
///             the last accepted state <= dq_max (1 + rate_margin) (elapsed + step_slack) + 2 LSB; base twist
///             |(vx, vy)| and |wz| within the base limits (1 + rate_margin); a base pose step (position, and yaw
///             modulo 2 pi) within the same speeds x (elapsed + step_slack) + 2 LSB.
///   command : ignored when HOLD / STOP is set (the gateway does not use the values); otherwise q* within the joint
///             limits +- q_margin, |dq*| and |tau| within their limits (1 + rate_margin), a q* step since the last
///             accepted non-hold command <= the state bound + command_step_allowance (the controller re-synchronises
///             q* to the measured state by up to ControllerConfig::resync_arm = 0.2 rad in one tick); base twist
///             within the base limits (1 + rate_margin).
/// `elapsed` is max(counter steps x the message period, receive-time difference): frames bunched by OS latency
/// arrive in the same poll, yet the sender sampled them a period apart.
#include <bit>
#include <cstdint>

#include "wbl/hal/messages.hpp"
#include "wbl/kinematics/mobile_base.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/protocol/codec.hpp"
#include "wbl/status.hpp"

namespace wbl::protocol {

struct PhysicalLimits {
  hal::ArmArray q_min = kinematics::panda::kQMin;      ///< [rad]
  hal::ArmArray q_max = kinematics::panda::kQMax;      ///< [rad]
  hal::ArmArray dq_max = kinematics::panda::kDqMax;    ///< [rad/s]
  hal::ArmArray tau_max = kinematics::panda::kTauMax;  ///< [Nm] commands only (measured torques peak in contacts)
  double base_speed_max = kinematics::mobile_base::kVelMax[0];     ///< [m/s] |(vx, vy)|, frame B
  double base_yaw_rate_max = kinematics::mobile_base::kVelMax[2];  ///< [rad/s]
  /// [rad] beyond the datasheet limits: the mechanical stops sit a few degrees past them; 0.1 rad (5.7 deg) more is
  /// no joint position at all.
  double q_margin = 0.1;
  /// [-] on every speed bound (velocity limits, steps): encoder noise differentiated over 1 ms, overshoot of the
  /// drives' own loops.
  double rate_margin = 0.25;
  /// [us] added to the elapsed time of a step: the sender's sampling jitter (one or two periods of the 1 kHz loop).
  hal::TimeUs step_slack_us = 2'000;
  /// [rad] extra q* step a command may make (the controller's q* re-synchronisation, resync_arm = 0.2 rad).
  double command_step_allowance = 0.3;
  [[nodiscard]] Status validate() const noexcept;
};

/// What was implausible.
enum class Implausible : std::uint8_t {
  kNone = 0,
  kJointPosition,     ///< q outside the joint limits + margin (state) / q* (command)
  kJointVelocity,     ///< |dq| above the limit
  kJointTorque,       ///< |tau| above the limit (commands)
  kJointStep,         ///< q moved further than the joint can in the elapsed time
  kBaseVelocity,      ///< |(vx, vy)| above the limit
  kBaseYawRate,       ///< |wz| above the limit
  kBasePositionStep,  ///< the odometry position jumped
  kBaseYawStep,       ///< the odometry heading jumped (modulo 2 pi)
};
[[nodiscard]] const char* to_string(Implausible what) noexcept;

/// The first implausible value of a frame: what, the joint index (0-based; 0 for base quantities), the value and
/// the bound it crossed (SI units of the quantity).
struct PlausibilityFinding {
  Implausible what = Implausible::kNone;
  std::uint8_t index = 0;
  double value = 0.0;
  double limit = 0.0;
  [[nodiscard]] bool ok() const noexcept { return what == Implausible::kNone; }
};

/// `prev` is the last accepted message of the stream (nullptr: none, no step check), `elapsed_us` the time since.
[[nodiscard]] PlausibilityFinding check_arm_state(const PhysicalLimits& l, const ArmStateMsg& m,
                                                  const ArmStateMsg* prev, hal::TimeUs elapsed_us) noexcept;
[[nodiscard]] PlausibilityFinding check_base_odom(const PhysicalLimits& l, const BaseOdomMsg& m,
                                                  const BaseOdomMsg* prev, hal::TimeUs elapsed_us) noexcept;
[[nodiscard]] PlausibilityFinding check_arm_command(const PhysicalLimits& l, const ArmCommandMsg& m,
                                                    const ArmCommandMsg* prev, hal::TimeUs elapsed_us) noexcept;
[[nodiscard]] PlausibilityFinding check_base_command(const PhysicalLimits& l, const BaseCommandMsg& m) noexcept;

/// Identical content (every field but the counter): a repeated counter with different content cannot come from one
/// sender (a CAN double reception repeats the frame bit for bit).
[[nodiscard]] bool same_content(const ArmStateMsg& a, const ArmStateMsg& b) noexcept;
[[nodiscard]] bool same_content(const BaseOdomMsg& a, const BaseOdomMsg& b) noexcept;
[[nodiscard]] bool same_content(const ArmCommandMsg& a, const ArmCommandMsg& b) noexcept;
[[nodiscard]] bool same_content(const BaseCommandMsg& a, const BaseCommandMsg& b) noexcept;

/// Tracks the "repeat, then advance" pattern of a counter stream over its last 32 frames. One sender repeats a frame
/// only by a CAN double reception (an isolated event) or when it freezes (then it never advances again); two senders
/// interleaved on one ID produce it again and again. suspicious() once `threshold` resumes are in the window.
class RepeatPattern {
 public:
  void reset() noexcept {
    history_ = 0;
    last_repeat_ = false;
  }
  void on_repeat() noexcept {
    history_ <<= 1;
    last_repeat_ = true;
  }
  void on_advance() noexcept {
    history_ = (history_ << 1) | (last_repeat_ ? 1u : 0u);
    last_repeat_ = false;
  }
  [[nodiscard]] bool suspicious(std::uint8_t threshold) const noexcept {
    return threshold > 0 && std::popcount(history_) >= static_cast<int>(threshold);
  }

 private:
  std::uint32_t history_ = 0;
  bool last_repeat_ = false;
};

}  // namespace wbl::protocol
