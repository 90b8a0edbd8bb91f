#include "wbl/protocol/codec.hpp"

#include <cmath>
#include <limits>
#include <type_traits>

#include "wbl/index.hpp"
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
  const std::int64_t bits_hi =
      s.is_signed ? (std::int64_t{1} << (s.length - 1)) - 1 : (std::int64_t{1} << s.length) - 1;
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
  const std::uint8_t id_bytes[2] = {static_cast<std::uint8_t>(m.id & 0xFFu),
                                    static_cast<std::uint8_t>((m.id >> 8) & 0xFFu)};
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

// ---- Typed messages: one field list per message ----------------------------------------------------------------
// Layout<Msg>::fields() lists each signal of a message once: its index in the catalog's signal table, the catalog's
// name for it, and the struct member it carries. The same list runs three ways: FieldsToValues fills the values
// array encode_values() takes, ValuesToFields reads the array decode_values() fills, and CatalogCheck checks the
// list against the catalog at compile time (the static_asserts below).
namespace {

template <class Msg>
struct Layout;

template <>
struct Layout<ArmCommandMsg> {
  static constexpr MessageKind kKind = MessageKind::kArmCmd;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kArmCmdCounter, "COUNTER", m.counter);
    v.field(sig::kArmCmdHold, "HOLD", m.hold);            // 1 = hold the current position, ignore q/dq/tau
    v.joints(sig::kArmCmdQ, detail::kQNames, m.q);        // [rad]
    v.joints(sig::kArmCmdDq, detail::kDqNames, m.dq);     // [rad/s]
    v.joints(sig::kArmCmdTau, detail::kTauNames, m.tau);  // [Nm]
    v.field(sig::kArmCmdGripper, "GRIPPER", m.gripper);   // 1 = close the gripper (grasp)
  }
};

template <>
struct Layout<ArmStateMsg> {
  static constexpr MessageKind kKind = MessageKind::kArmState;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kArmStCounter, "COUNTER", m.counter);
    v.field(sig::kArmStEcho, "CMD_ECHO", m.cmd_echo);  // counter of the last accepted ARM_CMD
    v.field(sig::kArmStValid, "VALID", m.valid);
    v.field(sig::kArmStHolding, "HOLDING", m.holding);
    v.field(sig::kArmStLatched, "LATCHED", m.latched);
    v.joints(sig::kArmStQ, detail::kQNames, m.q);        // [rad]
    v.joints(sig::kArmStDq, detail::kDqNames, m.dq);     // [rad/s]
    v.joints(sig::kArmStTau, detail::kTauNames, m.tau);  // [Nm]
  }
};

template <>
struct Layout<BaseCommandMsg> {
  static constexpr MessageKind kKind = MessageKind::kBaseCmd;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kBaseCmdCounter, "COUNTER", m.counter);
    v.field(sig::kBaseCmdStop, "STOP", m.stop);  // 1 = zero velocity now
    v.field(sig::kBaseCmdVx, "VX", m.vx);        // [m/s] frame B
    v.field(sig::kBaseCmdVy, "VY", m.vy);        // [m/s] frame B
    v.field(sig::kBaseCmdWz, "WZ", m.wz);        // [rad/s] frame B
  }
};

template <>
struct Layout<BaseOdomMsg> {
  static constexpr MessageKind kKind = MessageKind::kBaseOdom;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kOdomCounter, "COUNTER", m.counter);
    v.field(sig::kOdomEcho, "CMD_ECHO", m.cmd_echo);  // counter of the last accepted BASE_CMD
    v.field(sig::kOdomValid, "VALID", m.valid);
    v.field(sig::kOdomStopped, "STOPPED", m.stopped);
    v.field(sig::kOdomLatched, "LATCHED", m.latched);
    v.field(sig::kOdomX, "X", m.x);        // [m] pose of B in W
    v.field(sig::kOdomY, "Y", m.y);        // [m]
    v.field(sig::kOdomYaw, "YAW", m.yaw);  // [rad]
    v.field(sig::kOdomVx, "VX", m.vx);     // [m/s] frame B
    v.field(sig::kOdomVy, "VY", m.vy);     // [m/s] frame B
    v.field(sig::kOdomWz, "WZ", m.wz);     // [rad/s] frame B
  }
};

