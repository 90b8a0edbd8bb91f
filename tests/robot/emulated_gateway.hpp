#pragma once
/// @file emulated_gateway.hpp
/// Test transport: the controller's end of an in-memory CAN bus whose other end is an in-process gateway emulator
/// in lock-step, all in one thread.
#include "wbl/gateway/emulator.hpp"
#include "wbl/hal/socketcan/memory_bus.hpp"

namespace wbl::test {

namespace sc = hal::socketcan;

/// The controller's end of the bus: while the client waits for a frame, the emulator takes its turn (drains the
/// bus, steps the plant on an ARM_CMD, answers with the state frames). One thread, fully deterministic.
class EmulatedGateway final : public sc::CanTransport {
 public:
  EmulatedGateway(sc::MemoryEndpoint& ep, gateway::Emulator& emu) noexcept : ep_(ep), emu_(emu) {}
  Status send(const protocol::CanFrame& f) noexcept override { return ep_.send(f); }
  Status receive(sc::RxFrame* out, std::size_t cap, std::size_t& n) noexcept override {
    return ep_.receive(out, cap, n);
  }
  Status wait_readable(std::uint32_t) noexcept override {
    if (ep_.pending() == 0) {
      if (!emu_.lockstep_cycle(0) && !sent_first_) emu_.send_state_now();  // the first state, after the CLEAR
      sent_first_ = true;
    }
    return ep_.pending() > 0 ? Status::kOk : Status::kTimeout;
  }
  const sc::TransportStats& stats() const noexcept override { return ep_.stats(); }

 private:
  sc::MemoryEndpoint& ep_;
  gateway::Emulator& emu_;
  bool sent_first_ = false;
};

}  // namespace wbl::test
