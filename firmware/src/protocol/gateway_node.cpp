#include "wbl/protocol/gateway_node.hpp"

#include "wbl/protocol/detail/flag_names.hpp"

namespace wbl::protocol {

namespace {
constexpr detail::NamedBit kLatchNames[] = {
    {latch_bit::kStopFrame, "stop frame"},
    {latch_bit::kCommandTimeout, "command timeout"},
    {latch_bit::kHeartbeatTimeout, "controller heartbeat timeout"},
    {latch_bit::kSequence, "command counter jump"},
    {latch_bit::kImplausibleCommand, "implausible command"},
    {latch_bit::kTwoSenders, "two senders on a command ID"},
};
}  // namespace

const char* latch_reason_name(std::uint8_t bit) noexcept {
  for (const auto& n : kLatchNames) {
    if (n.bit == bit) return n.name;
  }
  return "unknown";
}

std::size_t describe_latch_reasons(std::uint8_t reasons, char* buf, std::size_t size) noexcept {
  return detail::join_flag_names(kLatchNames, sizeof(kLatchNames) / sizeof(kLatchNames[0]), reasons, buf, size);
}

Status GatewayConfig::validate() const noexcept {
  if (command_timeout_us == 0 || heartbeat_timeout_us == 0 || max_counter_delta == 0 || arm_state_period_us == 0 ||
      base_odom_period_us == 0 || heartbeat_period_us == 0 || limits.validate() != Status::kOk ||
      two_sender_resumes == 0) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

Status GatewayNode::configure(const GatewayConfig& cfg) noexcept {
  if (cfg.validate() != Status::kOk) return Status::kInvalidConfig;
  cfg_ = cfg;
  configured_ = true;
  reset(0);
  return Status::kOk;
}

void GatewayNode::reset(hal::TimeUs now) noexcept {
  mode_ = GatewayMode::kIdle;
  latch_reason_ = 0;
  latch_us_ = 0;
  arm_ = Stream{};
  base_ = Stream{};
  finding_ = PlausibilityFinding{};
  finding_kind_ = MessageKind::kCount;
  hb_seen_ = false;
  hb_last_us_ = 0;
  hb_seq_.reset();
  next_arm_us_ = next_odom_us_ = next_hb_us_ = now;
}

void GatewayNode::latch(std::uint8_t reason, hal::TimeUs now) noexcept {
  if (mode_ != GatewayMode::kLatched) latch_us_ = now;
  mode_ = GatewayMode::kLatched;
  latch_reason_ = static_cast<std::uint8_t>(latch_reason_ | reason);
  arm_.following = false;
  base_.following = false;
}

bool GatewayNode::accept_counter(Stream& s, std::uint8_t counter, hal::TimeUs now) noexcept {
  std::uint8_t lost = 0;
  switch (s.seq.check(counter, cfg_.max_counter_delta, lost)) {
    case SeqResult::kRepeated: ++stats_.repeated; return false;
    case SeqResult::kJump: latch(latch_bit::kSequence, now); return false;
    case SeqResult::kFirst:
    case SeqResult::kOk: break;
  }
  stats_.lost += lost;
  s.last_us = now;
  s.echo = counter;
  s.have_cmd = true;
  s.repeats.on_advance();
  if (s.repeats.suspicious(cfg_.two_sender_resumes)) latch(latch_bit::kTwoSenders, now);
  return true;
}

hal::TimeUs GatewayNode::elapsed(const Stream& s, std::uint8_t counter, hal::TimeUs period_us,
                                 hal::TimeUs now) noexcept {
  const auto steps = static_cast<std::uint8_t>(counter - s.seq.last());
  const hal::TimeUs by_counter = static_cast<hal::TimeUs>(steps) * period_us;
  const hal::TimeUs by_clock = now > s.last_us ? now - s.last_us : 0;
  return by_counter > by_clock ? by_counter : by_clock;
}

Status GatewayNode::screen(Stream& s, std::uint8_t counter, bool same, const PlausibilityFinding& f, MessageKind kind,
                           hal::TimeUs now) noexcept {
  if (s.have_cmd && s.seq.has_last() && counter == s.seq.last()) {
    if (same) {
      ++stats_.repeated;
    } else {
      ++stats_.conflicting;  // one sender repeats a frame only bit for bit
      latch(latch_bit::kTwoSenders, now);
    }
    s.repeats.on_repeat();
    return Status::kStale;
  }
  if (!f.ok()) {  // refused before its counter is consumed: the genuine command with that counter still counts
    ++stats_.implausible;
    if (finding_.ok()) {
      finding_ = f;
      finding_kind_ = kind;
    }
    latch(latch_bit::kImplausibleCommand, now);
    return Status::kInvalidArgument;
  }
  return Status::kOk;
}

Status GatewayNode::on_frame(const CanFrame& f, hal::TimeUs now) noexcept {
  AnyMessage m{};
  const Status st = decode_any(f, m);
  // Fail-safe: anything on the STOP identifier stops, even if it does not decode.
  if (f.id == msg_id::kStop && (f.flags & (frame_flag::kExtended | frame_flag::kError)) == 0) {
    ++stats_.stops;
    if (st != Status::kOk) ++stats_.corrupt;
    latch(latch_bit::kStopFrame, now);
    return st;
  }
  if (st == Status::kNotFound) {
    ++stats_.unknown;
    return st;
  }
  if (st != Status::kOk) {
    ++stats_.corrupt;
    return st;
  }
  switch (m.kind) {
    case MessageKind::kArmCmd: {
      const ArmCommandMsg* prev = arm_.have_cmd ? &arm_cmd_ : nullptr;
      const hal::TimeUs dt =
          arm_.have_cmd ? elapsed(arm_, m.arm_cmd.counter, spec(MessageKind::kArmCmd).period_us, now) : 0;
      const Status sc = screen(arm_, m.arm_cmd.counter, prev != nullptr && same_content(m.arm_cmd, *prev),
                               check_arm_command(cfg_.limits, m.arm_cmd, prev, dt), MessageKind::kArmCmd, now);
      if (sc != Status::kOk) return sc;
      if (!accept_counter(arm_, m.arm_cmd.counter, now)) return Status::kStale;
      ++stats_.arm_cmds;
      arm_cmd_ = m.arm_cmd;
      if (mode_ != GatewayMode::kLatched) {
        arm_.following = true;
        mode_ = GatewayMode::kActive;
      }
      return Status::kOk;
    }
    case MessageKind::kBaseCmd: {
      const Status sc = screen(base_, m.base_cmd.counter, base_.have_cmd && same_content(m.base_cmd, base_cmd_),
                               check_base_command(cfg_.limits, m.base_cmd), MessageKind::kBaseCmd, now);
      if (sc != Status::kOk) return sc;
      if (!accept_counter(base_, m.base_cmd.counter, now)) return Status::kStale;
      ++stats_.base_cmds;
      base_cmd_ = m.base_cmd;
      if (mode_ != GatewayMode::kLatched) {
        base_.following = true;
        mode_ = GatewayMode::kActive;
      }
      return Status::kOk;
    }
    case MessageKind::kClear:
      ++stats_.clears;
      // Explicit clear: back to idle; each stream is followed again from its next valid command (new sequence).
      mode_ = GatewayMode::kIdle;
      latch_reason_ = 0;
      arm_.following = base_.following = false;
      arm_.seq.reset();
      base_.seq.reset();
      arm_.have_cmd = base_.have_cmd = false;
      arm_.repeats.reset();
      base_.repeats.reset();
      finding_ = PlausibilityFinding{};
      finding_kind_ = MessageKind::kCount;
      hb_seen_ = false;
      hb_seq_.reset();
      return Status::kOk;
    case MessageKind::kCtrlHeartbeat: {
      std::uint8_t lost = 0;
      if (hb_seq_.check(m.ctrl_hb.counter, 255, lost) == SeqResult::kRepeated) {
        ++stats_.repeated;
        return Status::kStale;
      }
      hb_seen_ = true;
      hb_last_us_ = now;
      return Status::kOk;
    }
    default:
      ++stats_.unknown;  // a frame only the gateway sends (another gateway on the bus?) is ignored
      return Status::kNotFound;
  }
}

void GatewayNode::step(hal::TimeUs now, GatewayOutput& out) noexcept {
  const auto expired = [now](hal::TimeUs last, hal::TimeUs timeout) { return now > last && now - last > timeout; };
  if (mode_ != GatewayMode::kLatched) {
    if ((arm_.following && expired(arm_.last_us, cfg_.command_timeout_us)) ||
        (base_.following && expired(base_.last_us, cfg_.command_timeout_us))) {
      latch(latch_bit::kCommandTimeout, now);
    }
    if (hb_seen_ && expired(hb_last_us_, cfg_.heartbeat_timeout_us)) latch(latch_bit::kHeartbeatTimeout, now);
  }
  out.mode = mode_;
  out.latch_reason = latch_reason_;
  out.base = hal::BaseCommand{};
  out.base.timestamp = now;
  if (base_.following) {
    out.base.vx = base_cmd_.vx;
    out.base.vy = base_cmd_.vy;
    out.base.wz = base_cmd_.wz;
    out.base.stop = base_cmd_.stop ? 1 : 0;
  } else {
    out.base.stop = 1;
  }
  out.arm = hal::ArmCommand{};
  out.arm.timestamp = now;
  // The gripper keeps its last commanded state in every mode: a stop must not drop a held object.
  out.arm.gripper = arm_cmd_.gripper ? 1 : 0;
  if (arm_.following) {
    out.arm.q = arm_cmd_.q;
    out.arm.dq = arm_cmd_.dq;
    out.arm.tau = arm_cmd_.tau;
    out.arm.hold = arm_cmd_.hold ? 1 : 0;
  } else {
    out.arm.hold = 1;
  }
}

Status GatewayNode::make_arm_state(const hal::ArmState& s, CanFrame& out) noexcept {
  ArmStateMsg m{};
  m.counter = tx_arm_;
  m.cmd_echo = arm_.echo;
  m.valid = s.valid != 0;
  m.holding = !arm_.following || arm_cmd_.hold;
  m.latched = mode_ == GatewayMode::kLatched;
  m.q = s.q;
  m.dq = s.dq;
  m.tau = s.tau;
  const Status st = encode(m, out);
  if (st == Status::kOk) ++tx_arm_;
  return st;
}

Status GatewayNode::make_base_odom(const hal::BaseState& s, CanFrame& out) noexcept {
  BaseOdomMsg m{};
  m.counter = tx_odom_;
  m.cmd_echo = base_.echo;
  m.valid = s.valid != 0;
  m.stopped = !base_.following || base_cmd_.stop;
  m.latched = mode_ == GatewayMode::kLatched;
  m.x = s.x;
  m.y = s.y;
  m.yaw = s.yaw;
  m.vx = s.vx;
  m.vy = s.vy;
  m.wz = s.wz;
  const Status st = encode(m, out);
  if (st == Status::kOk) ++tx_odom_;
  return st;
}

Status GatewayNode::make_heartbeat(CanFrame& out) noexcept {
  GwHeartbeatMsg m{};
  m.counter = tx_hb_;
  m.state = mode_ == GatewayMode::kLatched ? NodeState::kFaulted
                                           : (mode_ == GatewayMode::kActive ? NodeState::kRunning : NodeState::kInit);
  m.latch_reason = latch_reason_;
  m.rx_corrupt = static_cast<std::uint16_t>(stats_.corrupt > 0xFFFFu ? 0xFFFFu : stats_.corrupt);
  const Status st = encode(m, out);
  if (st == Status::kOk) ++tx_hb_;
  return st;
}

bool GatewayNode::due(hal::TimeUs& next, hal::TimeUs period, hal::TimeUs now) noexcept {
  if (now < next) return false;
  // Stay on the period grid; after a long gap, skip the missed slots rather than bursting.
  next += period;
  if (next <= now) next = now - (now - next) % period + period;
  return true;
}

}  // namespace wbl::protocol