template <>
struct Layout<StopMsg> {
  static constexpr MessageKind kKind = MessageKind::kStop;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kStopCounter, "COUNTER", m.counter);
    v.field(sig::kStopReason, "REASON", m.reason);  // StopReason
  }
};

template <>
struct Layout<ClearMsg> {
  static constexpr MessageKind kKind = MessageKind::kClear;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kClearCounter, "COUNTER", m.counter);
    v.constant(sig::kClearKey, "KEY", kClearKey);  // not a member: decode_values() already accepts only this key
  }
};

template <>
struct Layout<CtrlHeartbeatMsg> {
  static constexpr MessageKind kKind = MessageKind::kCtrlHeartbeat;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kCtrlHbCounter, "COUNTER", m.counter);
    v.field(sig::kCtrlHbState, "STATE", m.state);     // NodeState
    v.field(sig::kCtrlHbFaults, "FAULTS", m.faults);  // link_fault bits (link_monitor.hpp)
  }
};

template <>
struct Layout<GwHeartbeatMsg> {
  static constexpr MessageKind kKind = MessageKind::kGwHeartbeat;
  template <class V, class M>
  static constexpr void fields(V& v, M& m) noexcept {
    v.field(sig::kGwHbCounter, "COUNTER", m.counter);
    v.field(sig::kGwHbState, "STATE", m.state);                // NodeState
    v.field(sig::kGwHbLatch, "LATCH_REASON", m.latch_reason);  // latch_bit
    v.field(sig::kGwHbRxCorrupt, "RX_CORRUPT", m.rx_corrupt);  // [frames] saturating count
  }
};

constexpr std::size_t at(int index) noexcept { return to_index(index); }

/// Encoder: message fields -> physical values (booleans 0/1, enums their code).
struct FieldsToValues {
  double* values;
  template <class T>
  void field(int i, const char* /*name*/, const T& x) noexcept {
    values[at(i)] = static_cast<double>(x);
  }
  void joints(int i, const char* const (&/*names*/)[kArmDof], const hal::ArmArray& x) noexcept {
    for (int j = 0; j < kArmDof; ++j) values[at(i + j)] = x[at(j)];
  }
  void constant(int i, const char* /*name*/, double x) noexcept { values[at(i)] = x; }
};

/// Decoder: physical values (in range: decode_values() checked them) -> message fields.
struct ValuesToFields {
  const double* values;
  template <class T>
  void field(int i, const char* /*name*/, T& x) noexcept {
    const double v = values[at(i)];
    if constexpr (std::is_same_v<T, bool>) {
      x = v != 0.0;
    } else if constexpr (std::is_enum_v<T>) {
      x = static_cast<T>(static_cast<std::underlying_type_t<T>>(v));
    } else {
      x = static_cast<T>(v);
    }
  }
  void joints(int i, const char* const (&/*names*/)[kArmDof], hal::ArmArray& x) noexcept {
    for (int j = 0; j < kArmDof; ++j) x[at(j)] = values[at(i + j)];
  }
  void constant(int /*i*/, const char* /*name*/, double /*x*/) noexcept {}
};

// Not constexpr on purpose: CatalogCheck calls it where a field list disagrees with the catalog, which makes the
// static_assert below non-constant, and the compiler then names the offending fields() line.
void field_list_disagrees_with_catalog() noexcept {}

constexpr bool same_name(const char* a, const char* b) noexcept {
  for (; *a != '\0' && *a == *b; ++a, ++b) {
  }
  return *a == *b;
}

/// Compile-time check of a field list: every index names the catalog signal the list says, with a type that holds
/// the signal's range, and every signal but the checksum is listed exactly once.
struct CatalogCheck {
  const MessageSpec* m;
  bool listed[sig::kMaxSignals] = {};

  template <class T>
  constexpr void field(int i, const char* name, const T& /*x*/) noexcept {
    const SignalSpec& s = claim(i, name);
    if (!holds<T>(s)) field_list_disagrees_with_catalog();
  }
  constexpr void joints(int i, const char* const (&names)[kArmDof], const hal::ArmArray& /*x*/) noexcept {
    for (int j = 0; j < kArmDof; ++j) {
      if (claim(i + j, names[j]).kind != SignalKind::kValue) field_list_disagrees_with_catalog();
    }
  }
  constexpr void constant(int i, const char* name, double x) noexcept {
    const SignalSpec& s = claim(i, name);
    if (!(x >= s.min && x <= s.max)) field_list_disagrees_with_catalog();
  }
  [[nodiscard]] constexpr bool every_signal_listed() const noexcept {
    for (int i = 0; i < m->signal_count; ++i) {
      if (!listed[at(i)] && m->signals[i].kind != SignalKind::kChecksum) return false;
    }
    return true;
  }

