#pragma once
/// @file link_monitor.hpp
/// Controller-side safety monitor of the gateway link. Pure logic: every call takes `now` [us]; no clock, no I/O.
/// Detects stale, missing or corrupt state and latches a fault, on which the HAL commands a safe stop (STOP frame,
/// base stop, arm hold) in the same cycle. Worst-case detection time = stream timeout + one control period, so the
/// validated config guarantees a stop within kMaxStopLatencyUs (5 ms) of the last valid state frame.
///
/// Fault rules (each latches until clear()):
///   timeout   : no valid frame of a stream for its timeout_us (from start() until the first frame: startup_grace_us)
///   sequence  : a counter jump larger than max_counter_delta (too many frames lost at once)
///   corrupt   : max_consecutive_errors invalid frames (CRC, length, range) on a stream in a row
///   echo lag  : the gateway's CMD_ECHO trails our last sent command counter by more than max_echo_lag
///   gateway   : the gateway reports LATCHED, or its heartbeat times out, or the bus reported bus-off
///   implausible state : a state frame with a correct CRC and counter whose content no robot produces (joint
///               outside its limits, a step faster than the joint or the base can move, an odometry jump;
///               plausibility.hpp). The frame is refused without consuming its counter, so the genuine frame with
///               that counter is still accepted (and kept as the last state); the first finding is kept.
///   two senders : a state ID carries frames of two sources: a repeated counter with different content (one
///               sender repeats a frame only bit for bit), or the stream resumes after a repeated counter
///               two_sender_resumes times within 32 frames (interleaved copies).
/// Single lost/corrupt/identical repeated frames are counted, not faulted (the timeout bounds their effect).
#include <cstddef>
#include <cstdint>

#include "wbl/hal/messages.hpp"
#include "wbl/protocol/codec.hpp"
#include "wbl/protocol/plausibility.hpp"
#include "wbl/protocol/sequence.hpp"
#include "wbl/status.hpp"

