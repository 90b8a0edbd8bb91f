#pragma once
/// @file catalog.hpp
/// The gateway protocol's message table (tools/can/PROTOCOL.md, tools/can/wbl_gateway.dbc): every frame's ID, length,
/// format, period, sender and signal layout. The codec, the DBC file, the bus-load budget and the fuzz oracle all
/// read this one table, so the layout lives in exactly one place.
///
/// Bus: one CAN FD bus, 1 Mbit/s arbitration, 5 Mbit/s data (BRS). Safety/liveness frames (STOP, CLEAR, heartbeats)
/// are classic CAN so that any node, including a classic-only e-stop node, can produce them; the cyclic command and
/// state frames are CAN FD with BRS (the 7-joint arm at 1 kHz does not fit classic CAN, ISO 11898-1 frame sizes).
/// Signals: little-endian (DBC "@1"), start bit = bit index of the LSB, physical = raw * factor + offset.
#include <array>
#include <cstdint>

#include "wbl/config.hpp"
#include "wbl/index.hpp"

namespace wbl::protocol {

static_assert(kArmDof == 7, "the gateway protocol carries exactly 7 arm joints (Q1..Q7); extend the table first");

/// Bus bit rates the load budget is computed for (PROTOCOL.md §3).
inline constexpr std::uint32_t kNominalBitrate = 1'000'000;  ///< [bit/s] arbitration phase
inline constexpr std::uint32_t kDataBitrate = 5'000'000;     ///< [bit/s] FD data phase (BRS)
inline constexpr double kMaxBusLoad = 0.50;                  ///< budget: worst-case stuffing, all cyclic + event frames

/// 11-bit identifiers: lower = higher priority.
namespace msg_id {
inline constexpr std::uint32_t kStop = 0x010;           ///< controller (or any node) -> gateway: stop now, latched
inline constexpr std::uint32_t kClear = 0x011;          ///< controller -> gateway: clear the latched stop
inline constexpr std::uint32_t kArmCmd = 0x100;         ///< controller -> gateway, 1 kHz
inline constexpr std::uint32_t kBaseCmd = 0x101;        ///< controller -> gateway, 500 Hz
inline constexpr std::uint32_t kArmState = 0x200;       ///< gateway -> controller, 1 kHz
inline constexpr std::uint32_t kBaseOdom = 0x201;       ///< gateway -> controller, 500 Hz
inline constexpr std::uint32_t kCtrlHeartbeat = 0x700;  ///< controller -> gateway, 10 Hz
inline constexpr std::uint32_t kGwHeartbeat = 0x701;    ///< gateway -> controller, 10 Hz
}  // namespace msg_id

/// Key the CLEAR frame must carry (a random bit pattern cannot clear a latched stop by accident).
inline constexpr std::uint16_t kClearKey = 0xC1EA;

enum class Node : std::uint8_t { kController, kGateway };

enum class SignalKind : std::uint8_t {
  kValue,     ///< fixed-point physical value
  kFlag,      ///< 1-bit boolean
  kEnum,      ///< small unsigned code (VAL_ table in the DBC)
  kCounter,   ///< rolling 8-bit counter (COUNTER)
  kEcho,      ///< last accepted command counter, echoed by a state frame
  kChecksum,  ///< CRC (CHECKSUM), see crc.hpp
};

struct SignalSpec {
  const char* name;
  std::uint16_t start_bit;  ///< LSB bit index (byte * 8 + bit), little-endian
  std::uint8_t length;      ///< [bit] 1..32
  bool is_signed;           ///< two's complement raw value
  double factor;            ///< physical = raw * factor + offset
  double offset;
  double min;  ///< physical range: the decoder rejects, the encoder refuses values outside it
  double max;
  const char* unit;
  SignalKind kind;
};

enum class ChecksumKind : std::uint8_t { kCrc8, kCrc16 };

struct MessageSpec {
  const char* name;
  std::uint32_t id;
  std::uint8_t length;             ///< [byte] exact payload length (the decoder rejects any other)
  bool fd;                         ///< CAN FD frame (with BRS)
  std::uint32_t period_us;         ///< [us] cycle time; 0 = event frame
  std::uint32_t budget_period_us;  ///< [us] shortest interval the sender may use (bus-load budget)
  Node sender;
  const SignalSpec* signals;
  std::uint8_t signal_count;
  ChecksumKind checksum;
  const char* comment;
};

// ---- Signal layouts -------------------------------------------------------------------------------------------
namespace detail {

inline constexpr const char* kQNames[kArmDof] = {"Q1", "Q2", "Q3", "Q4", "Q5", "Q6", "Q7"};
inline constexpr const char* kDqNames[kArmDof] = {"DQ1", "DQ2", "DQ3", "DQ4", "DQ5", "DQ6", "DQ7"};
inline constexpr const char* kTauNames[kArmDof] = {"TAU1", "TAU2", "TAU3", "TAU4", "TAU5", "TAU6", "TAU7"};

constexpr SignalSpec counter(std::uint16_t start) {
  return {"COUNTER", start, 8, false, 1.0, 0.0, 0.0, 255.0, "", SignalKind::kCounter};
}
constexpr SignalSpec echo(std::uint16_t start) {
  return {"CMD_ECHO", start, 8, false, 1.0, 0.0, 0.0, 255.0, "", SignalKind::kEcho};
}
constexpr SignalSpec flag(const char* name, std::uint16_t start) {
  return {name, start, 1, false, 1.0, 0.0, 0.0, 1.0, "", SignalKind::kFlag};
}
constexpr SignalSpec crc8(std::uint16_t start) {
  return {"CHECKSUM", start, 8, false, 1.0, 0.0, 0.0, 255.0, "", SignalKind::kChecksum};
}
constexpr SignalSpec crc16(std::uint16_t start) {
  return {"CHECKSUM", start, 16, false, 1.0, 0.0, 0.0, 65535.0, "", SignalKind::kChecksum};
}

// Arm fixed point: q int32 1e-6 rad, dq int16 1e-3 rad/s, tau int16 0.01 Nm (Panda: |q| < 3.0 rad,
// |dq| < 2.62 rad/s, |tau| < 87 Nm; the ranges leave margin but reject garbage).
inline constexpr double kQFactor = 1e-6, kQLimit = 4.0;
inline constexpr double kDqFactor = 1e-3, kDqLimit = 10.0;
inline constexpr double kTauFactor = 1e-2, kTauLimit = 200.0;

/// [first signal index of Q] = head; arm block of 21 signals starting at bit q_bit (q) / dq_bit / tau_bit.
template <std::size_t N>
constexpr void arm_block(std::array<SignalSpec, N>& s, std::size_t head, std::uint16_t q_bit, std::uint16_t dq_bit,
                         std::uint16_t tau_bit) {
  for (std::size_t j = 0; j < kArmDof; ++j) {
    s[head + j] = {kQNames[j], static_cast<std::uint16_t>(q_bit + 32 * j),
                   32,         true,
                   kQFactor,   0.0,
                   -kQLimit,   kQLimit,
                   "rad",      SignalKind::kValue};
    s[head + kArmDof + j] = {kDqNames[j], static_cast<std::uint16_t>(dq_bit + 16 * j),
                             16,          true,
                             kDqFactor,   0.0,
                             -kDqLimit,   kDqLimit,
                             "rad/s",     SignalKind::kValue};
    s[head + 2 * kArmDof + j] = {kTauNames[j], static_cast<std::uint16_t>(tau_bit + 16 * j),
                                 16,           true,
                                 kTauFactor,   0.0,
                                 -kTauLimit,   kTauLimit,
                                 "Nm",         SignalKind::kValue};
  }
}

constexpr std::array<SignalSpec, 25> make_arm_cmd() {
  std::array<SignalSpec, 25> s{};
  s[0] = counter(0);
  s[1] = flag("HOLD", 8);
  arm_block(s, 2, 16, 240, 352);  // bytes 2..29 q, 30..43 dq, 44..57 tau; 58..61 reserved
  s[23] = flag("GRIPPER", 9);     // 1 = close the Franka Hand (grasp), 0 = open; kept while HOLD
  s[24] = crc16(496);             // bytes 62..63
  return s;
}

constexpr std::array<SignalSpec, 27> make_arm_state() {
  std::array<SignalSpec, 27> s{};
  s[0] = counter(0);
  s[1] = echo(8);
  s[2] = flag("VALID", 16);
  s[3] = flag("HOLDING", 17);
  s[4] = flag("LATCHED", 18);
  arm_block(s, 5, 32, 256, 368);  // bytes 4..31 q, 32..45 dq, 46..59 tau; 60..61 reserved
  s[26] = crc16(496);
  return s;
}

}  // namespace detail

/// Signal index layout of each message (the order of the values array in encode_values/decode_values).
namespace sig {
inline constexpr int kArmCmdCounter = 0, kArmCmdHold = 1, kArmCmdQ = 2, kArmCmdDq = 9, kArmCmdTau = 16,
                     kArmCmdGripper = 23, kArmCmdChecksum = 24;
inline constexpr int kArmStCounter = 0, kArmStEcho = 1, kArmStValid = 2, kArmStHolding = 3, kArmStLatched = 4,
                     kArmStQ = 5, kArmStDq = 12, kArmStTau = 19, kArmStChecksum = 26;
inline constexpr int kBaseCmdCounter = 0, kBaseCmdStop = 1, kBaseCmdVx = 2, kBaseCmdVy = 3, kBaseCmdWz = 4,
                     kBaseCmdChecksum = 5;
inline constexpr int kOdomCounter = 0, kOdomEcho = 1, kOdomValid = 2, kOdomStopped = 3, kOdomLatched = 4, kOdomX = 5,
                     kOdomY = 6, kOdomYaw = 7, kOdomVx = 8, kOdomVy = 9, kOdomWz = 10, kOdomChecksum = 11;
inline constexpr int kStopCounter = 0, kStopReason = 1, kStopChecksum = 2;
inline constexpr int kClearCounter = 0, kClearKey = 1, kClearChecksum = 2;
inline constexpr int kCtrlHbCounter = 0, kCtrlHbState = 1, kCtrlHbFaults = 2, kCtrlHbChecksum = 3;
inline constexpr int kGwHbCounter = 0, kGwHbState = 1, kGwHbLatch = 2, kGwHbRxCorrupt = 3, kGwHbChecksum = 4;
inline constexpr int kMaxSignals = 27;
}  // namespace sig

inline constexpr std::array<SignalSpec, 25> kArmCmdSignals = detail::make_arm_cmd();
inline constexpr std::array<SignalSpec, 27> kArmStateSignals = detail::make_arm_state();
inline constexpr std::array<SignalSpec, 6> kBaseCmdSignals = {{
    detail::counter(0),
    detail::flag("STOP", 8),
    {"VX", 16, 16, true, 1e-3, 0.0, -5.0, 5.0, "m/s", SignalKind::kValue},
    {"VY", 32, 16, true, 1e-3, 0.0, -5.0, 5.0, "m/s", SignalKind::kValue},
    {"WZ", 48, 16, true, 1e-3, 0.0, -10.0, 10.0, "rad/s", SignalKind::kValue},
    detail::crc16(80),  // bytes 8..9 reserved
}};
inline constexpr std::array<SignalSpec, 12> kBaseOdomSignals = {{
    detail::counter(0),
    detail::echo(8),
    detail::flag("VALID", 16),
    detail::flag("STOPPED", 17),
    detail::flag("LATCHED", 18),
    {"X", 32, 32, true, 1e-6, 0.0, -2000.0, 2000.0, "m", SignalKind::kValue},
    {"Y", 64, 32, true, 1e-6, 0.0, -2000.0, 2000.0, "m", SignalKind::kValue},
    {"YAW", 96, 32, true, 1e-6, 0.0, -2000.0, 2000.0, "rad", SignalKind::kValue},
    {"VX", 128, 16, true, 1e-3, 0.0, -5.0, 5.0, "m/s", SignalKind::kValue},
    {"VY", 144, 16, true, 1e-3, 0.0, -5.0, 5.0, "m/s", SignalKind::kValue},
    {"WZ", 160, 16, true, 1e-3, 0.0, -10.0, 10.0, "rad/s", SignalKind::kValue},
    detail::crc16(176),
}};
inline constexpr std::array<SignalSpec, 3> kStopSignals = {{
    detail::counter(0),
    {"REASON", 8, 8, false, 1.0, 0.0, 0.0, 3.0, "", SignalKind::kEnum},
    detail::crc8(56),  // bytes 2..6 reserved
}};
inline constexpr std::array<SignalSpec, 3> kClearSignals = {{
    detail::counter(0),
    {"KEY", 8, 16, false, 1.0, 0.0, static_cast<double>(kClearKey), static_cast<double>(kClearKey), "",
     SignalKind::kEnum},
    detail::crc8(56),
}};
inline constexpr std::array<SignalSpec, 4> kCtrlHbSignals = {{
    detail::counter(0),
    {"STATE", 8, 8, false, 1.0, 0.0, 0.0, 2.0, "", SignalKind::kEnum},
    {"FAULTS", 16, 16, false, 1.0, 0.0, 0.0, 65535.0, "", SignalKind::kEnum},
    detail::crc8(56),
}};
inline constexpr std::array<SignalSpec, 5> kGwHbSignals = {{
    detail::counter(0),
    {"STATE", 8, 8, false, 1.0, 0.0, 0.0, 2.0, "", SignalKind::kEnum},
    {"LATCH_REASON", 16, 8, false, 1.0, 0.0, 0.0, 255.0, "", SignalKind::kEnum},
    {"RX_CORRUPT", 24, 16, false, 1.0, 0.0, 0.0, 65535.0, "", SignalKind::kValue},
    detail::crc8(56),
}};

/// Index of each message in kMessages.
enum class MessageKind : std::uint8_t {
  kStop = 0,
  kClear,
  kArmCmd,
  kBaseCmd,
  kArmState,
  kBaseOdom,
  kCtrlHeartbeat,
  kGwHeartbeat,
  kCount
};
inline constexpr int kMessageCount = static_cast<int>(MessageKind::kCount);

inline constexpr std::array<MessageSpec, kMessageCount> kMessages = {{
    {"STOP", msg_id::kStop, 8, false, 0, 10'000, Node::kController, kStopSignals.data(), kStopSignals.size(),
     ChecksumKind::kCrc8, "Stop now: base zero velocity, arm hold; latched until CLEAR. Any frame on this ID stops."},
    {"CLEAR", msg_id::kClear, 8, false, 0, 100'000, Node::kController, kClearSignals.data(), kClearSignals.size(),
     ChecksumKind::kCrc8, "Clears the gateway's latched stop (KEY must be 0xC1EA)."},
    {"ARM_CMD", msg_id::kArmCmd, 64, true, 1'000, 1'000, Node::kController, kArmCmdSignals.data(),
     kArmCmdSignals.size(), ChecksumKind::kCrc16,
     "Arm joint impedance command q*, dq*, tau (HOLD = hold position); GRIPPER = close the hand."},
    {"BASE_CMD", msg_id::kBaseCmd, 12, true, 2'000, 2'000, Node::kController, kBaseCmdSignals.data(),
     kBaseCmdSignals.size(), ChecksumKind::kCrc16, "Base body-frame twist (STOP = zero velocity now)."},
    {"ARM_STATE", msg_id::kArmState, 64, true, 1'000, 1'000, Node::kGateway, kArmStateSignals.data(),
     kArmStateSignals.size(), ChecksumKind::kCrc16, "Measured arm joint state; CMD_ECHO = last accepted ARM_CMD."},
    {"BASE_ODOM", msg_id::kBaseOdom, 24, true, 2'000, 2'000, Node::kGateway, kBaseOdomSignals.data(),
     kBaseOdomSignals.size(), ChecksumKind::kCrc16, "Base odometry (pose in W, twist in B); CMD_ECHO = last BASE_CMD."},
    {"CTRL_HEARTBEAT", msg_id::kCtrlHeartbeat, 8, false, 100'000, 100'000, Node::kController, kCtrlHbSignals.data(),
     kCtrlHbSignals.size(), ChecksumKind::kCrc8, "Controller liveness and fault bits."},
    {"GW_HEARTBEAT", msg_id::kGwHeartbeat, 8, false, 100'000, 100'000, Node::kGateway, kGwHbSignals.data(),
     kGwHbSignals.size(), ChecksumKind::kCrc8, "Gateway liveness, latch reasons, corrupt-frame count."},
}};

[[nodiscard]] constexpr const MessageSpec& spec(MessageKind k) noexcept { return kMessages[to_index(k)]; }

/// Message kind of an 11-bit identifier; false if the ID is not in the protocol.
[[nodiscard]] constexpr bool kind_of(std::uint32_t id, MessageKind& out) noexcept {
  for (std::size_t i = 0; i < kMessages.size(); ++i) {
    if (kMessages[i].id == id) {
      out = static_cast<MessageKind>(i);
      return true;
    }
  }
  return false;
}

/// STOP reasons (REASON signal).
enum class StopReason : std::uint8_t { kUnspecified = 0, kLinkFault = 1, kOperator = 2, kShutdown = 3 };
/// CTRL_HEARTBEAT / GW_HEARTBEAT STATE.
enum class NodeState : std::uint8_t { kInit = 0, kRunning = 1, kFaulted = 2 };

/// GW_HEARTBEAT LATCH_REASON bits (why the gateway is latched).
namespace latch_bit {
inline constexpr std::uint8_t kStopFrame = 0x01;           ///< a STOP frame arrived
inline constexpr std::uint8_t kCommandTimeout = 0x02;      ///< no valid ARM_CMD / BASE_CMD within the timeout
inline constexpr std::uint8_t kHeartbeatTimeout = 0x04;    ///< no valid CTRL_HEARTBEAT within its timeout
inline constexpr std::uint8_t kSequence = 0x08;            ///< command counter jumped by more than allowed
inline constexpr std::uint8_t kImplausibleCommand = 0x10;  ///< a command no robot can follow (plausibility.hpp)
inline constexpr std::uint8_t kTwoSenders = 0x20;          ///< two sources on a command ID
}  // namespace latch_bit

}  // namespace wbl::protocol
