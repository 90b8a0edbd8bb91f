#pragma once
/// @file runner.hpp
/// One scenario run, tick by tick: the simulator (plant, world and the scenario's person) around the firmware's
/// reactive skill (wbl::skill::Skill: Algorithm 1, HQP, impedance, gripper), plus logging. The runner adds no
/// behaviour: what the robot does is decided in the skill, exactly as on the robot (host/rt ControlTick drives the
/// same step). Per tick:
///   the person: moves due at this time -> Simulator::move_object (perception queues the observation)
///   HAL read (base, arm, at most one target observation) -> Skill::control -> HAL write (base, arm + gripper)
///   -> Skill::update (Algorithm 1 for the observation, anchored at the next tick) -> log row -> physics step.
#include <memory>
#include <string>
#include <vector>

#include "wbl/kmp/kmp.hpp"
#include "wbl/model/model.hpp"
#include "wbl/sim/run/model_files.hpp"
#include "wbl/sim/run/run_record.hpp"
#include "wbl/sim/run/tick_log.hpp"
#include "wbl/sim/scenario.hpp"
#include "wbl/sim/simulator.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::sim::run {

/// The skill configuration a scenario runs with, the same in simulation and on the robot: the skill file
/// (scenario.skill if given, else the one beside the model file `model_path`, else the built-in defaults), then the
/// scenario's overrides, checked against the world.
struct RunSkill {
  skill::SkillConfig config{};
  std::vector<std::string> overrides;  ///< "key = value" of every field the scenario changed
  std::string file;                    ///< the skill file, or "built-in defaults"
};
[[nodiscard]] bool make_run_skill(const Scenario& scenario, const std::string& model_path, RunSkill& out,
                                  std::string* error);

struct RunOptions {
  bool keep_log = true;   ///< keep every row in memory (report, CSV); false = hash only (benchmarks)
  hal::TimeUs step_us = 1000;
};

class Runner {
 public:
  Runner();
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  /// The skill configuration = the model's skill file (or scenario.skill) + the scenario's overrides; then the
  /// simulator (its scene is the skill's obstacle map), the skill (O(n^3) KMP init from `model`, parsed from the
  /// file `model_path`; read only here) and its start at the measured state. false + *error on any failure (file,
  /// line and field where there is one).
  [[nodiscard]] bool setup(const Scenario& scenario, const model::ModelImage& model, const std::string& model_path,
                           const RunOptions& options, std::string* error);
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
  [[nodiscard]] const std::vector<RunEvent>& events() const noexcept { return events_; }
  [[nodiscard]] const Simulator& sim() const noexcept { return sim_; }
  [[nodiscard]] Simulator& sim() noexcept { return sim_; }
  [[nodiscard]] const Scenario& scenario() const noexcept { return scenario_; }
  [[nodiscard]] const skill::Skill& skill() const noexcept { return *skill_; }
  [[nodiscard]] const control::Controller& controller() const noexcept { return skill_->controller(); }
  [[nodiscard]] const std::string& model_path() const noexcept { return model_path_; }
  [[nodiscard]] const skill::SkillConfig& skill_config() const noexcept { return skill_config_; }
  /// The scenario's overrides of the skill file, as "key = value" (named in the run summary).
  [[nodiscard]] const std::vector<std::string>& overrides() const noexcept { return overrides_; }
  [[nodiscard]] const skill::SkillOutput& last_output() const noexcept { return out_; }
  /// What the skill read in the last tick (replay tests feed it to the robot's tick).
  [[nodiscard]] const skill::SkillInput& last_input() const noexcept { return in_; }
  [[nodiscard]] const skill::SkillCounters& counters() const noexcept { return skill_->counters(); }
  /// The finished run for the report (references this runner's scenario and log).
  [[nodiscard]] RunRecord record() const;

 private:
  void write_row() noexcept;

  Scenario scenario_{};
  RunOptions options_{};
  std::string model_path_;
  skill::SkillConfig skill_config_{};
  std::vector<std::string> overrides_;
  std::string skill_file_;
  Simulator sim_;
  std::unique_ptr<kmp::Tkmp> tkmp_;
  std::unique_ptr<kmp::Mkmp> mkmp_;
  std::unique_ptr<skill::Skill> skill_;
  skill::SkillInput in_{};
  skill::SkillOutput out_{};
  std::size_t tick_ = 0;
  std::size_t n_ticks_ = 0;
  std::size_t next_move_ = 0;
  std::uint32_t last_object_sequence_ = 0;
  int last_move_index_ = -1;
  TickRow row_{};
  TickLog log_;
  LogHash hash_;
  std::vector<RunEvent> events_;
};

}  // namespace wbl::sim::run
