#pragma once
/// @file report.hpp
/// Run summary: the RMSE of eq. 9 in the paper's Table 2/3 layout, the targets, and the CHECKS that decide the run's
/// verdict: a run passes only if every check passes, and every check shows its value and its limit (summary.md,
/// summary.json). The report files: summary.md, summary.json, log.csv and SVG plots like the paper's Figs 5-7 plus
/// a top-down x-y view.
#include <array>
#include <string>
#include <vector>

#include "wbl/sim/run/runner.hpp"

namespace wbl::sim::run {

/// Acceptance thresholds (stated in every summary).
struct Tolerances {
  double target_reach = 0.02;       ///< [m] EE within this of every required target while it is active
  double pick_velocity = 0.03;      ///< [m/s] |v_EE - v_requested| at the pick's via time
  double place = 0.03;              ///< [m] final object position vs the place point (x-y)
  double ee_speed = 1.7;            ///< [m/s] Panda Cartesian translation limit (libfranka robot specifications)
  double update_jump = 1e-3;        ///< [m] reference position jump across an update
  double hand_table_clearance = 0.0;  ///< [m] hand points' height over a table top while over it, at least
  double yaw_without = 0.1;         ///< [rad] "without" ablation: max base yaw range (the demos turn ~1.2 rad)
};

/// One pass/fail check: `value` compared with `limit` (value <= limit, or value >= limit when at_least).
struct Check {
  std::string name;
  double value = 0.0;
  double limit = 0.0;
  std::string unit;
  bool at_least = false;
  bool pass = true;
  std::string detail;  ///< what the value is (e.g. "at t = 12.3 s, flange")
};

struct TargetCheck {
  int move = 0;                     ///< 1-based move number, 0 = the object at the start
  bool pick = false;
  Vec3 target = Vec3::Zero();       ///< [m] W
  double t_move = 0.0, t_via = 0.0; ///< [s] t_via: planned, at the nominal reference rate
  /// [s] run time at which the reference clock reached the via-point's reference time (the governed clock slows
  /// when the robot lags or a via-point would need more than the speed caps, so this can be later than t_via);
  /// -1 = not reached within the run
  double t_reached = -1.0;
  double t_replaced = -1.0;         ///< [s] when a later move replaced it (-1 = never)
  bool required = true;             ///< false: replaced before its via time
  bool changed = true;              ///< false: the reference already encoded it (no update)
  double min_distance = 0.0;        ///< [m] min |EE - target| while this target was active
  double t_min = 0.0;               ///< [s] when
  double distance_at_via = -1.0;    ///< [m] at t_reached (-1 = not reached or outside the active window)
  BaseVec base_goal = BaseVec::Zero();  ///< M-KMP base pose for the target
  bool outside_demos = false;
  Status status = Status::kOk;
  skill::GoalRefusal refusal = skill::GoalRefusal::kNone;
  bool reached = false;
};

struct Summary {
  std::string scenario, description, model, skill_file, scenario_file, world;
  double duration = 0.0, time_rate = 1.0;
  std::size_t ticks = 0;
  std::string log_hash;
  bool base_tracking = true, grasp_skill = true;
  std::vector<std::string> overrides;  ///< skill overrides of the scenario ("key = value")
  // RMSE, eq. 9 (whole run).
  std::array<double, 3> rmse_ee_position{};  ///< [m] x, y, z
  std::array<double, 3> rmse_ee_velocity{};  ///< [m/s]
  std::array<double, 3> rmse_base{};         ///< [m, m, rad] (yaw error wrapped)
  Tolerances tol{};
  std::vector<TargetCheck> targets;
  // Pick and place.
  bool pick_required = false, grasped = false, placed = false;
  double t_grasp = -1.0, t_release = -1.0;
  Vec3 grasp_velocity = Vec3::Zero();        ///< [m/s] EE velocity when the gripper closed
  Vec3 via_velocity = Vec3::Zero(), requested_velocity = Vec3::Zero();  ///< [m/s] at the pick's via time
  double pick_velocity_error = 0.0;          ///< [m/s] at the via time
  Vec3 place_point = Vec3::Zero(), object_final = Vec3::Zero();
  double place_error_xy = 0.0;               ///< [m]
  // Metrics (reported; the checks below decide).
  double max_ee_speed = 0.0, t_max_ee_speed = 0.0;  ///< [m/s], [s]
  double min_hand_table_height = 1e9;        ///< [m] (1e9 = never over a table)
  std::string min_hand_point;                ///< which point, when
  double max_update_jump_position = 0.0, max_update_jump_velocity = 0.0;
  double max_reference_step = 0.0;           ///< [m] max |x_d(k+1) - x_d(k)|
  std::uint64_t reference_outside_room_ticks = 0;
  double min_clearance = 0.0, max_penetration = 0.0;
  std::uint32_t begin_contacts = 0, touching_ticks = 0;
  double max_joint_position_ratio = 0.0, max_joint_velocity_ratio = 0.0;
  std::uint32_t plant_position_clamps = 0, plant_velocity_clamps = 0, plant_accel_clamps = 0;
  double max_base_speed = 0.0, max_base_yaw_rate = 0.0;
  double base_yaw_range = 0.0, learned_yaw_range = 0.0;
  skill::SkillCounters counters{};
  double mean_hqp_iterations = 0.0;
  // Verdict.
  std::vector<Check> checks;
  std::vector<std::string> failures;  ///< one line per failed check
  [[nodiscard]] bool success() const noexcept { return failures.empty(); }
};

/// Computes the summary from a finished run (needs its log). Without plant truth (a run on the robot) the contact,
/// joint-limit and object checks come from the log: the footprint at the odometry pose against the obstacle map, the
/// measured joints against the Panda limits, the gripper command.
[[nodiscard]] Summary summarize(const RunRecord& run, const Tolerances& tol = Tolerances{});
[[nodiscard]] inline Summary summarize(const Runner& runner, const Tolerances& tol = Tolerances{}) {
  return summarize(runner.record(), tol);
}

[[nodiscard]] std::string summary_markdown(const Summary& s);
/// Valid JSON (RFC 8259): non-finite numbers are written as null.
[[nodiscard]] std::string summary_json(const Summary& s);

/// Before a run: creates `dir` and proves a file can be written there (a probe created and removed), so an
/// unusable --out is found before the simulation, not after it. false + *error ("<dir>: cannot create the output
/// folder (<reason>)" or "<dir>: cannot write in the output folder (<reason>)").
[[nodiscard]] bool prepare_output_dir(const std::string& dir, std::string* error);

/// Writes log.csv, summary.md, summary.json and the plots into `dir` (created). Returns the files written.
[[nodiscard]] bool write_report(const RunRecord& run, const Summary& s, const std::string& dir,
                                std::vector<std::string>* files, std::string* error);
[[nodiscard]] inline bool write_report(const Runner& runner, const Summary& s, const std::string& dir,
                                       std::vector<std::string>* files, std::string* error) {
  return write_report(runner.record(), s, dir, files, error);
}

/// The Table 2/3 row of the paper for a scenario name ("" if none): "(0.137, 0.067, 0.032)" style values.
struct PaperRow {
  const char* ee_position;
  const char* ee_velocity;
  const char* base;
  const char* table;
};
[[nodiscard]] PaperRow paper_values(const std::string& scenario_name);

}  // namespace wbl::sim::run
