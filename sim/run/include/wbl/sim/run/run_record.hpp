#pragma once
/// @file run_record.hpp
/// Everything a finished run leaves for its report, whichever world it ran in: the scenario, the skill
/// configuration it ran with, the per-tick log, the skill's goal decisions and counters, and, for a simulated run,
/// what only the simulated plant knows (contacts, the arm's limit clamps, the object). A run on the robot (or over
/// CAN against the gateway emulator) has no plant truth: its report derives those checks from the log (odometry,
/// joint states, the gripper command) instead.
#include <string>
#include <vector>

#include "wbl/sim/run/tick_log.hpp"
#include "wbl/sim/scenario.hpp"
#include "wbl/sim/simulator.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::sim::run {

/// One goal decision of the skill, with the run time it happened at.
struct RunEvent {
  double t = 0.0;              ///< [s] run time of the tick that took the target
  double t_via = 0.0;          ///< [s] run time at which the reference reaches the via-point
  int move_index = -1;         ///< scenario move (0-based), -1 = not a move (the start object or the place point)
  skill::GoalEvent goal{};
};

/// What only the simulated plant knows.
struct PlantTruth {
  ContactStats contacts{};
  ArmLimitStats arm{};
  ObjectState object{};
};

struct RunRecord {
  const Scenario* scenario = nullptr;
  std::string model_path;
  std::string skill_file;                ///< "built-in defaults" when there was none
  std::string world;                     ///< "simulation" or "CAN <iface> (lock-step|real time)"
  skill::SkillConfig config{};
  skill::TaskKnowledge task{};
  std::vector<std::string> overrides;    ///< the scenario's skill overrides ("key = value")
  const TickLog* log = nullptr;
  std::string log_hash;
  std::vector<RunEvent> events;
  skill::SkillCounters counters{};
  std::size_t ticks = 0;
  bool plant_known = false;              ///< true: `plant` holds the simulator's ground truth
  PlantTruth plant{};
};

/// Turns a skill output's goal event into a RunEvent at run time t [s]. The via time in run time is the person's
/// schedule: when the clock's schedule reaches the via-point (GoalEvent::due: the person's time for a goal the
/// person timed, else the reference time ahead at the nominal rate and the due points before it), not this tick's
/// governed rate (which is 0 while a reaching skill rests at a target). Without a due time (a goal not applied):
/// the reference time ahead at nominal_rate.
[[nodiscard]] RunEvent run_event(double t, const skill::SkillOutput& out, double nominal_rate) noexcept;

}  // namespace wbl::sim::run
