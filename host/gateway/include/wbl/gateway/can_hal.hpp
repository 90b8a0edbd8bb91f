#pragma once
/// @file can_hal.hpp
/// The controller's SocketCAN HAL as `wbl run --hal socketcan --iface IF` builds it: a CAN FD socket with exact
/// filters for the gateway's frames and error frames, and the GatewayClient (hal::BaseIo + hal::ArmIo) on it.
/// Lock-step runs supervise the link in the runner's simulated time (the twin's clock); real-time runs on
/// CLOCK_MONOTONIC.
#include <cstdint>
#include <memory>
#include <string>

#include "wbl/hal/socketcan/can_socket.hpp"
#include "wbl/hal/socketcan/gateway_client.hpp"
#include "wbl/hal/socketcan/monotonic_clock.hpp"

namespace wbl::gateway {

struct CanHal {
  hal::socketcan::CanSocket socket;             ///< the SocketCAN socket (unused over an external transport)
  hal::socketcan::CanTransport* transport = nullptr;  ///< what the client talks over: &socket or the external one
  hal::socketcan::MonotonicClock monotonic;
  std::unique_ptr<hal::socketcan::GatewayClient> client;
  bool lockstep = false;
};

/// Opens `iface`, starts the client (sends CLEAR) and waits up to wait_s of wall time for the first arm and base
/// state (wait_s <= 0: no wait; call wait_for_state()). nullptr + *error on failure.
[[nodiscard]] std::unique_ptr<CanHal> open_can_hal(const std::string& iface, bool lockstep,
                                                   const hal::Clock& sim_clock, double wait_s, std::string* error);

/// The same client over an existing transport (tests: an in-memory bus to an in-process gateway emulator).
[[nodiscard]] std::unique_ptr<CanHal> open_can_hal(hal::socketcan::CanTransport& transport, bool lockstep,
                                                   const hal::Clock& sim_clock, double wait_s, std::string* error);

/// Waits up to wait_s of wall time until the client has both an arm and a base state.
[[nodiscard]] bool wait_for_state(CanHal& h, double wait_s);


/// One line of link statistics for the end of a run.
[[nodiscard]] std::string describe(const hal::socketcan::GatewayClient& c, const hal::socketcan::CanTransport& t);
[[nodiscard]] inline std::string describe(const CanHal& h) { return describe(*h.client, *h.transport); }

}  // namespace wbl::gateway
