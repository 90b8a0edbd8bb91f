#pragma once
/// @file scenario.hpp
/// Scenario files (host side): the world and the person for one simulated run, plus optional overrides of the
/// skill configuration. Line-based `key = value`, `#` starts a comment, `move`, `table` and `wall` may repeat, any
/// other key at most once. Every error names the file, the line and the field. Reference:
/// host/data/scenarios/README.md.
///
///   name          = reactive_pick_and_place       # identifier (output folder name: letters, digits, _ - .)
///   description   = free text
///   duration      = 31.0                          # [s] simulated time, (0, 600]
///   model         = ../model/default.wblm         # model file, relative to the scenario file (optional)
///   skill         = ../model/default.wbls         # skill file (optional; default: the model's name with .wbls)
///   # the world
///   object_start  = 3.687 0.423 0.93              # [m] W: the object at t = 0 (perception reports it from t = 0)
///   base_start    = 0 0 0                         # [m m rad] W: initial base pose
///   arm_lag       = 0                             # [s] first-order lag of the simulated arm joint loop
///   arm           = kinematic                     # kinematic|dynamic: ideal servo, or the torque-driven plant
///   payload       = 0.5                           # [kg] dynamic arm: mass carried while the object is grasped
///   table = <x_min> <x_max> <y_min> <y_max> <top> # [m] W: replaces the skill's obstacle map by the tables and
///   wall  = <x_min> <x_max> <y_min> <y_max> <top> #     walls given here (all of them, in file order)
///   # the person
///   place = <x> <y> <z> [via <t>]                 # [m] W: put the object there [arriving at t, s]
///   move  = <t> <x> <y> <z> [via <t_via>] [reach|pick]
///          # at time t [s] the person moves the object to (x, y, z) [m] W and asks the robot to reach it or pick
///          # it (default: the skill decides), optionally by t_via [s] (default: the skill's timing)
///   # skill overrides: any key of the skill configuration (wbl skill --keys), e.g.
///   time_rate     = 0.83
///   base_weight   = 10
#include <string>
#include <vector>

#include "wbl/hal/messages.hpp"
#include "wbl/skill/skill_config.hpp"
#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::sim {

/// The person moves the object.
struct ScenarioMove {
  double t = 0.0;                ///< [s] when
  Vec3 position = Vec3::Zero();  ///< [m] new object position, frame W
  double t_via = 0.0;            ///< [s] requested arrival, 0 = the skill chooses
  hal::TargetIntent intent = hal::TargetIntent::kDefault;
  int line = 0;                  ///< source line (for messages)
};

/// One skill-configuration override (applied by apply_overrides()).
struct SkillOverride {
  std::string key;
  std::string value;
  int line = 0;
};

struct Scenario {
  std::string file;              ///< path it was read from
  std::string name;
  std::string description;
  double duration = 0.0;         ///< [s]
  std::string model;             ///< resolved model path ("" = the default)
  std::string skill;             ///< resolved skill file path ("" = next to the model)
  // The world.
  Vec3 object_start{3.687, 0.423, 0.93};
  BaseVec base_start = BaseVec::Zero();
  double arm_lag = 0.0;
  bool dynamic_arm = false;      ///< arm = dynamic: the torque-driven plant (wbl/sim/arm_dynamics.hpp)
  double payload = -1.0;         ///< [kg] < 0 = the plant's default (0.5 kg)
  bool obstacles_given = false;       ///< table/wall lines replace the skill's obstacle map
  world::ObstacleMap obstacles{};
  std::vector<int> obstacle_lines;    ///< source line of each obstacle
  // The person.
  bool has_place = false;
  Vec3 place = Vec3::Zero();
  double place_via = 0.0;        ///< [s] 0 = the skill chooses
  int place_line = 0;
  int object_start_line = 0;          ///< source lines of object_start and base_start (0 = the default)
  int base_start_line = 0;
  std::vector<ScenarioMove> moves;  ///< strictly increasing t (checked)
  // Skill overrides, in file order.
  std::vector<SkillOverride> overrides;
};

struct ScenarioResult {
  bool ok = false;
  std::string error;  ///< "<file>:<line>: <field>: <what is wrong>" when !ok
  Scenario scenario;
};

/// Parses scenario text; `file` is used in messages and to resolve relative paths. Handles LF, CRLF and CR line
/// ends and a UTF-8 byte-order mark.
[[nodiscard]] ScenarioResult parse_scenario(const std::string& text, const std::string& file);
/// Reads (a regular file of at most 1 MiB) and parses.
[[nodiscard]] ScenarioResult load_scenario(const std::string& path);

/// Applies the scenario's overrides (and its obstacles) to `config`, then validates it against the skill field
/// table. false + *error ("<file>:<line>: <key>: ...") on an unknown key, a malformed value or a value out of range.
[[nodiscard]] bool apply_overrides(const Scenario& scenario, skill::SkillConfig& config, std::string* error);

/// Checks the scenario against the world it runs in (after the overrides): the base starts clear of every
/// obstacle, the object and every target lie inside the room and not inside an obstacle below its top, every time
/// is before the end of the run. false + *error naming the line and the field.
[[nodiscard]] bool check_world(const Scenario& scenario, const skill::SkillConfig& config, std::string* error);

/// True if the base footprint at `pose` [x m, y m, yaw rad] overlaps the box (separating-axis test, exact).
[[nodiscard]] bool footprint_overlaps(const BaseVec& pose, const world::Footprint& footprint,
                                      const world::Obstacle& box);

/// "key = value" for every skill field whose value differs from `reference` (the run summary names them).
[[nodiscard]] std::vector<std::string> describe_differences(const skill::SkillConfig& config,
                                                            const skill::SkillConfig& reference);

}  // namespace wbl::sim
