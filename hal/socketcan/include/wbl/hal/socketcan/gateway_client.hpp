#pragma once
/// @file gateway_client.hpp
/// Controller side of the gateway protocol: hal::BaseIo + hal::ArmIo over a CanTransport (the real gateway, or the
/// gateway emulator, on a SocketCAN interface). Every read() drains the receive queue (bounded), feeds the pure
/// LinkMonitor and evaluates it at clock.now_us(); when the monitor latches a fault the client commands the safe stop
/// in the same call: a STOP frame (repeated every stop_repeat_us while faulted), and from then on every write()
/// sends BASE_CMD STOP=1 / ARM_CMD HOLD=1 whatever it is given. Faults stay latched until clear_faults().
/// No allocation after configure(); the only blocking is the optional lock-step wait (not for real-time use).
#include <cstdint>

#include "wbl/hal/interfaces.hpp"
#include "wbl/hal/socketcan/can_transport.hpp"
#include "wbl/protocol/codec.hpp"
#include "wbl/protocol/link_monitor.hpp"

namespace wbl::hal::socketcan {

struct GatewayClientConfig {
  protocol::LinkMonitorConfig monitor{};
  TimeUs base_cmd_period_us = 2'000;     ///< [us] BASE_CMD rate; write() calls in between are coalesced
  TimeUs heartbeat_period_us = 100'000;  ///< [us] CTRL_HEARTBEAT rate
  TimeUs stop_repeat_us = 10'000;        ///< [us] STOP re-sent while faulted (a lost STOP is re-sent)
  bool clear_on_start = true;  ///< start() sends CLEAR (the operator starting a session is the explicit clear)
  /// Lock-step (simulated time, CI under user-mode Linux): read(ArmState&) waits, up to lockstep_wait_us of wall
  /// time, for the ARM_STATE that echoes the last ARM_CMD, so the gateway emulator and the controller advance tick by
  /// tick regardless of OS latency. The first ARM_CMD after start() carries the counter one past the echo of the
  /// last state received before it (read a state first), so no state sent before that command can answer it.
  bool lockstep = false;
  std::uint32_t lockstep_wait_us = 2'000'000;
  std::uint8_t max_rx_batches = 8;  ///< receive calls per poll (x kRxBatch frames)
  [[nodiscard]] Status validate() const noexcept;
};

/// A hal::Clock set by its owner (lock-step runs and tests).
class ManualClock final : public hal::Clock {
 public:
  [[nodiscard]] TimeUs now_us() const noexcept override { return now_; }
  void set(TimeUs t) noexcept { now_ = t; }
  void advance(TimeUs dt) noexcept { now_ += dt; }

 private:
  TimeUs now_ = 0;
};

struct ClientStats {
  std::uint32_t arm_cmds_sent = 0, base_cmds_sent = 0, stops_sent = 0, clears_sent = 0, heartbeats_sent = 0;
  std::uint32_t tx_errors = 0;       ///< sends that failed (kBusy after retries, kIoError)
  std::uint32_t clamped_values = 0;  ///< command values clamped to the protocol range
  std::uint32_t lockstep_timeouts = 0;
};

class GatewayClient final : public hal::BaseIo, public hal::ArmIo {
 public:
  GatewayClient(CanTransport& bus, const hal::Clock& clock) noexcept : bus_(bus), clock_(clock) {}

  [[nodiscard]] Status configure(const GatewayClientConfig& cfg) noexcept;
  /// Starts supervision (and sends CLEAR if configured, plus a first heartbeat).
  [[nodiscard]] Status start() noexcept;

  /// Drains received frames, runs the monitor at clock.now_us(), sends STOP / heartbeat when due.
  Status poll() noexcept;

  /// Latest odometry/joint state. kOk; kNotFound (nothing yet); when faulted: the stream's own fault as kTimeout
  /// (missing), kCorrupt (bad frames, an implausible state or two senders on a state ID), kStale (counter/echo),
  /// else kStale, with out.valid = 0. The state is always the last accepted one: an implausible frame never is.
  Status read(BaseState& out) noexcept override;
  Status read(ArmState& out) noexcept override;
  /// Sends the command (or the safe stop/hold while faulted). kOk, kBusy/kIoError (transport; the link faults).
  Status write(const BaseCommand& cmd) noexcept override;
  Status write(const ArmCommand& cmd) noexcept override;

  /// Application-requested stop (latched like a link fault, reason kOperator).
  Status request_stop() noexcept;
  /// Explicit clear: sends CLEAR and restarts supervision. The caller decides when it is safe.
  Status clear_faults() noexcept;

  [[nodiscard]] hal::BaseIo& base() noexcept { return *this; }
  [[nodiscard]] hal::ArmIo& arm() noexcept { return *this; }
  [[nodiscard]] bool stop_required() const noexcept { return monitor_.stop_required(); }
  [[nodiscard]] std::uint16_t faults() const noexcept { return monitor_.faults(); }
  [[nodiscard]] const protocol::LinkMonitor& monitor() const noexcept { return monitor_; }
  [[nodiscard]] const ClientStats& stats() const noexcept { return stats_; }
  /// [ns] kernel receive timestamp of the last accepted ARM_STATE / BASE_ODOM (0 on transports without).
  [[nodiscard]] std::uint64_t arm_rx_time_ns() const noexcept { return arm_rx_ns_; }
  [[nodiscard]] std::uint64_t base_rx_time_ns() const noexcept { return base_rx_ns_; }
  [[nodiscard]] const protocol::ArmStateMsg& last_arm_state() const noexcept { return arm_msg_; }
  [[nodiscard]] const protocol::BaseOdomMsg& last_base_odom() const noexcept { return odom_msg_; }

 private:
  void drain(TimeUs now) noexcept;
  void handle(const RxFrame& r, TimeUs now) noexcept;
  Status send(const protocol::CanFrame& f, TimeUs now) noexcept;
  void safety(TimeUs now) noexcept;
  Status stream_status(std::uint16_t timeout_bit, std::uint16_t corrupt_bit) const noexcept;
  /// Lock-step: the last received ARM_STATE echoes the last ARM_CMD sent.
  [[nodiscard]] bool lockstep_answered() const noexcept;

  CanTransport& bus_;
  const hal::Clock& clock_;
  GatewayClientConfig cfg_{};
  bool configured_ = false;
  protocol::LinkMonitor monitor_{};
  protocol::ArmStateMsg arm_msg_{};
  protocol::BaseOdomMsg odom_msg_{};
  bool have_arm_ = false, have_base_ = false;
  TimeUs arm_rx_us_ = 0, base_rx_us_ = 0;
  std::uint64_t arm_rx_ns_ = 0, base_rx_ns_ = 0;
  std::uint64_t seen_dropped_ = 0;
  std::uint8_t arm_counter_ = 0, base_counter_ = 0, stop_counter_ = 0, clear_counter_ = 0, hb_counter_ = 0;
  bool arm_sent_any_ = false;
  bool base_sent_any_ = false, last_base_stop_ = false;
  TimeUs last_base_tx_ = 0;
  bool stop_sent_ = false;
  TimeUs last_stop_tx_ = 0, last_hb_tx_ = 0;
  bool hb_sent_any_ = false;
  ClientStats stats_{};
  RxFrame rx_[32]{};
};

}  // namespace wbl::hal::socketcan
