#pragma once
/// @file robot_run.hpp
/// `wbl run --hal socketcan`: the skill on the robot's 1 kHz loop, over the gateway's CAN link (the real base and
/// arm gateway, or `wbl gateway`, the emulator with the simulator behind it). The same firmware step as the
/// simulator's runner, driven by host/rt's ControlTick on the loop runner (absolute deadlines; the project's one
/// pacing implementation). Order of setup:
///   1. the skill configuration (the model's skill file + the scenario's overrides) and the skill itself, with its
///      O(n^3) KMP build, BEFORE the link is opened: a slow build must not starve the gateway of heartbeats;
///   2. the CAN link: CLEAR, heartbeat, the first arm and base state (the client keeps the heartbeat going while it
///      waits);
///   3. Skill::start at the measured state, then the loop.
/// Targets come from the scenario's person as perception would report them (ScenarioPerception on the tick's
/// clock); on a robot with perception the TargetInput is the perception node instead.
/// Clocks: real time = CLOCK_MONOTONIC; lock-step = simulated time (the loop does not sleep; the client waits for
/// the state frame that answers each command, so the emulator and the controller advance tick by tick).
#include <memory>
#include <string>

#include "wbl/hal/socketcan/can_transport.hpp"
#include "wbl/hal/socketcan/gateway_client.hpp"
#include "wbl/rt/control_tick.hpp"
#include "wbl/rt/loop_runner.hpp"
#include "wbl/model/model.hpp"
#include "wbl/sim/run/run_record.hpp"
#include "wbl/sim/run/tick_log.hpp"
#include "wbl/sim/scenario.hpp"

namespace wbl::robot {

struct RobotRunOptions {
  std::string iface;            ///< CAN FD interface, e.g. vcan0 / can0
  bool lockstep = false;        ///< simulated time against `wbl gateway --lockstep`
  bool async_update = false;    ///< the reactive update on a worker thread (host/rt AsyncReactiveReference)
  double wait_state_s = 10.0;   ///< [s] wall time to wait for the gateway's first state
  bool keep_log = true;         ///< keep every tick's row (the report); false = counters only
  /// Tests: talk over this transport (e.g. an in-memory bus to an in-process emulator) instead of opening iface.
  hal::socketcan::CanTransport* transport = nullptr;
};

class RobotRun final : public rt::TickObserver {
 public:
  RobotRun();
  ~RobotRun() override;
  RobotRun(const RobotRun&) = delete;
  RobotRun& operator=(const RobotRun&) = delete;

  /// Steps 1-3 of the file comment, with `model` parsed from the file `model_path` (its skill file is the one
  /// beside that file; `model` is read only here). false + *error naming what failed (file/field, link, state).
  [[nodiscard]] bool setup(const sim::Scenario& scenario, const model::ModelImage& model,
                           const std::string& model_path, const RobotRunOptions& options, std::string* error);
  /// Runs the loop for the scenario's duration (or until a stop request / the watchdog), then asks the gateway
  /// for a latched stop (base stopped, arm holding).
  rt::RunExit run();
  /// Async-signal-safe: the loop ends after the current tick.
  void request_stop() noexcept;

  /// The finished run for the report (no plant truth: the report derives it from the log).
  [[nodiscard]] sim::run::RunRecord record() const;
  [[nodiscard]] const sim::run::TickLog& log() const noexcept { return log_; }
  [[nodiscard]] const rt::RunStats& loop_stats() const noexcept;
  [[nodiscard]] const rt::ControlTickStats& tick_stats() const noexcept;
  /// One line about the CAN link (frames, losses, faults by name).
  [[nodiscard]] std::string link_summary() const;
  [[nodiscard]] std::uint16_t link_faults() const noexcept;
  /// The controller's end of the link (its monitor's statistics).
  [[nodiscard]] const hal::socketcan::GatewayClient& client() const noexcept;

  void on_tick(const rt::TickInfo& info, const skill::SkillInput& in, const skill::SkillOutput& out) noexcept override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  sim::run::TickLog log_;
  sim::run::LogHash hash_;
};

}  // namespace wbl::robot
