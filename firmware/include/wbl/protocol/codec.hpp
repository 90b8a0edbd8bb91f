#pragma once
/// @file codec.hpp
/// Pure, allocation-free encode/decode of the gateway protocol frames (catalog.hpp). Byte-exact and strict:
///   decode accepts a frame only if its ID is in the table, it is SFF, not RTR/error, has the table's format (CC/FD)
///   and exact length, its CRC matches, every reserved bit is zero and every signal lies in its physical range.
///   Hence every accepted frame re-encodes to exactly the same bytes (the fuzz test's oracle).
///   encode refuses NaN/Inf and values outside the physical range (kInvalidArgument; no silent wrap-around).
#include <cstdint>

#include "wbl/hal/messages.hpp"
#include "wbl/protocol/catalog.hpp"
#include "wbl/protocol/frame.hpp"
#include "wbl/status.hpp"

namespace wbl::protocol {

// ---- Generic, table-driven -------------------------------------------------------------------------------------
/// Encodes `values` (one per signal of `m`, in table order; the checksum entry is ignored) into `out`, then fills
/// the counter-independent CRC. Status: kOk, kInvalidArgument (NaN/Inf/out of range), nothing else.
[[nodiscard]] Status encode_values(const MessageSpec& m, const double* values, CanFrame& out) noexcept;
/// Decodes a frame of message `m` into `values` (table order, checksum included).
/// Status: kOk; kSizeMismatch (wrong CC/FD format or length); kCorrupt (CRC, reserved bits); kInvalidArgument
/// (a signal outside its physical range).
[[nodiscard]] Status decode_values(const MessageSpec& m, const CanFrame& in, double* values) noexcept;
/// The CRC the frame should carry (over the data ID and every payload byte but the checksum).
[[nodiscard]] std::uint32_t compute_checksum(const MessageSpec& m, const CanFrame& f) noexcept;
/// The CRC stored in the frame.
[[nodiscard]] std::uint32_t stored_checksum(const MessageSpec& m, const CanFrame& f) noexcept;

// Raw bit access (little-endian, LSB at start_bit), exposed for tests and tools.
[[nodiscard]] std::uint64_t get_bits(const std::uint8_t* data, unsigned start, unsigned length) noexcept;
void set_bits(std::uint8_t* data, unsigned start, unsigned length, std::uint64_t raw) noexcept;

// ---- Typed messages -------------------------------------------------------------------------------------------
struct ArmCommandMsg {
  std::uint8_t counter = 0;
  bool hold = false;     ///< hold the current position, ignore q/dq/tau
  bool gripper = false;  ///< close the gripper (grasp); kept while holding
  hal::ArmArray q{};     ///< [rad]
  hal::ArmArray dq{};    ///< [rad/s]
  hal::ArmArray tau{};   ///< [Nm]
};
struct ArmStateMsg {
  std::uint8_t counter = 0;
  std::uint8_t cmd_echo = 0;  ///< counter of the last accepted ARM_CMD
  bool valid = false;
  bool holding = false;
  bool latched = false;
  hal::ArmArray q{};
  hal::ArmArray dq{};
  hal::ArmArray tau{};
};
struct BaseCommandMsg {
  std::uint8_t counter = 0;
  bool stop = false;
  double vx = 0.0, vy = 0.0, wz = 0.0;  ///< [m/s, m/s, rad/s] frame B
};
struct BaseOdomMsg {
  std::uint8_t counter = 0;
  std::uint8_t cmd_echo = 0;  ///< counter of the last accepted BASE_CMD
  bool valid = false;
  bool stopped = false;
  bool latched = false;
  double x = 0.0, y = 0.0, yaw = 0.0;   ///< [m, m, rad] pose of B in W
  double vx = 0.0, vy = 0.0, wz = 0.0;  ///< [m/s, m/s, rad/s] frame B
};
struct StopMsg {
  std::uint8_t counter = 0;
  StopReason reason = StopReason::kUnspecified;
};
struct ClearMsg {
  std::uint8_t counter = 0;
};
struct CtrlHeartbeatMsg {
  std::uint8_t counter = 0;
  NodeState state = NodeState::kInit;
  std::uint16_t faults = 0;  ///< controller link_fault bits (link_monitor.hpp)
};
struct GwHeartbeatMsg {
  std::uint8_t counter = 0;
  NodeState state = NodeState::kInit;
  std::uint8_t latch_reason = 0;  ///< latch_bit
  std::uint16_t rx_corrupt = 0;   ///< frames rejected by the gateway's decoder (saturating)
};

[[nodiscard]] Status encode(const ArmCommandMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const ArmStateMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const BaseCommandMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const BaseOdomMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const StopMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const ClearMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const CtrlHeartbeatMsg& m, CanFrame& out) noexcept;
[[nodiscard]] Status encode(const GwHeartbeatMsg& m, CanFrame& out) noexcept;

[[nodiscard]] Status decode(const CanFrame& f, ArmCommandMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, ArmStateMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, BaseCommandMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, BaseOdomMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, StopMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, ClearMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, CtrlHeartbeatMsg& out) noexcept;
[[nodiscard]] Status decode(const CanFrame& f, GwHeartbeatMsg& out) noexcept;

/// Any protocol message (a tagged struct, not a union: trivially copyable, ~500 bytes).
struct AnyMessage {
  MessageKind kind = MessageKind::kCount;
  ArmCommandMsg arm_cmd;
  ArmStateMsg arm_state;
  BaseCommandMsg base_cmd;
  BaseOdomMsg base_odom;
  StopMsg stop;
  ClearMsg clear;
  CtrlHeartbeatMsg ctrl_hb;
  GwHeartbeatMsg gw_hb;
};

/// Classifies and decodes any frame. kNotFound for an ID that is not in the protocol (or an EFF/RTR/error frame),
/// otherwise as decode_values().
[[nodiscard]] Status decode_any(const CanFrame& f, AnyMessage& out) noexcept;
/// Encodes out.kind's member.
[[nodiscard]] Status encode_any(const AnyMessage& m, CanFrame& out) noexcept;

}  // namespace wbl::protocol
