#pragma once
/// @file emulator.hpp
/// The base/arm gateway emulator: the Box2D simulator (wbl::sim) behind the gateway protocol on a CAN transport,
/// doing what the real gateway does (protocol::GatewayNode: command validation, watchdog, latched stop, state and
/// heartbeat frames), so the real-robot runner (`wbl run --hal socketcan`) drives it over real frames.
///
/// Clocks:
///   real time : the emulator cycles at 1 kHz on CLOCK_MONOTONIC; the gateway logic sees monotonic time.
///   lock-step : simulated time. The simulator steps once per accepted ARM_CMD (the controller's 1 kHz tick), and
///               the gateway logic sees simulated time, so a run is deterministic whatever the OS latency (CI in
///               user-mode Linux, where every syscall costs tens of us). While no command arrives, the current
///               state is re-sent every resend_wall_ms of wall time (a controller that starts late still gets it).
#include <csignal>
#include <cstdint>
#include <string>
#include <vector>

#include "wbl/hal/socketcan/can_transport.hpp"
#include "wbl/protocol/gateway_node.hpp"
#include "wbl/sim/scenario.hpp"
#include "wbl/sim/simulator.hpp"

namespace wbl::gateway {

struct EmulatorConfig {
  sim::SimConfig sim = sim::SimConfig::defaults();
  protocol::GatewayConfig gateway{};
  bool lockstep = false;
  double duration_s = 0.0;        ///< [s] simulated time to run (0 = until stopped or idle)
  double idle_exit_s = 5.0;       ///< [s] wall: exit when no frame arrived for this long after the first (0 = never)
  int resend_wall_ms = 50;        ///< [ms] lock-step: state re-send period while waiting for a command
  // The scenario's person (object moves, the place request), applied to the plant at simulated times. The gripper
  // follows the controller's ARM_CMD GRIPPER bit.
  bool has_place = false;
  Vec3 place = Vec3::Zero();
  double place_via = 0.0;
  std::vector<sim::ScenarioMove> moves;
  /// Copies the plant-side settings of a scenario (start poses, arm lag, the person's requests, duration).
  void apply_scenario(const sim::Scenario& s);
};

struct EmulatorSummary {
  double t_end = 0.0;               ///< [s] simulated time at exit
  std::uint64_t steps = 0;
  BaseVec base_pose = BaseVec::Zero();
  Vec3 ee_position = Vec3::Zero();
  sim::ObjectState object{};
  protocol::GatewayStats gateway{};
  protocol::GatewayMode mode = protocol::GatewayMode::kIdle;
  std::uint8_t latch_reason = 0;
  std::string implausible;  ///< the first implausible command (describe_finding), "" if none
  std::uint64_t frames_sent = 0, frames_received = 0, tx_errors = 0;
  double min_object_distance_to_place = 1e9;  ///< [m] over the run
  /// Writes `key = value` lines.
  [[nodiscard]] bool write(const std::string& path) const;
};

class Emulator {
 public:
  explicit Emulator(hal::socketcan::CanTransport& bus) noexcept : bus_(bus) {}
  /// Configures the simulator and the gateway logic (allocates: call before run()).
  [[nodiscard]] Status configure(const EmulatorConfig& cfg);
  /// Runs until the duration, the idle timeout or *stop becomes non-zero. Returns kOk or kIoError.
  [[nodiscard]] Status run(const volatile std::sig_atomic_t* stop);
  [[nodiscard]] EmulatorSummary summary() const;
  /// Lock-step building blocks (run() uses them; single-process tests interleave them with a controller):
  /// sends the current state frames now (counters advance, simulated time does not).
  void send_state_now();
  /// Waits up to wait_us of wall time for frames; steps the plant once if an ARM_CMD was accepted, then sends the
  /// due state frames. True if it stepped.
  bool lockstep_cycle(std::uint32_t wait_us);
  [[nodiscard]] sim::Simulator& simulator() noexcept { return sim_; }
  [[nodiscard]] const protocol::GatewayNode& node() const noexcept { return node_; }

 private:
  /// Receives every queued frame; true if an ARM_CMD was accepted (lock-step: time to step).
  bool drain(hal::TimeUs now);
  void step_plant(hal::TimeUs now);
  void send_states(hal::TimeUs now, bool force);
  void send(const protocol::CanFrame& f);
  void scenario_events();

  hal::socketcan::CanTransport& bus_;
  EmulatorConfig cfg_{};
  sim::Simulator sim_{};
  protocol::GatewayNode node_{};
  protocol::GatewayOutput out_{};
  std::size_t next_move_ = 0;
  std::uint64_t steps_ = 0, sent_ = 0, received_ = 0, tx_errors_ = 0;
  bool got_any_ = false;
  double min_place_dist_ = 1e9;
  hal::socketcan::RxFrame rx_[32]{};
};

/// `wbl gateway` / `wbl_gateway`: argument parsing, socket setup, run, summary. argv[0] = the command name.
int gateway_main(int argc, char** argv);

}  // namespace wbl::gateway
