#pragma once
/// @file gateway_node.hpp
/// What the real base/arm gateway does with the protocol, as pure logic (time is a parameter, no I/O): validates
/// command frames (CRC, length, range, counter), runs the command watchdog, latches a stop, and produces the state
/// and heartbeat frames. The gateway emulator (host/gateway) wraps it around the simulator; a microcontroller port
/// would wrap it around the drives.
///
/// Modes:
///   kIdle    : after reset() or CLEAR; base stopped, arm holding; each stream is followed as soon as a valid
///              command for it arrives.
///   kActive  : at least one command stream is being followed.
///   kLatched : base stopped, arm holding, commands ignored (still validated and echoed) until a valid CLEAR.
/// Latch causes (latch_bit): STOP frame (any frame on the STOP ID, even a corrupt one: fail-safe), no valid command
/// on a followed stream for command_timeout_us, no CTRL_HEARTBEAT for heartbeat_timeout_us (once one was seen),
/// a command counter jump larger than max_counter_delta, an implausible command (plausibility.hpp: q* outside the
/// joint limits, dq*/tau/twist above the limits, a q* step the joint cannot make; refused without consuming its
/// counter), or two senders on a command ID (a repeated counter with other content, or two_sender_resumes resumes
/// after a repeat within 32 frames).
#include <cstdint>

#include "wbl/hal/messages.hpp"
#include "wbl/protocol/codec.hpp"
#include "wbl/protocol/plausibility.hpp"
#include "wbl/protocol/sequence.hpp"
#include "wbl/status.hpp"

namespace wbl::protocol {

enum class GatewayMode : std::uint8_t { kIdle, kActive, kLatched };

struct GatewayConfig {
  hal::TimeUs command_timeout_us = 20'000;     ///< [us] watchdog on ARM_CMD and BASE_CMD (each, once followed)
  hal::TimeUs heartbeat_timeout_us = 350'000;  ///< [us] watchdog on CTRL_HEARTBEAT (once seen)
  std::uint8_t max_counter_delta = 5;          ///< larger command counter jumps latch kSequence
  hal::TimeUs arm_state_period_us = 1'000;     ///< [us] ARM_STATE cycle
  hal::TimeUs base_odom_period_us = 2'000;     ///< [us] BASE_ODOM cycle
  hal::TimeUs heartbeat_period_us = 100'000;   ///< [us] GW_HEARTBEAT cycle
  PhysicalLimits limits{};                     ///< what a command may ask for (plausibility.hpp)
  std::uint8_t two_sender_resumes = 3;         ///< resumes after a repeat within 32 frames that mean two senders
  [[nodiscard]] Status validate() const noexcept;
};

/// Name of one latch_bit ("command timeout"); "unknown" for a bit that is not defined.
[[nodiscard]] const char* latch_reason_name(std::uint8_t bit) noexcept;
/// The names of every set latch bit, ", "-separated ("none" for 0), into `buf` (always terminated). Returns the
/// length written.
std::size_t describe_latch_reasons(std::uint8_t reasons, char* buf, std::size_t size) noexcept;

struct GatewayStats {
  std::uint32_t arm_cmds = 0, base_cmds = 0;  ///< accepted command frames
  std::uint32_t stops = 0, clears = 0;
  std::uint32_t corrupt = 0;      ///< known ID rejected by the decoder
  std::uint32_t unknown = 0;      ///< ID not in the protocol, or a frame only the gateway sends
  std::uint32_t repeated = 0;     ///< counter not advanced, same content
  std::uint32_t conflicting = 0;  ///< counter not advanced, other content (two senders)
  std::uint32_t implausible = 0;  ///< commands refused by the plausibility checks
  std::uint32_t lost = 0;         ///< counter steps > 1
};

/// What the drives should do this cycle.
struct GatewayOutput {
  GatewayMode mode = GatewayMode::kIdle;
  std::uint8_t latch_reason = 0;  ///< latch_bit, 0 unless kLatched
  hal::BaseCommand base{};        ///< stop = 1 unless following BASE_CMD
  hal::ArmCommand arm{};          ///< hold = 1 unless following ARM_CMD
};

class GatewayNode {
 public:
  [[nodiscard]] Status configure(const GatewayConfig& cfg) noexcept;
  /// Back to kIdle at `now` (no command followed, counters and sequences reset).
  void reset(hal::TimeUs now) noexcept;

