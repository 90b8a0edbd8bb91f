#include "wbl/protocol/codec.hpp"

#include <cmath>

#include "wbl/protocol/crc.hpp"

namespace wbl::protocol {
namespace {

// Round half away from zero; the caller guarantees |x| < 2^62.
std::int64_t round_to_int(double x) noexcept {
  return static_cast<std::int64_t>(x >= 0.0 ? std::floor(x + 0.5) : std::ceil(x - 0.5));
}

struct RawRange {
  std::int64_t lo, hi;
};

// Raw bounds of a signal: its physical range, intersected with what its bit length can hold.
RawRange raw_range(const SignalSpec& s) noexcept {
  std::int64_t lo = round_to_int((s.min - s.offset) / s.factor);
  std::int64_t hi = round_to_int((s.max - s.offset) / s.factor);
  if (lo > hi) {
    const std::int64_t t = lo;
    lo = hi;
    hi = t;
  }
  const std::int64_t bits_lo = s.is_signed ? -(std::int64_t{1} << (s.length - 1)) : 0;
  const std::int64_t bits_hi = s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1 : (std::int64_t{1} << s.length) - 1;
  return {lo < bits_lo ? bits_lo : lo, hi > bits_hi ? bits_hi : hi};
}

const SignalSpec* checksum_signal(const MessageSpec& m) noexcept {
  for (std::uint8_t i = 0; i < m.signal_count; ++i) {
    if (m.signals[i].kind == SignalKind::kChecksum) return &m.signals[i];
  }
  return nullptr;
}

}  // namespace

std::uint64_t get_bits(const std::uint8_t* data, unsigned start, unsigned length) noexcept {
  std::uint64_t raw = 0;
  for (unsigned i = 0; i < length && i < 64; ++i) {
    const unsigned b = start + i;
    raw |= static_cast<std::uint64_t>((data[b >> 3] >> (b & 7u)) & 1u) << i;
  }
  return raw;
}

void set_bits(std::uint8_t* data, unsigned start, unsigned length, std::uint64_t raw) noexcept {
  for (unsigned i = 0; i < length && i < 64; ++i) {
    const unsigned b = start + i;
    const auto mask = static_cast<std::uint8_t>(1u << (b & 7u));
    if (((raw >> i) & 1u) != 0) {
      data[b >> 3] = static_cast<std::uint8_t>(data[b >> 3] | mask);
    } else {
      data[b >> 3] = static_cast<std::uint8_t>(data[b >> 3] & ~mask);
    }
  }
}

std::uint32_t compute_checksum(const MessageSpec& m, const CanFrame& f) noexcept {
  const SignalSpec* cs = checksum_signal(m);
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(m.id & 0xFFu), static_cast<std::uint8_t>((m.id >> 8) & 0xFFu)};
  const unsigned cs_lo = cs != nullptr ? cs->start_bit / 8u : m.length;
  const unsigned cs_hi = cs != nullptr ? (cs->start_bit + cs->length) / 8u : m.length;  // one past
  const std::uint8_t* d = f.data.data();
  if (m.checksum == ChecksumKind::kCrc8) {
    std::uint8_t crc = crc8_j1850_update(0xFFu, id_bytes, 2);
    crc = crc8_j1850_update(crc, d, cs_lo);
    crc = crc8_j1850_update(crc, d + cs_hi, m.length - cs_hi);
    return static_cast<std::uint8_t>(crc ^ 0xFFu);
  }
  std::uint16_t crc = crc16_ccitt_update(0xFFFFu, id_bytes, 2);
  crc = crc16_ccitt_update(crc, d, cs_lo);
  crc = crc16_ccitt_update(crc, d + cs_hi, m.length - cs_hi);
  return crc;
}

std::uint32_t stored_checksum(const MessageSpec& m, const CanFrame& f) noexcept {
  const SignalSpec* cs = checksum_signal(m);
  return cs == nullptr ? 0u : static_cast<std::uint32_t>(get_bits(f.data.data(), cs->start_bit, cs->length));
}

