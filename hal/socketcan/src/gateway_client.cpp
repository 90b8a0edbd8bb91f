#include "wbl/hal/socketcan/gateway_client.hpp"

#include <linux/can/error.h>
#include <time.h>

#include <cmath>

namespace wbl::hal::socketcan {

namespace p = protocol;
namespace lf = protocol::link_fault;

Status GatewayClientConfig::validate() const noexcept {
  if (monitor.validate() != Status::kOk || base_cmd_period_us == 0 || heartbeat_period_us == 0 || stop_repeat_us == 0 ||
      max_rx_batches == 0 || (lockstep && lockstep_wait_us == 0)) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

Status GatewayClient::configure(const GatewayClientConfig& cfg) noexcept {
  if (cfg.validate() != Status::kOk) return Status::kInvalidConfig;
  if (monitor_.configure(cfg.monitor) != Status::kOk) return Status::kInvalidConfig;
  cfg_ = cfg;
  configured_ = true;
  return Status::kOk;
}

Status GatewayClient::start() noexcept {
  if (!configured_) return Status::kNotInitialized;
  const TimeUs now = clock_.now_us();
  monitor_.start(now);
  have_arm_ = have_base_ = false;
  stop_sent_ = false;
  arm_sent_any_ = base_sent_any_ = false;
  seen_dropped_ = bus_.stats().rx_dropped;
  Status st = Status::kOk;
  if (cfg_.clear_on_start) {
    p::CanFrame f{};
    if (p::encode(p::ClearMsg{clear_counter_++}, f) == Status::kOk) st = send(f, now);
    if (st == Status::kOk) ++stats_.clears_sent;
  }
  hb_sent_any_ = false;
  (void)poll();
  return st;
}

Status GatewayClient::send(const p::CanFrame& f, TimeUs now) noexcept {
  const Status st = bus_.send(f);
  if (st != Status::kOk) {
    ++stats_.tx_errors;
    // A command or stop that cannot be sent means the gateway is not under control any more.
    monitor_.raise(lf::kTxFailed, now);
  }
  return st;
}

void GatewayClient::handle(const RxFrame& r, TimeUs now) noexcept {
  const p::CanFrame& f = r.frame;
  if ((f.flags & p::frame_flag::kError) != 0) {
    monitor_.on_error_frame(f.id, (f.id & CAN_ERR_BUSOFF) != 0, now);
    return;
  }
  p::AnyMessage m{};
  const Status st = p::decode_any(f, m);
  if (st == Status::kNotFound) {
    monitor_.on_unknown_frame();
    return;
  }
  if (st != Status::kOk) {
    monitor_.on_bad_frame(m.kind, st, now);
    return;
  }
  switch (m.kind) {
    case p::MessageKind::kArmState:
      if (monitor_.on_arm_state(m.arm_state, now)) {
        arm_msg_ = m.arm_state;
        have_arm_ = true;
        arm_rx_us_ = now;
        arm_rx_ns_ = r.rx_time_ns;
      }
      break;
    case p::MessageKind::kBaseOdom:
      if (monitor_.on_base_odom(m.base_odom, now)) {
        odom_msg_ = m.base_odom;
        have_base_ = true;
        base_rx_us_ = now;
        base_rx_ns_ = r.rx_time_ns;
      }
      break;
    case p::MessageKind::kGwHeartbeat: monitor_.on_gw_heartbeat(m.gw_hb, now); break;
    default:
      monitor_.on_unknown_frame();  // a controller->gateway frame from another node: not ours to consume
      break;
  }
}

void GatewayClient::drain(TimeUs now) noexcept {
  for (std::uint8_t b = 0; b < cfg_.max_rx_batches; ++b) {
    std::size_t n = 0;
    if (bus_.receive(rx_, sizeof(rx_) / sizeof(rx_[0]), n) != Status::kOk) {
      monitor_.raise(lf::kBusOff, now);  // the socket itself failed (interface down): no link
      break;
    }
    for (std::size_t i = 0; i < n; ++i) handle(rx_[i], now);
    if (n < sizeof(rx_) / sizeof(rx_[0])) break;
  }
  const std::uint64_t dropped = bus_.stats().rx_dropped;
  if (dropped != seen_dropped_) {
    monitor_.on_rx_dropped(static_cast<std::uint32_t>(dropped - seen_dropped_));
    seen_dropped_ = dropped;
  }
}

void GatewayClient::safety(TimeUs now) noexcept {
  monitor_.step(now);
  if (monitor_.stop_required() && (!stop_sent_ || now - last_stop_tx_ >= cfg_.stop_repeat_us)) {
    p::CanFrame f{};
    const p::StopReason why =
        (monitor_.faults() & lf::kOperator) != 0 ? p::StopReason::kOperator : p::StopReason::kLinkFault;
    if (p::encode(p::StopMsg{stop_counter_++, why}, f) == Status::kOk && bus_.send(f) == Status::kOk) {
      ++stats_.stops_sent;
    } else {
      ++stats_.tx_errors;
    }
    stop_sent_ = true;  // re-sent after stop_repeat_us either way (bounded rate)
    last_stop_tx_ = now;
  }
  if (!hb_sent_any_ || now - last_hb_tx_ >= cfg_.heartbeat_period_us) {
    p::CtrlHeartbeatMsg hb{};
    hb.counter = hb_counter_++;
    hb.state = monitor_.stop_required() ? p::NodeState::kFaulted : p::NodeState::kRunning;
    hb.faults = monitor_.faults();
    p::CanFrame f{};
    if (p::encode(hb, f) == Status::kOk && send(f, now) == Status::kOk) ++stats_.heartbeats_sent;
    hb_sent_any_ = true;
    last_hb_tx_ = now;
  }
}

Status GatewayClient::poll() noexcept {
  if (!configured_) return Status::kNotInitialized;
  const TimeUs now = clock_.now_us();
  drain(now);
  safety(now);
  return Status::kOk;
}

Status GatewayClient::stream_status(std::uint16_t timeout_bit, std::uint16_t corrupt_bit) const noexcept {
  const std::uint16_t f = monitor_.faults();
  if (f == 0) return Status::kOk;
  if ((f & timeout_bit) != 0) return Status::kTimeout;
  // Implausible content or a second sender: the link's data cannot be trusted, like corrupt frames.
  if ((f & (corrupt_bit | lf::kImplausibleState | lf::kTwoSenders)) != 0) return Status::kCorrupt;
  return Status::kStale;
}

Status GatewayClient::read(ArmState& out) noexcept {
  if (!configured_) return Status::kNotInitialized;
  if (cfg_.lockstep && arm_sent_any_) {
    // Wait (wall time, bounded) for the state that answers our last command; sim time does not move meanwhile.
    std::uint32_t waited = 0;
    constexpr std::uint32_t kSlice = 20'000;
    drain(clock_.now_us());
    while (!lockstep_answered() && waited < cfg_.lockstep_wait_us && !monitor_.stop_required()) {
      (void)bus_.wait_readable(kSlice);
      waited += kSlice;  // upper bound: wait_readable returns early when a frame arrives
      drain(clock_.now_us());
    }
    if (!lockstep_answered()) ++stats_.lockstep_timeouts;
  }
  (void)poll();
  out = ArmState{};
  if (!have_arm_) {
    return monitor_.stop_required() ? stream_status(lf::kArmTimeout, lf::kArmCorrupt) : Status::kNotFound;
  }
  out.timestamp = arm_rx_us_;
  out.q = arm_msg_.q;
  out.dq = arm_msg_.dq;
  out.tau = arm_msg_.tau;
  const Status st = stream_status(lf::kArmTimeout, lf::kArmCorrupt);
  out.valid = (st == Status::kOk && arm_msg_.valid) ? 1 : 0;
  return st;
}

bool GatewayClient::lockstep_answered() const noexcept {
  // uint8_t arithmetic: after 256 commands the counter wraps to 0 and the answer echoes 255.
  return have_arm_ && arm_msg_.cmd_echo == static_cast<std::uint8_t>(arm_counter_ - 1u);
}

Status GatewayClient::read(BaseState& out) noexcept {
  if (!configured_) return Status::kNotInitialized;
  (void)poll();
  out = BaseState{};
  if (!have_base_) {
    return monitor_.stop_required() ? stream_status(lf::kBaseTimeout, lf::kBaseCorrupt) : Status::kNotFound;
  }
  out.timestamp = base_rx_us_;
  out.x = odom_msg_.x;
  out.y = odom_msg_.y;
  out.yaw = odom_msg_.yaw;
  out.vx = odom_msg_.vx;
  out.vy = odom_msg_.vy;
  out.wz = odom_msg_.wz;
  const Status st = stream_status(lf::kBaseTimeout, lf::kBaseCorrupt);
  out.valid = (st == Status::kOk && odom_msg_.valid) ? 1 : 0;
  return st;
}

namespace {
// Clamps to the protocol's physical range (counted); NaN/Inf are left for the caller to reject.
double clamp(double v, double lim, std::uint32_t& clamped) noexcept {
  if (v > lim) {
    ++clamped;
    return lim;
  }
  if (v < -lim) {
    ++clamped;
    return -lim;
  }
  return v;
}
bool finite_all(const ArmArray& a) noexcept {
  for (double v : a) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}
}  // namespace

Status GatewayClient::write(const ArmCommand& cmd) noexcept {
  if (!configured_) return Status::kNotInitialized;
  const TimeUs now = clock_.now_us();
  if (cfg_.lockstep && !arm_sent_any_ && have_arm_) {
    // The gateway echoes its last accepted counter in every ARM_STATE, also in those it sends before our first
    // command (0 after its reset, or the previous session's last counter). Starting one past that echo makes the
    // state that answers our first command the first one that echoes it: a state the gateway sent before the
    // command (its start-up state, its idle re-sends, still queued or in flight) can never pass for the answer.
    arm_counter_ = static_cast<std::uint8_t>(arm_msg_.cmd_echo + 1u);
  }
  p::ArmCommandMsg m{};
  m.counter = arm_counter_;
  m.gripper = cmd.gripper != 0;  // also in the safe state: holding an object is safer than dropping it
  if (!cmd.hold && !(finite_all(cmd.q) && finite_all(cmd.dq) && finite_all(cmd.tau))) {
    monitor_.raise(lf::kBadCommand, now);
  }
  if (monitor_.stop_required() || cmd.hold) {
    m.hold = true;  // safe state: the gateway holds the measured position
    m.q = arm_msg_.q;
  } else {
    for (std::size_t j = 0; j < m.q.size(); ++j) {
      m.q[j] = clamp(cmd.q[j], p::detail::kQLimit, stats_.clamped_values);
      m.dq[j] = clamp(cmd.dq[j], p::detail::kDqLimit, stats_.clamped_values);
      m.tau[j] = clamp(cmd.tau[j], p::detail::kTauLimit, stats_.clamped_values);
    }
  }
  p::CanFrame f{};
  if (p::encode(m, f) != Status::kOk) {
    const bool gripper = m.gripper;
    m = p::ArmCommandMsg{};
    m.counter = arm_counter_;
    m.hold = true;
    m.gripper = gripper;
    (void)p::encode(m, f);
    monitor_.raise(lf::kBadCommand, now);
  }
  const Status st = send(f, now);
  if (st == Status::kOk) {
    monitor_.on_arm_cmd_sent(arm_counter_);
    ++arm_counter_;
    arm_sent_any_ = true;
    ++stats_.arm_cmds_sent;
  }
  safety(now);
  return st;
}

Status GatewayClient::write(const BaseCommand& cmd) noexcept {
  if (!configured_) return Status::kNotInitialized;
  const TimeUs now = clock_.now_us();
  const bool stop = monitor_.stop_required() || cmd.stop != 0 ||
                    !(std::isfinite(cmd.vx) && std::isfinite(cmd.vy) && std::isfinite(cmd.wz));
  if (cmd.stop == 0 && !(std::isfinite(cmd.vx) && std::isfinite(cmd.vy) && std::isfinite(cmd.wz))) {
    monitor_.raise(lf::kBadCommand, now);
  }
  // Coalesce to the BASE_CMD rate; a new stop goes out at once.
  const bool due =
      !base_sent_any_ || now - last_base_tx_ + cfg_.monitor.control_period_us / 2 >= cfg_.base_cmd_period_us;
  if (!due && !(stop && !last_base_stop_)) return Status::kOk;
  p::BaseCommandMsg m{};
  m.counter = base_counter_;
  m.stop = stop;
  if (!stop) {
    m.vx = clamp(cmd.vx, 5.0, stats_.clamped_values);
    m.vy = clamp(cmd.vy, 5.0, stats_.clamped_values);
    m.wz = clamp(cmd.wz, 10.0, stats_.clamped_values);
  }
  p::CanFrame f{};
  if (p::encode(m, f) != Status::kOk) return Status::kInvalidArgument;
  const Status st = send(f, now);
  if (st == Status::kOk) {
    monitor_.on_base_cmd_sent(base_counter_);
    ++base_counter_;
    ++stats_.base_cmds_sent;
  }
  base_sent_any_ = true;
  last_base_tx_ = now;
  last_base_stop_ = stop;
  return st;
}

Status GatewayClient::request_stop() noexcept {
  const TimeUs now = clock_.now_us();
  monitor_.raise(lf::kOperator, now);
  safety(now);
  return Status::kOk;
}

Status GatewayClient::clear_faults() noexcept {
  const TimeUs now = clock_.now_us();
  p::CanFrame f{};
  if (p::encode(p::ClearMsg{clear_counter_++}, f) != Status::kOk) return Status::kInvalidArgument;
  const Status st = bus_.send(f);
  if (st == Status::kOk) ++stats_.clears_sent;
  monitor_.clear(now);
  have_arm_ = have_base_ = false;
  stop_sent_ = false;
  arm_sent_any_ = base_sent_any_ = false;
  return st;
}

}  // namespace wbl::hal::socketcan
