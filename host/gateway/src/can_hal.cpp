#include "wbl/gateway/can_hal.hpp"

#include <linux/can/error.h>
#include <time.h>

#include <cstdio>
#include <cstring>

#include "wbl/gateway/link_text.hpp"

namespace wbl::gateway {

namespace sc = hal::socketcan;
namespace p = protocol;

namespace {
std::int64_t mono_ns() {
  struct timespec ts {};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::unique_ptr<CanHal> start_client(std::unique_ptr<CanHal> h, const std::string& iface, bool lockstep,
                                     const hal::Clock& sim_clock, double wait_s, std::string* error) {
  h->client = std::make_unique<sc::GatewayClient>(*h->transport, lockstep ? sim_clock : h->monotonic);
  sc::GatewayClientConfig cc{};
  cc.lockstep = lockstep;
  if (lockstep) {
    // Simulated time does not pass while the controller waits: only the first frames need the startup grace.
    cc.monitor.startup_grace_us = 1'000'000;
  }
  if (h->client->configure(cc) != Status::kOk || h->client->start() != Status::kOk) {
    if (error) *error = "gateway client start failed on " + iface;
    return nullptr;
  }
  if (wait_s <= 0.0 || wait_for_state(*h, wait_s)) return h;
  if (error) {
    *error = "no state from a gateway on " + iface + " within " + std::to_string(wait_s) +
             " s (is `wbl gateway --iface " + iface + (lockstep ? " --lockstep" : "") + "` running?)";
  }
  return nullptr;
}

}  // namespace

std::unique_ptr<CanHal> open_can_hal(const std::string& iface, bool lockstep, const hal::Clock& sim_clock,
                                     double wait_s, std::string* error) {
  auto h = std::make_unique<CanHal>();
  h->lockstep = lockstep;
  sc::CanSocketConfig cfg{};
  cfg.set_iface(iface.c_str());
  cfg.add_filter(p::msg_id::kArmState);
  cfg.add_filter(p::msg_id::kBaseOdom);
  cfg.add_filter(p::msg_id::kGwHeartbeat);
  cfg.err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  if (h->socket.open(cfg) != Status::kOk) {
    if (error) *error = "cannot open CAN interface " + iface + ": " + std::strerror(h->socket.last_errno());
    return nullptr;
  }
  if (!h->socket.fd_enabled()) {
    if (error) *error = iface + " is not CAN FD capable (MTU 72 needed)";
    return nullptr;
  }
  h->transport = &h->socket;
  return start_client(std::move(h), iface, lockstep, sim_clock, wait_s, error);
}

std::unique_ptr<CanHal> open_can_hal(sc::CanTransport& transport, bool lockstep, const hal::Clock& sim_clock,
                                     double wait_s, std::string* error) {
  auto h = std::make_unique<CanHal>();
  h->lockstep = lockstep;
  h->transport = &transport;
  return start_client(std::move(h), "the bus", lockstep, sim_clock, wait_s, error);
}

bool wait_for_state(CanHal& h, double wait_s) {
  // Wall time: the client's startup grace is in link time, which does not move in lock-step.
  const std::int64_t deadline = mono_ns() + static_cast<std::int64_t>(wait_s * 1e9);
  hal::ArmState a{};
  hal::BaseState b{};
  while (mono_ns() < deadline) {
    const bool have_arm = h.client->read(a) == Status::kOk;
    const bool have_base = h.client->read(b) == Status::kOk;
    if (have_arm && have_base) return true;
    (void)h.transport->wait_readable(20'000);
  }
  return false;
}

std::string describe(const sc::GatewayClient& c, const sc::CanTransport& s) {
  const auto& cs = c.stats();
  const auto& ls = c.monitor().stats();
  const auto& ts = s.stats();
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "CAN link: sent %u ARM_CMD, %u BASE_CMD, %u STOP, %u CLEAR; received %u ARM_STATE, %u BASE_ODOM, %u "
                "GW_HEARTBEAT; lost %u, repeated %u, corrupt %u, implausible %u, conflicting %u, error frames %u, "
                "kernel drops %llu, tx retries %llu, tx failed %llu, lock-step timeouts %u; faults %s",
                cs.arm_cmds_sent, cs.base_cmds_sent, cs.stops_sent, cs.clears_sent, ls.arm_frames, ls.base_frames,
                ls.heartbeats, ls.lost, ls.repeated, ls.corrupt, ls.implausible, ls.conflicting, ls.error_frames,
                static_cast<unsigned long long>(ts.rx_dropped), static_cast<unsigned long long>(ts.tx_retries),
                static_cast<unsigned long long>(ts.tx_failed), cs.lockstep_timeouts,
                describe_link_faults(c.faults()).c_str());
  std::string out = buf;
  const std::string finding = describe_finding(c.monitor().implausible_kind(), c.monitor().implausible_finding());
  if (!finding.empty()) out += "; first implausible: " + finding;
  return out;
}

}  // namespace wbl::gateway