Status encode_values(const MessageSpec& m, const double* values, CanFrame& out) noexcept {
  // Validate every value first, so a refused message leaves `out` untouched.
  std::int64_t raws[sig::kMaxSignals] = {};
  for (std::uint8_t i = 0; i < m.signal_count && i < sig::kMaxSignals; ++i) {
    const SignalSpec& s = m.signals[i];
    if (s.kind == SignalKind::kChecksum) continue;
    const double v = values[i];
    if (!std::isfinite(v)) return Status::kInvalidArgument;
    const double scaled = (v - s.offset) / s.factor;
    if (!(std::fabs(scaled) < 4.0e18)) return Status::kInvalidArgument;
    const std::int64_t raw = round_to_int(scaled);
    const RawRange r = raw_range(s);
    if (raw < r.lo || raw > r.hi) return Status::kInvalidArgument;
    raws[i] = raw;
  }
  out = CanFrame{};
  out.id = m.id;
  out.len = m.length;
  out.flags = m.fd ? static_cast<std::uint8_t>(frame_flag::kFd | frame_flag::kBrs) : std::uint8_t{0};
  const SignalSpec* cs = nullptr;
  for (std::uint8_t i = 0; i < m.signal_count && i < sig::kMaxSignals; ++i) {
    const SignalSpec& s = m.signals[i];
    if (s.kind == SignalKind::kChecksum) {
      cs = &s;
      continue;
    }
    set_bits(out.data.data(), s.start_bit, s.length, static_cast<std::uint64_t>(raws[i]));
  }
  if (cs != nullptr) set_bits(out.data.data(), cs->start_bit, cs->length, compute_checksum(m, out));
  return Status::kOk;
}

Status decode_values(const MessageSpec& m, const CanFrame& in, double* values) noexcept {
  if ((in.flags & (frame_flag::kExtended | frame_flag::kRtr | frame_flag::kError)) != 0 || in.id != m.id) {
    return Status::kNotFound;
  }
  if (in.is_fd() != m.fd || in.len != m.length) return Status::kSizeMismatch;
  if (compute_checksum(m, in) != stored_checksum(m, in)) return Status::kCorrupt;
  // Every bit no signal covers is reserved and must be zero (so an accepted frame re-encodes to itself).
  std::uint8_t covered[kCanFdMaxLen] = {};
  for (std::uint8_t i = 0; i < m.signal_count; ++i) {
    set_bits(covered, m.signals[i].start_bit, m.signals[i].length, ~std::uint64_t{0});
  }
  for (std::uint8_t b = 0; b < m.length; ++b) {
    if ((in.data[b] & static_cast<std::uint8_t>(~covered[b])) != 0) return Status::kCorrupt;
  }
  for (std::uint8_t i = 0; i < m.signal_count && i < sig::kMaxSignals; ++i) {
    const SignalSpec& s = m.signals[i];
    const std::uint64_t u = get_bits(in.data.data(), s.start_bit, s.length);
    std::int64_t raw = static_cast<std::int64_t>(u);
    if (s.is_signed && s.length < 64 && ((u >> (s.length - 1)) & 1u) != 0) {
      raw = static_cast<std::int64_t>(u | (~std::uint64_t{0} << s.length));
    }
    if (s.kind != SignalKind::kChecksum) {
      const RawRange r = raw_range(s);
      if (raw < r.lo || raw > r.hi) return Status::kInvalidArgument;
    }
    values[i] = static_cast<double>(raw) * s.factor + s.offset;
  }
  return Status::kOk;
}

// ---- Typed wrappers ---------------------------------------------------------------------------------------------
namespace {

constexpr const MessageSpec& kArmCmdSpec = kMessages[static_cast<int>(MessageKind::kArmCmd)];
constexpr const MessageSpec& kArmStateSpec = kMessages[static_cast<int>(MessageKind::kArmState)];
constexpr const MessageSpec& kBaseCmdSpec = kMessages[static_cast<int>(MessageKind::kBaseCmd)];
constexpr const MessageSpec& kOdomSpec = kMessages[static_cast<int>(MessageKind::kBaseOdom)];
constexpr const MessageSpec& kStopSpec = kMessages[static_cast<int>(MessageKind::kStop)];
constexpr const MessageSpec& kClearSpec = kMessages[static_cast<int>(MessageKind::kClear)];
constexpr const MessageSpec& kCtrlHbSpec = kMessages[static_cast<int>(MessageKind::kCtrlHeartbeat)];
constexpr const MessageSpec& kGwHbSpec = kMessages[static_cast<int>(MessageKind::kGwHeartbeat)];

void put_arm(double* v, int q, int dq, int tau, const hal::ArmArray& a, const hal::ArmArray& b,
             const hal::ArmArray& c) noexcept {
  for (int j = 0; j < kArmDof; ++j) {
    v[q + j] = a[static_cast<std::size_t>(j)];
    v[dq + j] = b[static_cast<std::size_t>(j)];
    v[tau + j] = c[static_cast<std::size_t>(j)];
  }
}
void get_arm(const double* v, int q, int dq, int tau, hal::ArmArray& a, hal::ArmArray& b, hal::ArmArray& c) noexcept {
  for (int j = 0; j < kArmDof; ++j) {
    a[static_cast<std::size_t>(j)] = v[q + j];
    b[static_cast<std::size_t>(j)] = v[dq + j];
    c[static_cast<std::size_t>(j)] = v[tau + j];
  }
}
std::uint8_t u8(double v) noexcept { return static_cast<std::uint8_t>(v); }

}  // namespace