namespace wbl::protocol {

inline constexpr hal::TimeUs kMaxStopLatencyUs = 5'000;  ///< [us] safe stop within 5 ms

/// Fault bits (also sent in CTRL_HEARTBEAT FAULTS).
namespace link_fault {
inline constexpr std::uint16_t kArmTimeout = 1u << 0;
inline constexpr std::uint16_t kBaseTimeout = 1u << 1;
inline constexpr std::uint16_t kHeartbeatTimeout = 1u << 2;
inline constexpr std::uint16_t kArmSequence = 1u << 3;
inline constexpr std::uint16_t kBaseSequence = 1u << 4;
inline constexpr std::uint16_t kArmCorrupt = 1u << 5;
inline constexpr std::uint16_t kBaseCorrupt = 1u << 6;
inline constexpr std::uint16_t kArmEchoLag = 1u << 7;
inline constexpr std::uint16_t kBaseEchoLag = 1u << 8;
inline constexpr std::uint16_t kGatewayLatched = 1u << 9;
inline constexpr std::uint16_t kBusOff = 1u << 10;
inline constexpr std::uint16_t kTxFailed = 1u << 11;          ///< a command could not be sent (ENOBUFS after retries)
inline constexpr std::uint16_t kBadCommand = 1u << 12;        ///< the controller asked for NaN/Inf (not encodable)
inline constexpr std::uint16_t kOperator = 1u << 13;          ///< stop requested by the application
inline constexpr std::uint16_t kImplausibleState = 1u << 14;  ///< a state frame no robot produces (plausibility.hpp)
inline constexpr std::uint16_t kTwoSenders = 1u << 15;        ///< two sources on a state ID
}  // namespace link_fault

/// Name of one link_fault bit ("arm timeout"); "unknown" for a bit that is not defined.
[[nodiscard]] const char* link_fault_name(std::uint16_t bit) noexcept;
/// The names of every set bit, ", "-separated ("arm timeout, implausible state"; "none" for 0), into `buf`
/// (always terminated; cut with "..." when too small). Returns the length written.
std::size_t describe_link_faults(std::uint16_t faults, char* buf, std::size_t size) noexcept;

struct StreamConfig {
  hal::TimeUs timeout_us;               ///< [us] max age of the last valid frame
  std::uint8_t max_counter_delta;       ///< largest accepted counter step (1 = no loss tolerated)
  std::uint8_t max_consecutive_errors;  ///< invalid frames in a row that fault the stream
};

struct LinkMonitorConfig {
  StreamConfig arm{3'000, 3, 3};                     ///< ARM_STATE every 1 ms
  StreamConfig base{4'000, 2, 2};                    ///< BASE_ODOM every 2 ms
  hal::TimeUs heartbeat_timeout_us = 350'000;        ///< GW_HEARTBEAT every 100 ms
  hal::TimeUs startup_grace_us = 500'000;            ///< [us] first state frames must arrive within this after start()
  std::uint8_t max_echo_lag = 8;                     ///< commands in flight before the echo is called stale
  hal::TimeUs control_period_us = kControlPeriodUs;  ///< how often step() runs (for the latency bound)
  PhysicalLimits limits{};                           ///< what a measured state may be (plausibility.hpp)
  std::uint8_t two_sender_resumes = 3;               ///< resumes after a repeat within 32 frames that mean two senders
  /// kInvalidConfig unless every state timeout + control period <= kMaxStopLatencyUs, deltas >= 1, errors >= 1,
  /// the limits are valid and two_sender_resumes >= 1.
  [[nodiscard]] Status validate() const noexcept;
};

struct LinkStats {
  std::uint32_t arm_frames = 0, base_frames = 0, heartbeats = 0;  ///< valid frames
  std::uint32_t lost = 0;                                         ///< frames missing according to counter steps
  std::uint32_t repeated = 0;     ///< delta-0 frames with the last accepted content, rejected
  std::uint32_t conflicting = 0;  ///< delta-0 frames with other content (two senders), rejected
  std::uint32_t implausible = 0;  ///< frames refused by the plausibility checks
  std::uint32_t corrupt = 0;      ///< known ID, rejected by the decoder (CRC, length, range, format)
  std::uint32_t unknown = 0;      ///< IDs not in the protocol (ignored)
  std::uint32_t error_frames = 0;
  std::uint32_t rx_dropped = 0;  ///< kernel queue overflows (SO_RXQ_OVFL deltas)
};

class LinkMonitor {
 public:
  [[nodiscard]] Status configure(const LinkMonitorConfig& cfg) noexcept;
  /// Starts supervision at `now` (resets faults, sequences, stats).
  void start(hal::TimeUs now) noexcept;

  /// Feeds a decoded state frame; true if accepted (counter advanced), false if rejected as repeated, jumped,
  /// implausible or conflicting.
  bool on_arm_state(const ArmStateMsg& m, hal::TimeUs now) noexcept;
  bool on_base_odom(const BaseOdomMsg& m, hal::TimeUs now) noexcept;
  void on_gw_heartbeat(const GwHeartbeatMsg& m, hal::TimeUs now) noexcept;
  /// A frame with a protocol ID that the decoder rejected (`why` from decode).
  void on_bad_frame(MessageKind kind, Status why, hal::TimeUs now) noexcept;
  void on_unknown_frame() noexcept { ++stats_.unknown; }
  /// A driver error frame (CAN_ERR_* class bits); bus-off faults the link.
  void on_error_frame(std::uint32_t err_class, bool bus_off, hal::TimeUs now) noexcept;
  void on_rx_dropped(std::uint32_t n) noexcept { stats_.rx_dropped += n; }
  void on_arm_cmd_sent(std::uint8_t counter) noexcept {
    arm_sent_ = counter;
    arm_sent_any_ = true;
  }
  void on_base_cmd_sent(std::uint8_t counter) noexcept {
    base_sent_ = counter;
    base_sent_any_ = true;
  }
  /// Latches `fault_bits` (e.g. kTxFailed, kOperator) at `now`.
  void raise(std::uint16_t fault_bits, hal::TimeUs now) noexcept;

  /// Evaluates timeouts and echo lag at `now`; call once per control cycle (before using the state).
  void step(hal::TimeUs now) noexcept;
  /// Explicit clear: drops the latched faults and re-arms the startup grace at `now`.
  void clear(hal::TimeUs now) noexcept;

  [[nodiscard]] bool stop_required() const noexcept { return faults_ != 0; }
  [[nodiscard]] std::uint16_t faults() const noexcept { return faults_; }
  /// [us] time the first currently latched fault was raised.
  [[nodiscard]] hal::TimeUs fault_time() const noexcept { return fault_time_; }
  [[nodiscard]] bool arm_fresh() const noexcept { return arm_.seen && (faults_ & kArmMask) == 0; }
  [[nodiscard]] bool base_fresh() const noexcept { return base_.seen && (faults_ & kBaseMask) == 0; }
  [[nodiscard]] hal::TimeUs arm_last_us() const noexcept { return arm_.last_us; }
  [[nodiscard]] hal::TimeUs base_last_us() const noexcept { return base_.last_us; }
  [[nodiscard]] const LinkStats& stats() const noexcept { return stats_; }
  /// The first plausibility finding since start()/clear() and the message it was in (kCount: none).
  [[nodiscard]] const PlausibilityFinding& implausible_finding() const noexcept { return finding_; }
  [[nodiscard]] MessageKind implausible_kind() const noexcept { return finding_kind_; }
  [[nodiscard]] const LinkMonitorConfig& config() const noexcept { return cfg_; }

 private:
  static constexpr std::uint16_t kArmMask =
      link_fault::kArmTimeout | link_fault::kArmSequence | link_fault::kArmCorrupt | link_fault::kArmEchoLag;
  static constexpr std::uint16_t kBaseMask =
      link_fault::kBaseTimeout | link_fault::kBaseSequence | link_fault::kBaseCorrupt | link_fault::kBaseEchoLag;

  struct Stream {
    SequenceCheck seq{};
    RepeatPattern repeats{};
    bool seen = false;
    hal::TimeUs last_us = 0;
    std::uint8_t consecutive_errors = 0;
    std::uint8_t echo = 0;
    bool echo_valid = false;
  };
  static constexpr hal::TimeUs kNever = ~hal::TimeUs{0};
  /// Shared acceptance of a valid frame; returns false if the counter check rejected it.
  bool accept(Stream& s, const StreamConfig& c, std::uint8_t counter, std::uint16_t seq_fault,
              hal::TimeUs now) noexcept;
  /// A repeated counter: stale if `same`, else two senders. Always false (rejected).
  bool on_repeat(Stream& s, bool same, hal::TimeUs now) noexcept;
  /// Refuses an implausible frame (keeps the first finding). Returns true if `f` is a finding.
  bool refuse_implausible(const PlausibilityFinding& f, MessageKind kind, hal::TimeUs now) noexcept;
  /// Time since the last accepted frame of `s` for a step check: max(counter steps x period, receive-time gap).
  static hal::TimeUs elapsed(const Stream& s, std::uint8_t counter, hal::TimeUs period_us, hal::TimeUs now) noexcept;
  void check_stream(Stream& s, const StreamConfig& c, std::uint16_t timeout_fault, bool sent_any, std::uint8_t sent,
                    bool& synced, hal::TimeUs& first_sent_us, std::uint16_t lag_fault, hal::TimeUs now) noexcept;

  LinkMonitorConfig cfg_{};
  bool configured_ = false;
  hal::TimeUs start_us_ = 0;
  Stream arm_{}, base_{};
  ArmStateMsg arm_last_{};  // last accepted (plausibility steps, repeated-content comparison)
  BaseOdomMsg base_last_{};
  PlausibilityFinding finding_{};
  MessageKind finding_kind_ = MessageKind::kCount;
  bool hb_seen_ = false;
  hal::TimeUs hb_last_us_ = 0;
  SequenceCheck hb_seq_{};
  std::uint8_t arm_sent_ = 0, base_sent_ = 0;
  bool arm_sent_any_ = false, base_sent_any_ = false;
  bool arm_echo_synced_ = false, base_echo_synced_ = false;
  hal::TimeUs arm_first_sent_us_ = kNever, base_first_sent_us_ = kNever;
  std::uint16_t faults_ = 0;
  hal::TimeUs fault_time_ = 0;
  LinkStats stats_{};
};

}  // namespace wbl::protocol