 private:
  constexpr const SignalSpec& claim(int i, const char* name) noexcept {
    if (i < 0 || i >= m->signal_count || i >= sig::kMaxSignals) {
      field_list_disagrees_with_catalog();
      return m->signals[0];
    }
    const SignalSpec& s = m->signals[i];
    if (listed[at(i)] || s.kind == SignalKind::kChecksum || !same_name(s.name, name)) {
      field_list_disagrees_with_catalog();
    }
    listed[at(i)] = true;
    return s;
  }
  template <class T>
  static constexpr bool holds(const SignalSpec& s) noexcept {
    if constexpr (std::is_same_v<T, bool>) {
      return s.kind == SignalKind::kFlag;
    } else if constexpr (std::is_enum_v<T>) {
      return s.kind == SignalKind::kEnum && s.factor == 1.0 && s.offset == 0.0 && s.min >= 0.0 &&
             s.max <= static_cast<double>(std::numeric_limits<std::underlying_type_t<T>>::max());
    } else if constexpr (std::is_integral_v<T>) {
      return s.factor == 1.0 && s.offset == 0.0 && s.min >= static_cast<double>(std::numeric_limits<T>::min()) &&
             s.max <= static_cast<double>(std::numeric_limits<T>::max());
    } else {
      return s.kind == SignalKind::kValue;
    }
  }
};

template <class Msg>
constexpr bool fields_match_catalog() noexcept {
  Msg msg{};
  CatalogCheck check{&spec(Layout<Msg>::kKind)};
  Layout<Msg>::fields(check, msg);
  return check.every_signal_listed();
}
static_assert(fields_match_catalog<ArmCommandMsg>(), "ARM_CMD field list does not match kArmCmdSignals");
static_assert(fields_match_catalog<ArmStateMsg>(), "ARM_STATE field list does not match kArmStateSignals");
static_assert(fields_match_catalog<BaseCommandMsg>(), "BASE_CMD field list does not match kBaseCmdSignals");
static_assert(fields_match_catalog<BaseOdomMsg>(), "BASE_ODOM field list does not match kBaseOdomSignals");
static_assert(fields_match_catalog<StopMsg>(), "STOP field list does not match kStopSignals");
static_assert(fields_match_catalog<ClearMsg>(), "CLEAR field list does not match kClearSignals");
static_assert(fields_match_catalog<CtrlHeartbeatMsg>(), "CTRL_HEARTBEAT field list does not match kCtrlHbSignals");
static_assert(fields_match_catalog<GwHeartbeatMsg>(), "GW_HEARTBEAT field list does not match kGwHbSignals");

template <class Msg>
Status encode_fields(const Msg& m, CanFrame& out) noexcept {
  double values[sig::kMaxSignals] = {};
  FieldsToValues to_values{values};
  Layout<Msg>::fields(to_values, m);
  return encode_values(spec(Layout<Msg>::kKind), values, out);
}

// `out` is written only when the frame is accepted.
template <class Msg>
Status decode_fields(const CanFrame& f, Msg& out) noexcept {
  double values[sig::kMaxSignals] = {};
  const Status s = decode_values(spec(Layout<Msg>::kKind), f, values);
  if (s != Status::kOk) return s;
  ValuesToFields to_fields{values};
  Layout<Msg>::fields(to_fields, out);
  return Status::kOk;
}

}  // namespace

Status encode(const ArmCommandMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const ArmStateMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const BaseCommandMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const BaseOdomMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const StopMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const ClearMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const CtrlHeartbeatMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }
Status encode(const GwHeartbeatMsg& m, CanFrame& out) noexcept { return encode_fields(m, out); }

Status decode(const CanFrame& f, ArmCommandMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, ArmStateMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, BaseCommandMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, BaseOdomMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, StopMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, ClearMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, CtrlHeartbeatMsg& out) noexcept { return decode_fields(f, out); }
Status decode(const CanFrame& f, GwHeartbeatMsg& out) noexcept { return decode_fields(f, out); }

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