Status encode(const ArmCommandMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kArmCmdCounter] = m.counter;
  v[sig::kArmCmdHold] = m.hold ? 1.0 : 0.0;
  v[sig::kArmCmdGripper] = m.gripper ? 1.0 : 0.0;
  put_arm(v, sig::kArmCmdQ, sig::kArmCmdDq, sig::kArmCmdTau, m.q, m.dq, m.tau);
  return encode_values(kArmCmdSpec, v, out);
}
Status decode(const CanFrame& f, ArmCommandMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kArmCmdSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kArmCmdCounter]);
  out.hold = v[sig::kArmCmdHold] != 0.0;
  out.gripper = v[sig::kArmCmdGripper] != 0.0;
  get_arm(v, sig::kArmCmdQ, sig::kArmCmdDq, sig::kArmCmdTau, out.q, out.dq, out.tau);
  return Status::kOk;
}

Status encode(const ArmStateMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kArmStCounter] = m.counter;
  v[sig::kArmStEcho] = m.cmd_echo;
  v[sig::kArmStValid] = m.valid ? 1.0 : 0.0;
  v[sig::kArmStHolding] = m.holding ? 1.0 : 0.0;
  v[sig::kArmStLatched] = m.latched ? 1.0 : 0.0;
  put_arm(v, sig::kArmStQ, sig::kArmStDq, sig::kArmStTau, m.q, m.dq, m.tau);
  return encode_values(kArmStateSpec, v, out);
}
Status decode(const CanFrame& f, ArmStateMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kArmStateSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kArmStCounter]);
  out.cmd_echo = u8(v[sig::kArmStEcho]);
  out.valid = v[sig::kArmStValid] != 0.0;
  out.holding = v[sig::kArmStHolding] != 0.0;
  out.latched = v[sig::kArmStLatched] != 0.0;
  get_arm(v, sig::kArmStQ, sig::kArmStDq, sig::kArmStTau, out.q, out.dq, out.tau);
  return Status::kOk;
}

Status encode(const BaseCommandMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kBaseCmdCounter] = m.counter;
  v[sig::kBaseCmdStop] = m.stop ? 1.0 : 0.0;
  v[sig::kBaseCmdVx] = m.vx;
  v[sig::kBaseCmdVy] = m.vy;
  v[sig::kBaseCmdWz] = m.wz;
  return encode_values(kBaseCmdSpec, v, out);
}
Status decode(const CanFrame& f, BaseCommandMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kBaseCmdSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kBaseCmdCounter]);
  out.stop = v[sig::kBaseCmdStop] != 0.0;
  out.vx = v[sig::kBaseCmdVx];
  out.vy = v[sig::kBaseCmdVy];
  out.wz = v[sig::kBaseCmdWz];
  return Status::kOk;
}

Status encode(const BaseOdomMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kOdomCounter] = m.counter;
  v[sig::kOdomEcho] = m.cmd_echo;
  v[sig::kOdomValid] = m.valid ? 1.0 : 0.0;
  v[sig::kOdomStopped] = m.stopped ? 1.0 : 0.0;
  v[sig::kOdomLatched] = m.latched ? 1.0 : 0.0;
  v[sig::kOdomX] = m.x;
  v[sig::kOdomY] = m.y;
  v[sig::kOdomYaw] = m.yaw;
  v[sig::kOdomVx] = m.vx;
  v[sig::kOdomVy] = m.vy;
  v[sig::kOdomWz] = m.wz;
  return encode_values(kOdomSpec, v, out);
}
Status decode(const CanFrame& f, BaseOdomMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kOdomSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kOdomCounter]);
  out.cmd_echo = u8(v[sig::kOdomEcho]);
  out.valid = v[sig::kOdomValid] != 0.0;
  out.stopped = v[sig::kOdomStopped] != 0.0;
  out.latched = v[sig::kOdomLatched] != 0.0;
  out.x = v[sig::kOdomX];
  out.y = v[sig::kOdomY];
  out.yaw = v[sig::kOdomYaw];
  out.vx = v[sig::kOdomVx];
  out.vy = v[sig::kOdomVy];
  out.wz = v[sig::kOdomWz];
  return Status::kOk;
}

