#include "wbl/protocol/link_monitor.hpp"

#include "wbl/protocol/detail/flag_names.hpp"

namespace wbl::protocol {

namespace {
constexpr detail::NamedBit kLinkFaultNames[] = {
    {link_fault::kArmTimeout, "arm timeout"},
    {link_fault::kBaseTimeout, "base timeout"},
    {link_fault::kHeartbeatTimeout, "gateway heartbeat timeout"},
    {link_fault::kArmSequence, "arm counter jump"},
    {link_fault::kBaseSequence, "base counter jump"},
    {link_fault::kArmCorrupt, "arm frames corrupt"},
    {link_fault::kBaseCorrupt, "base frames corrupt"},
    {link_fault::kArmEchoLag, "arm echo lag"},
    {link_fault::kBaseEchoLag, "base echo lag"},
    {link_fault::kGatewayLatched, "gateway latched"},
    {link_fault::kBusOff, "bus off"},
    {link_fault::kTxFailed, "send failed"},
    {link_fault::kBadCommand, "bad command"},
    {link_fault::kOperator, "operator stop"},
    {link_fault::kImplausibleState, "implausible state"},
    {link_fault::kTwoSenders, "two senders on a state ID"},
};
}  // namespace

const char* link_fault_name(std::uint16_t bit) noexcept {
  for (const auto& n : kLinkFaultNames) {
    if (n.bit == bit) return n.name;
  }
  return "unknown";
}

std::size_t describe_link_faults(std::uint16_t faults, char* buf, std::size_t size) noexcept {
  return detail::join_flag_names(kLinkFaultNames, sizeof(kLinkFaultNames) / sizeof(kLinkFaultNames[0]), faults, buf,
                                 size);
}

Status LinkMonitorConfig::validate() const noexcept {
  const auto ok_stream = [this](const StreamConfig& s) {
    return s.timeout_us > 0 && s.timeout_us + control_period_us <= kMaxStopLatencyUs && s.max_counter_delta >= 1 &&
           s.max_consecutive_errors >= 1;
  };
  if (!ok_stream(arm) || !ok_stream(base) || heartbeat_timeout_us == 0 || startup_grace_us == 0 ||
      control_period_us == 0 || max_echo_lag == 0 || limits.validate() != Status::kOk || two_sender_resumes == 0) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

Status LinkMonitor::configure(const LinkMonitorConfig& cfg) noexcept {
  if (cfg.validate() != Status::kOk) return Status::kInvalidConfig;
  cfg_ = cfg;
  configured_ = true;
  start(0);
  return Status::kOk;
}

void LinkMonitor::start(hal::TimeUs now) noexcept {
  start_us_ = now;
  arm_ = Stream{};
  base_ = Stream{};
  arm_last_ = ArmStateMsg{};
  base_last_ = BaseOdomMsg{};
  finding_ = PlausibilityFinding{};
  finding_kind_ = MessageKind::kCount;
  hb_seen_ = false;
  hb_last_us_ = 0;
  hb_seq_.reset();
  arm_sent_any_ = base_sent_any_ = false;
  arm_echo_synced_ = base_echo_synced_ = false;
  arm_first_sent_us_ = base_first_sent_us_ = kNever;
  faults_ = 0;
  fault_time_ = 0;
  stats_ = LinkStats{};
}

void LinkMonitor::clear(hal::TimeUs now) noexcept {
  const LinkStats keep = stats_;
  start(now);
  stats_ = keep;
}

void LinkMonitor::raise(std::uint16_t fault_bits, hal::TimeUs now) noexcept {
  if (fault_bits == 0) return;
  if (faults_ == 0) fault_time_ = now;
  faults_ = static_cast<std::uint16_t>(faults_ | fault_bits);
}

bool LinkMonitor::accept(Stream& s, const StreamConfig& c, std::uint8_t counter, std::uint16_t seq_fault,
                         hal::TimeUs now) noexcept {
  std::uint8_t lost = 0;
  switch (s.seq.check(counter, c.max_counter_delta, lost)) {
    case SeqResult::kRepeated:
      ++stats_.repeated;
      return false;  // a repeated counter is stale data: it does not refresh the stream
    case SeqResult::kJump: raise(seq_fault, now); return false;
    case SeqResult::kFirst:
    case SeqResult::kOk: break;
  }
  stats_.lost += lost;
  s.seen = true;
  s.last_us = now;
  s.consecutive_errors = 0;
  return true;
}

bool LinkMonitor::on_repeat(Stream& s, bool same, hal::TimeUs now) noexcept {
  if (same) {
    ++stats_.repeated;
  } else {
    ++stats_.conflicting;  // one sender repeats a frame only bit for bit
    raise(link_fault::kTwoSenders, now);
  }
  s.repeats.on_repeat();
  return false;
}

bool LinkMonitor::refuse_implausible(const PlausibilityFinding& f, MessageKind kind, hal::TimeUs now) noexcept {
  if (f.ok()) return false;
  ++stats_.implausible;
  if (finding_.ok()) {
    finding_ = f;
    finding_kind_ = kind;
  }
  raise(link_fault::kImplausibleState, now);
  return true;
}

hal::TimeUs LinkMonitor::elapsed(const Stream& s, std::uint8_t counter, hal::TimeUs period_us,
                                 hal::TimeUs now) noexcept {
  const auto steps = static_cast<std::uint8_t>(counter - s.seq.last());
  const hal::TimeUs by_counter = static_cast<hal::TimeUs>(steps) * period_us;
  const hal::TimeUs by_clock = now > s.last_us ? now - s.last_us : 0;
  return by_counter > by_clock ? by_counter : by_clock;
}

bool LinkMonitor::on_arm_state(const ArmStateMsg& m, hal::TimeUs now) noexcept {
  Stream& s = arm_;
  if (s.seen && s.seq.has_last() && m.counter == s.seq.last()) return on_repeat(s, same_content(m, arm_last_), now);
  // Plausibility before the counter is consumed: a refused frame leaves the counter to the genuine one.
  const hal::TimeUs dt = s.seen ? elapsed(s, m.counter, spec(MessageKind::kArmState).period_us, now) : 0;
  if (refuse_implausible(check_arm_state(cfg_.limits, m, s.seen ? &arm_last_ : nullptr, dt), MessageKind::kArmState,
                         now)) {
    return false;
  }
  if (!accept(s, cfg_.arm, m.counter, link_fault::kArmSequence, now)) return false;
  s.repeats.on_advance();
  if (s.repeats.suspicious(cfg_.two_sender_resumes)) raise(link_fault::kTwoSenders, now);
  ++stats_.arm_frames;
  arm_last_ = m;
  s.echo = m.cmd_echo;
  s.echo_valid = true;
  if (m.latched) raise(link_fault::kGatewayLatched, now);
  return true;
}

bool LinkMonitor::on_base_odom(const BaseOdomMsg& m, hal::TimeUs now) noexcept {
  Stream& s = base_;
  if (s.seen && s.seq.has_last() && m.counter == s.seq.last()) return on_repeat(s, same_content(m, base_last_), now);
  const hal::TimeUs dt = s.seen ? elapsed(s, m.counter, spec(MessageKind::kBaseOdom).period_us, now) : 0;
  if (refuse_implausible(check_base_odom(cfg_.limits, m, s.seen ? &base_last_ : nullptr, dt), MessageKind::kBaseOdom,
                         now)) {
    return false;
  }
  if (!accept(s, cfg_.base, m.counter, link_fault::kBaseSequence, now)) return false;
  s.repeats.on_advance();
  if (s.repeats.suspicious(cfg_.two_sender_resumes)) raise(link_fault::kTwoSenders, now);
  ++stats_.base_frames;
  base_last_ = m;
  s.echo = m.cmd_echo;
  s.echo_valid = true;
  if (m.latched) raise(link_fault::kGatewayLatched, now);
  return true;
}

void LinkMonitor::on_gw_heartbeat(const GwHeartbeatMsg& m, hal::TimeUs now) noexcept {
  std::uint8_t lost = 0;
  if (hb_seq_.check(m.counter, 255, lost) == SeqResult::kRepeated) {
    ++stats_.repeated;
    return;
  }
  ++stats_.heartbeats;
  hb_seen_ = true;
  hb_last_us_ = now;
  if (m.state == NodeState::kFaulted || m.latch_reason != 0) raise(link_fault::kGatewayLatched, now);
}

void LinkMonitor::on_bad_frame(MessageKind kind, Status /*why*/, hal::TimeUs now) noexcept {
  ++stats_.corrupt;
  Stream* s = nullptr;
  const StreamConfig* c = nullptr;
  std::uint16_t fault = 0;
  if (kind == MessageKind::kArmState) {
    s = &arm_;
    c = &cfg_.arm;
    fault = link_fault::kArmCorrupt;
  } else if (kind == MessageKind::kBaseOdom) {
    s = &base_;
    c = &cfg_.base;
    fault = link_fault::kBaseCorrupt;
  } else {
    return;  // a corrupt heartbeat or a foreign command frame only counts; the heartbeat timeout covers the rest
  }
  if (s->consecutive_errors < 255) ++s->consecutive_errors;
  if (s->consecutive_errors >= c->max_consecutive_errors) raise(fault, now);
}

void LinkMonitor::on_error_frame(std::uint32_t /*err_class*/, bool bus_off, hal::TimeUs now) noexcept {
  ++stats_.error_frames;
  if (bus_off) raise(link_fault::kBusOff, now);
}

void LinkMonitor::check_stream(Stream& s, const StreamConfig& c, std::uint16_t timeout_fault, bool sent_any,
                               std::uint8_t sent, bool& synced, hal::TimeUs& first_sent_us, std::uint16_t lag_fault,
                               hal::TimeUs now) noexcept {
  const hal::TimeUs since = s.seen ? s.last_us : start_us_;
  const hal::TimeUs limit = s.seen ? c.timeout_us : cfg_.startup_grace_us;
  if (now > since && now - since > limit) raise(timeout_fault, now);
  if (!sent_any) return;
  if (first_sent_us == kNever) first_sent_us = now;
  // Echo lag: the gateway must acknowledge our commands. Until its echo first falls inside our window (a restarted
  // controller sees the previous session's echo), the startup grace applies instead.
  const auto lag = static_cast<std::uint8_t>(sent - s.echo);
  if (s.echo_valid && lag <= cfg_.max_echo_lag) {
    synced = true;
  } else if ((synced && s.echo_valid) || now - first_sent_us > cfg_.startup_grace_us) {
    raise(lag_fault, now);  // the echo fell behind after syncing, or never synced within the grace
  }
}

void LinkMonitor::step(hal::TimeUs now) noexcept {
  check_stream(arm_, cfg_.arm, link_fault::kArmTimeout, arm_sent_any_, arm_sent_, arm_echo_synced_, arm_first_sent_us_,
               link_fault::kArmEchoLag, now);
  check_stream(base_, cfg_.base, link_fault::kBaseTimeout, base_sent_any_, base_sent_, base_echo_synced_,
               base_first_sent_us_, link_fault::kBaseEchoLag, now);
  const hal::TimeUs hb_since = hb_seen_ ? hb_last_us_ : start_us_;
  const hal::TimeUs hb_limit = hb_seen_ ? cfg_.heartbeat_timeout_us
                                        : (cfg_.heartbeat_timeout_us > cfg_.startup_grace_us ? cfg_.heartbeat_timeout_us
                                                                                             : cfg_.startup_grace_us);
  if (now > hb_since && now - hb_since > hb_limit) raise(link_fault::kHeartbeatTimeout, now);
}

}  // namespace wbl::protocol