  /// Handles one received frame. Returns the decode status (kNotFound for foreign IDs); never throws away state.
  Status on_frame(const CanFrame& f, hal::TimeUs now) noexcept;
  /// Evaluates the watchdogs at `now` and writes the drive commands.
  void step(hal::TimeUs now, GatewayOutput& out) noexcept;

  /// State frames (counter, echo and status flags filled in here). kInvalidArgument if the measurement is not
  /// encodable (NaN, out of range): the frame is then not produced.
  [[nodiscard]] Status make_arm_state(const hal::ArmState& s, CanFrame& out) noexcept;
  [[nodiscard]] Status make_base_odom(const hal::BaseState& s, CanFrame& out) noexcept;
  [[nodiscard]] Status make_heartbeat(CanFrame& out) noexcept;
  /// Periodic schedule helpers: true (and re-armed) when the frame is due at `now`.
  [[nodiscard]] bool arm_state_due(hal::TimeUs now) noexcept {
    return due(next_arm_us_, cfg_.arm_state_period_us, now);
  }
  [[nodiscard]] bool base_odom_due(hal::TimeUs now) noexcept {
    return due(next_odom_us_, cfg_.base_odom_period_us, now);
  }
  [[nodiscard]] bool heartbeat_due(hal::TimeUs now) noexcept { return due(next_hb_us_, cfg_.heartbeat_period_us, now); }

  [[nodiscard]] GatewayMode mode() const noexcept { return mode_; }
  [[nodiscard]] std::uint8_t latch_reason() const noexcept { return latch_reason_; }
  [[nodiscard]] hal::TimeUs latch_time() const noexcept { return latch_us_; }
  [[nodiscard]] const GatewayStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const GatewayConfig& config() const noexcept { return cfg_; }
  [[nodiscard]] bool following_arm() const noexcept { return arm_.following; }
  [[nodiscard]] bool following_base() const noexcept { return base_.following; }
  /// The first implausible command since reset()/CLEAR and its message (kCount: none).
  [[nodiscard]] const PlausibilityFinding& implausible_finding() const noexcept { return finding_; }
  [[nodiscard]] MessageKind implausible_kind() const noexcept { return finding_kind_; }

 private:
  struct Stream {
    SequenceCheck seq{};
    RepeatPattern repeats{};
    bool following = false;
    bool have_cmd = false;  // a command of this stream was accepted since reset()/CLEAR
    hal::TimeUs last_us = 0;
    std::uint8_t echo = 0;
  };
  static bool due(hal::TimeUs& next, hal::TimeUs period, hal::TimeUs now) noexcept;
  void latch(std::uint8_t reason, hal::TimeUs now) noexcept;
  bool accept_counter(Stream& s, std::uint8_t counter, hal::TimeUs now) noexcept;
  /// Repeated counter (stale, or two senders when `same` is false) or an implausible command: kStale /
  /// kInvalidArgument after counting and latching; kOk if the command may go on to the counter check.
  Status screen(Stream& s, std::uint8_t counter, bool same, const PlausibilityFinding& f, MessageKind kind,
                hal::TimeUs now) noexcept;
  static hal::TimeUs elapsed(const Stream& s, std::uint8_t counter, hal::TimeUs period_us, hal::TimeUs now) noexcept;

  GatewayConfig cfg_{};
  bool configured_ = false;
  GatewayMode mode_ = GatewayMode::kIdle;
  std::uint8_t latch_reason_ = 0;
  hal::TimeUs latch_us_ = 0;
  Stream arm_{}, base_{};
  ArmCommandMsg arm_cmd_{};
  BaseCommandMsg base_cmd_{};
  PlausibilityFinding finding_{};
  MessageKind finding_kind_ = MessageKind::kCount;
  bool hb_seen_ = false;
  hal::TimeUs hb_last_us_ = 0;
  SequenceCheck hb_seq_{};
  std::uint8_t tx_arm_ = 0, tx_odom_ = 0, tx_hb_ = 0;
  hal::TimeUs next_arm_us_ = 0, next_odom_us_ = 0, next_hb_us_ = 0;
  GatewayStats stats_{};
};

}  // namespace wbl::protocol