Status encode(const StopMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kStopCounter] = m.counter;
  v[sig::kStopReason] = static_cast<double>(m.reason);
  return encode_values(kStopSpec, v, out);
}
Status decode(const CanFrame& f, StopMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kStopSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kStopCounter]);
  out.reason = static_cast<StopReason>(u8(v[sig::kStopReason]));
  return Status::kOk;
}

Status encode(const ClearMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kClearCounter] = m.counter;
  v[sig::kClearKey] = kClearKey;
  return encode_values(kClearSpec, v, out);
}
Status decode(const CanFrame& f, ClearMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kClearSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kClearCounter]);
  return Status::kOk;
}

Status encode(const CtrlHeartbeatMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kCtrlHbCounter] = m.counter;
  v[sig::kCtrlHbState] = static_cast<double>(m.state);
  v[sig::kCtrlHbFaults] = m.faults;
  return encode_values(kCtrlHbSpec, v, out);
}
Status decode(const CanFrame& f, CtrlHeartbeatMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kCtrlHbSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kCtrlHbCounter]);
  out.state = static_cast<NodeState>(u8(v[sig::kCtrlHbState]));
  out.faults = static_cast<std::uint16_t>(v[sig::kCtrlHbFaults]);
  return Status::kOk;
}

Status encode(const GwHeartbeatMsg& m, CanFrame& out) noexcept {
  double v[sig::kMaxSignals] = {};
  v[sig::kGwHbCounter] = m.counter;
  v[sig::kGwHbState] = static_cast<double>(m.state);
  v[sig::kGwHbLatch] = m.latch_reason;
  v[sig::kGwHbRxCorrupt] = m.rx_corrupt;
  return encode_values(kGwHbSpec, v, out);
}
Status decode(const CanFrame& f, GwHeartbeatMsg& out) noexcept {
  double v[sig::kMaxSignals] = {};
  const Status s = decode_values(kGwHbSpec, f, v);
  if (s != Status::kOk) return s;
  out.counter = u8(v[sig::kGwHbCounter]);
  out.state = static_cast<NodeState>(u8(v[sig::kGwHbState]));
  out.latch_reason = u8(v[sig::kGwHbLatch]);
  out.rx_corrupt = static_cast<std::uint16_t>(v[sig::kGwHbRxCorrupt]);
  return Status::kOk;
}

Status decode_any(const CanFrame& f, AnyMessage& out) noexcept {
  MessageKind k{};
  if ((f.flags & (frame_flag::kExtended | frame_flag::kRtr | frame_flag::kError)) != 0 || !kind_of(f.id, k)) {
    return Status::kNotFound;
  }
  out.kind = k;
  switch (k) {
    case MessageKind::kStop: return decode(f, out.stop);
    case MessageKind::kClear: return decode(f, out.clear);
    case MessageKind::kArmCmd: return decode(f, out.arm_cmd);
    case MessageKind::kBaseCmd: return decode(f, out.base_cmd);
    case MessageKind::kArmState: return decode(f, out.arm_state);
    case MessageKind::kBaseOdom: return decode(f, out.base_odom);
    case MessageKind::kCtrlHeartbeat: return decode(f, out.ctrl_hb);
    case MessageKind::kGwHeartbeat: return decode(f, out.gw_hb);
    case MessageKind::kCount: break;
  }
  return Status::kNotFound;
}

Status encode_any(const AnyMessage& m, CanFrame& out) noexcept {
  switch (m.kind) {
    case MessageKind::kStop: return encode(m.stop, out);
    case MessageKind::kClear: return encode(m.clear, out);
    case MessageKind::kArmCmd: return encode(m.arm_cmd, out);
    case MessageKind::kBaseCmd: return encode(m.base_cmd, out);
    case MessageKind::kArmState: return encode(m.arm_state, out);
    case MessageKind::kBaseOdom: return encode(m.base_odom, out);
    case MessageKind::kCtrlHeartbeat: return encode(m.ctrl_hb, out);
    case MessageKind::kGwHeartbeat: return encode(m.gw_hb, out);
    case MessageKind::kCount: break;
  }
  return Status::kInvalidArgument;
}

}  // namespace wbl::protocol
