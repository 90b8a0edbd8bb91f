#pragma once
/// @file runner.hpp
/// One scenario run, tick by tick: the simulator (plant, HAL) in closed loop with the firmware's Algorithm 1
/// (ReactiveReference: M-KMP -> via-point -> T-KMP) and the whole-body Controller (HQP). Per tick:
///   read HAL (base, arm, target) -> target sequence changed? -> set_goal (Algorithm 1 steps 1-5)
///   -> sample(tau) (step 6) -> Controller::step -> commands to the HAL -> log row -> simulator step.
/// The reference clock tau = tau_0 + time_scale * t never stops (no clock stop, no reference jump: the
/// ReactiveReference's continuity anchor keeps xi(tau_now) unchanged across updates).
#include <memory>
#include <string>
#include <vector>

#include "wbl/control/controller.hpp"
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/sim/run/model_data.hpp"
#include "wbl/sim/run/tick_log.hpp"
#include "wbl/sim/scenario.hpp"
#include "wbl/sim/simulator.hpp"

namespace wbl::sim::run {

/// One Algorithm-1 update (the human moved the object, or the start/place goals).
struct GoalEvent {
  double t = 0.0;               ///< [s] sim time of the update
  double tau = 0.0;             ///< [s] reference time
  int move_index = -1;          ///< scenario move (0-based); -1 = the place goal
  int goal_id = 0;
  Vec3 target = Vec3::Zero();   ///< [m] W, as perception reported it
  MoveKind kind = MoveKind::kReach;
  double t_via = 0.0;           ///< [s] sim time at which the EE should be there
  Vec3 velocity = Vec3::Zero(); ///< [m/s] W, requested at the via-point (pick only)
  Status status = Status::kOk;
  kmp::GoalResult result{};     ///< M-KMP base pose etc.
  double jump_position = 0.0;   ///< [m] |x_d(tau+) - x_d(tau-)| across the update (continuity check)
  double jump_velocity = 0.0;   ///< [m/s]
};

struct RunOptions {
  bool keep_log = true;   ///< keep every row in memory (report, CSV); false = hash only (benchmarks)
  hal::TimeUs step_us = 1000;
  /// External plant HAL (the real robot, e.g. hal::socketcan::GatewayClient to the gateway or its emulator): the
  /// controller reads state from and writes commands to it; the simulator still runs as the local twin (perception,
  /// scenario events, ground-truth log) and receives the same commands. nullptr = the simulator is the plant.
  hal::BaseIo* base_io = nullptr;
  hal::ArmIo* arm_io = nullptr;
};

class Runner {
 public:
  Runner();
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// Builds the simulator, the KMPs (O(n^3) init) and the controller. false + *error on any failure.
  [[nodiscard]] bool setup(const Scenario& scenario, const ModelData& model, const RunOptions& options,
                           std::string* error);
  [[nodiscard]] bool done() const noexcept { return tick_ >= n_ticks_; }
  /// One control tick + one physics step.
  void tick() noexcept;
  /// Runs to the end; `progress` (optional) is called about every simulated second with the fraction done.
  void run(void (*progress)(double fraction, const Runner& r, void* user) = nullptr, void* user = nullptr);

  [[nodiscard]] std::size_t tick_index() const noexcept { return tick_; }
  [[nodiscard]] std::size_t tick_count() const noexcept { return n_ticks_; }
  [[nodiscard]] const TickRow& last_row() const noexcept { return row_; }
  [[nodiscard]] const TickLog& log() const noexcept { return log_; }
  [[nodiscard]] const LogHash& hash() const noexcept { return hash_; }
  [[nodiscard]] const std::vector<GoalEvent>& goal_events() const noexcept { return events_; }
  [[nodiscard]] const Simulator& sim() const noexcept { return sim_; }
  [[nodiscard]] Simulator& sim() noexcept { return sim_; }
  [[nodiscard]] const Scenario& scenario() const noexcept { return scenario_; }
  [[nodiscard]] const control::Controller& controller() const noexcept { return *controller_; }
  [[nodiscard]] const ModelData& model() const noexcept { return *model_; }
  [[nodiscard]] double tau0() const noexcept { return tau0_; }
  [[nodiscard]] double tau_end() const noexcept { return tau_end_; }
  /// Counters over the run.
  struct Counters {
    std::uint64_t safe_stop_ticks = 0;
    std::uint64_t limits_conflict_ticks = 0;
    std::uint64_t iteration_limit_ticks = 0;
    std::uint64_t resync_ticks = 0;
    std::uint64_t torque_saturated_ticks = 0;
    std::uint64_t eigen_assert_ticks = 0;
    std::uint64_t reference_errors = 0;
    int max_hqp_iterations = 0;
    double mean_hqp_iterations = 0.0;
  };
  [[nodiscard]] const Counters& counters() const noexcept { return counters_; }

 private:
  [[nodiscard]] double tau_of(double t) const noexcept { return tau0_ + scenario_.time_scale * t; }
  Status apply_goal(double t, int move_index, const Vec3& target);

  Scenario scenario_{};
  RunOptions options_{};
  const ModelData* model_ = nullptr;
  Simulator sim_;
  std::unique_ptr<kmp::Tkmp> tkmp_;
  std::unique_ptr<kmp::Mkmp> mkmp_;
  kmp::ReactiveReference reference_{};
  std::unique_ptr<control::Controller> controller_;
  control::ControllerOutput out_{};
  std::size_t tick_ = 0;
  std::size_t n_ticks_ = 0;
  double tau0_ = 0.0, tau_end_ = 0.0;
  std::size_t next_move_ = 0;
  std::uint32_t last_sequence_ = 0;
  int active_move_ = -1;
  Status last_goal_status_ = Status::kOk;
  bool goal_update_this_tick_ = false;
  TickRow row_{};
  TickLog log_;
  LogHash hash_;
  std::vector<GoalEvent> events_;
  Counters counters_{};
  double hqp_iter_sum_ = 0.0;
};

}  // namespace wbl::sim::run
