#include "wbl/sim/run/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wbl/plot/svg_plot.hpp"
#include "wbl/sim/run/log_mcap.hpp"
#include "wbl/sim/run/replay_html.hpp"

namespace wbl::sim::run {
namespace {

constexpr double kPi = 3.14159265358979323846;
double wrap(double a) { return std::remainder(a, 2.0 * kPi); }

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string triple(const std::array<double, 3>& v, const char* f = "%.3f") {
  return "(" + fmt(f, v[0]) + ", " + fmt(f, v[1]) + ", " + fmt(f, v[2]) + ")";
}
std::string vec3(const Vec3& v, const char* f = "%.3f") { return triple({v[0], v[1], v[2]}, f); }

const char* kMoveColors[] = {"#CC00CC", "#D62728", "#00A0B0", "#8C564B", "#E69F00", "#2CA02C"};
const char* move_color(int i) { return kMoveColors[std::max(0, i) % 6]; }

}  // namespace

PaperRow paper_values(const std::string& n) {
  if (n == "ablation_with") return {"(0.085, 0.027, 0.019)", "(0.023, 0.018, 0.015)", "(0.142, 0.145, 0.260)", "Table 2, With"};
  if (n == "ablation_without") return {"(0.085, 0.033, 0.018)", "(0.019, 0.019, 0.015)", "–", "Table 2, Without"};
  if (n == "reactive_pick_and_place") return {"(0.137, 0.067, 0.032)", "(0.073, 0.064, 0.037)", "(0.224, 0.220, 0.227)", "Table 3, Reactive pick-and-place"};
  if (n == "reactive_reaching") return {"(0.139, 0.086, 0.044)", "–", "(0.192, 0.202, 0.197)", "Table 3, Reactive reaching"};
  return {"", "", "", ""};
}

Summary summarize(const Runner& runner, const Tolerances& tol) {
  Summary s;
  const Scenario& sc = runner.scenario();
  const TickLog& log = runner.log();
  const Simulator& sim = runner.sim();
  s.scenario = sc.name;
  s.description = sc.description;
  s.scenario_file = sc.file;
  s.model = runner.model().path;
  s.duration = sc.duration;
  s.time_scale = sc.time_scale;
  s.ticks = runner.tick_index();
  s.log_hash = runner.hash().hex();
  s.base_tracking = sc.base_tracking;
  s.tol = tol;
  const std::size_t n = log.size();
  if (n == 0) {
    s.failures.push_back("no log rows (run not executed or keep_log off)");
    return s;
  }
  // RMSE (eq. 9).
  std::array<double, 3> sp{}, sv{}, sb{};
  double ymin = 1e9, ymax = -1e9, rymin = 1e9, rymax = -1e9;
  for (std::size_t i = 0; i < n; ++i) {
    const TickRow& r = log[i];
    for (int k = 0; k < 3; ++k) {
      const double dp = r[k_ref_px + k] - r[k_ee_px + k];
      const double dv = r[k_ref_vx + k] - r[k_ee_vx + k];
      const double db = k == 2 ? wrap(r[k_ref_byaw] - r[k_base_yaw]) : r[k_ref_bx + k] - r[k_base_x + k];
      sp[k] += dp * dp;
      sv[k] += dv * dv;
      sb[k] += db * db;
    }
    ymin = std::min(ymin, r[k_base_yaw]);
    ymax = std::max(ymax, r[k_base_yaw]);
    rymin = std::min(rymin, r[k_ref_byaw]);
    rymax = std::max(rymax, r[k_ref_byaw]);
    s.max_base_speed = std::max(s.max_base_speed, std::hypot(r[k_base_dx], r[k_base_dy]));
    s.max_base_yaw_rate = std::max(s.max_base_yaw_rate, std::abs(r[k_base_dyaw]));
    if (i + 1 < n) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(log[i + 1][k_ref_px + k] - r[k_ref_px + k], 2);
      s.max_reference_step = std::max(s.max_reference_step, std::sqrt(d2));
    }
  }
  for (int k = 0; k < 3; ++k) {
    s.rmse_ee_position[k] = std::sqrt(sp[k] / double(n));
    s.rmse_ee_velocity[k] = std::sqrt(sv[k] / double(n));
    s.rmse_base[k] = std::sqrt(sb[k] / double(n));
  }
  s.base_yaw_range = ymax - ymin;
  s.learned_yaw_range = rymax - rymin;
  s.yaw_follow_rmse = s.rmse_base[2];

  // Targets: min distance while each target is the active one.
  const auto& ev = runner.goal_events();
  std::vector<const GoalEvent*> moves;
  for (const auto& e : ev) {
    if (e.move_index >= 0) moves.push_back(&e);
    s.max_update_jump_position = std::max(s.max_update_jump_position, e.jump_position);
    s.max_update_jump_velocity = std::max(s.max_update_jump_velocity, e.jump_velocity);
  }
  const double dt = n > 1 ? log[1][k_t] - log[0][k_t] : 1e-3;
  for (std::size_t m = 0; m < moves.size(); ++m) {
    const GoalEvent& e = *moves[m];
    TargetCheck tc;
    tc.move = e.move_index + 1;
    tc.kind = e.kind;
    tc.target = e.target;
    tc.t_move = e.t;
    tc.t_via = e.t_via;
    tc.base_goal = e.result.base_pose;
    tc.outside_demos = e.result.base_outside_demos;
    tc.status = e.status;
    const double t_end = m + 1 < moves.size() ? moves[m + 1]->t : 1e18;
    tc.min_distance = 1e9;
    tc.distance_at_via = -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const TickRow& r = log[i];
      if (r[k_t] < e.t || r[k_t] >= t_end) continue;
      const Vec3 p(r[k_ee_px], r[k_ee_py], r[k_ee_pz]);
      const double d = (p - e.target).norm();
      if (d < tc.min_distance) tc.min_distance = d, tc.t_min = r[k_t];
      if (std::abs(r[k_t] - e.t_via) < 0.5 * dt) {
        tc.distance_at_via = d;
        tc.reference_at_via = (Vec3(r[k_ref_px], r[k_ref_py], r[k_ref_pz]) - e.target).norm();
      }
    }
    tc.reached = ok(e.status) && tc.min_distance <= tol.target_reach;
    if (!tc.reached) {
      s.failures.push_back("target " + std::to_string(tc.move) + " not reached: min distance " +
                           fmt("%.4f", tc.min_distance) + " m > " + fmt("%.3f", tol.target_reach) + " m" +
                           (ok(e.status) ? "" : std::string(" (set_goal: ") + to_string(e.status) + ")"));
    }
    s.targets.push_back(tc);
  }

  // Pick and place.
  const ObjectState& obj = sim.object();
  s.pick_required = sc.grasp;
  s.grasped = obj.grasp_time >= 0.0;
  s.placed = obj.placed;
  s.t_grasp = obj.grasp_time;
  s.t_release = obj.release_time;
  s.grasp_velocity = obj.grasp_ee_velocity;
  s.object_final = obj.position;
  s.place_error_xy = std::hypot(obj.position[0] - sc.place[0], obj.position[1] - sc.place[1]);
  if (sc.grasp) {
    const GoalEvent* pick = nullptr;
    for (const GoalEvent* e : moves) {
      if (e->kind == MoveKind::kPick) pick = e;
    }
    s.requested_velocity = pick != nullptr ? pick->velocity : runner.model().contact_velocity;
    if (!s.grasped) {
      s.failures.push_back("the object was never grasped");
    } else {
      s.pick_velocity_error = (s.grasp_velocity - s.requested_velocity).norm();
      if (s.pick_velocity_error > tol.pick_velocity) {
        s.failures.push_back("pick velocity error " + fmt("%.4f", s.pick_velocity_error) + " m/s > " +
                             fmt("%.3f", tol.pick_velocity) + " m/s");
      }
      for (std::size_t i = 0; i < n; ++i) {
        if (std::abs(log[i][k_t] - s.t_grasp) < 0.5 * dt) {
          s.pick_position_error = (Vec3(log[i][k_ee_px], log[i][k_ee_py], log[i][k_ee_pz]) -
                                   Vec3(log[i][k_obj_x], log[i][k_obj_y], log[i][k_obj_z])).norm();
        }
      }
    }
    if (!s.placed) {
      s.failures.push_back("the object was not placed (gripper never opened near B)");
    } else if (s.place_error_xy > tol.place) {
      s.failures.push_back("place error " + fmt("%.4f", s.place_error_xy) + " m > " + fmt("%.3f", tol.place) + " m");
    }
  }

  // Limits.
  const ArmLimitStats& al = sim.arm_limits();
  s.plant_position_clamps = al.position_clamps;
  s.plant_velocity_clamps = al.velocity_clamps;
  s.plant_accel_clamps = al.accel_clamps;
  s.max_joint_position_ratio = al.max_position_ratio;
  s.max_joint_velocity_ratio = al.max_velocity_ratio;
  s.controller = runner.counters();
  if (al.position_clamps > 0 || al.max_position_ratio > 1.0) {
    s.failures.push_back("a joint position limit was hit (" + std::to_string(al.position_clamps) + " ticks)");
  }
  if (al.velocity_clamps > 0) {
    s.failures.push_back("a joint velocity limit was hit (" + std::to_string(al.velocity_clamps) + " ticks)");
  }
  if (s.controller.safe_stop_ticks > 0) {
    s.failures.push_back("controller safe stop on " + std::to_string(s.controller.safe_stop_ticks) + " ticks");
  }
  if (s.controller.reference_errors > 0) s.failures.push_back("reference sample errors");

  // Contacts.
  const ContactStats& cs = sim.contacts();
  s.begin_contacts = cs.begin_contacts;
  s.touching_ticks = cs.touching_ticks;
  s.min_clearance = cs.min_clearance;
  s.max_penetration = cs.max_penetration;
  s.min_ee_table_height = sim.min_ee_table_height();
  if (cs.max_penetration > tol.penetration) {
    s.failures.push_back("the base penetrated an obstacle by " + fmt("%.4f", cs.max_penetration) + " m");
  }
  // Touching (a graze without penetration) is reported in the checks table, not counted as a failure.
  if (!sc.base_tracking && s.base_yaw_range > tol.yaw_without) {
    s.failures.push_back("without base tracking the yaw moved by " + fmt("%.3f", s.base_yaw_range) + " rad");
  }
  return s;
}

std::string summary_markdown(const Summary& s) {
  std::ostringstream o;
  const PaperRow p = paper_values(s.scenario);
  o << "# Run summary: " << s.scenario << "\n\n";
  if (!s.description.empty()) o << s.description << "\n\n";
  o << "Result: **" << (s.success() ? "PASS" : "FAIL") << "**";
  if (!s.success()) {
    o << "\n\n";
    for (const auto& f : s.failures) o << "- " << f << "\n";
  }
  o << "\n\n| | |\n|---|---|\n"
    << "| scenario file | `" << s.scenario_file << "` |\n| model | `" << s.model << "` |\n"
    << "| duration | " << fmt("%.3f", s.duration) << " s (" << s.ticks << " ticks at 1 kHz), time_scale "
    << fmt("%.3f", s.time_scale) << " |\n| base tracking (HQP level 2) | " << (s.base_tracking ? "on" : "off")
    << " |\n| log hash (FNV-1a 64 over every value) | `" << s.log_hash << "` |\n\n";
  o << "## RMSE (eq. 9), paper layout\n\n| Experiment | this run | paper" << (p.table[0] ? std::string(" (") + p.table + ")" : "")
    << " |\n|---|---|---|\n";
  o << "| RMSE_EEPos (m) | " << triple(s.rmse_ee_position) << " | " << p.ee_position << " |\n";
  o << "| RMSE_EEVel (m/s) | " << triple(s.rmse_ee_velocity) << " | " << p.ee_velocity << " |\n";
  o << "| RMSE_base (m, m, rad) | " << triple(s.rmse_base) << (s.base_tracking ? "" : " (not tracked)") << " | "
    << p.base << " |\n\n";
  if (!s.targets.empty()) {
    o << "## Targets (the human moved the object)\n\n"
      << "| # | kind | moved at (s) | target (m, W) | via at (s) | M-KMP base (m, m, rad) | outside demos | "
         "min EE distance (m) | at (s) | reached (<= " << fmt("%.3f", s.tol.target_reach) << " m) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& t : s.targets) {
      o << "| " << t.move << " | " << (t.kind == MoveKind::kPick ? "pick" : "reach") << " | " << fmt("%.2f", t.t_move)
        << " | " << vec3(t.target) << " | " << fmt("%.2f", t.t_via) << " | "
        << triple({t.base_goal[0], t.base_goal[1], t.base_goal[2]}) << " | " << (t.outside_demos ? "yes" : "no")
        << " | " << fmt("%.4f", t.min_distance) << " | " << fmt("%.2f", t.t_min) << " | "
        << (t.reached ? "yes" : "**no**") << " |\n";
    }
    o << "\n";
  }
  o << "## Checks\n\n| check | value | limit |\n|---|---|---|\n";
  if (s.pick_required) {
    o << "| grasped | " << (s.grasped ? "yes, t = " + fmt("%.3f", s.t_grasp) + " s" : std::string("**no**")) << " | |\n";
    o << "| EE velocity at the grasp (m/s, W) | " << vec3(s.grasp_velocity) << " | requested "
      << vec3(s.requested_velocity) << " |\n";
    o << "| pick velocity error | " << fmt("%.4f", s.pick_velocity_error) << " m/s | <= "
      << fmt("%.3f", s.tol.pick_velocity) << " m/s |\n";
    o << "| EE-object distance when the gripper closed | " << fmt("%.4f", s.pick_position_error) << " m | < grasp tolerance |\n";
    o << "| placed | " << (s.placed ? "yes, t = " + fmt("%.3f", s.t_release) + " s" : std::string("**no**")) << " | |\n";
    o << "| final object position (m, W) | " << vec3(s.object_final) << " | B |\n";
    o << "| place error (x-y) | " << fmt("%.4f", s.place_error_xy) << " m | <= " << fmt("%.3f", s.tol.place) << " m |\n";
  }
  o << "| arm position limit hits (plant) | " << s.plant_position_clamps << " ticks | 0 |\n"
    << "| max joint position use (1 = at limit) | " << fmt("%.3f", s.max_joint_position_ratio) << " | < 1 |\n"
    << "| arm velocity limit hits (plant) | " << s.plant_velocity_clamps << " ticks | 0 |\n"
    << "| max joint velocity use | " << fmt("%.3f", s.max_joint_velocity_ratio) << " | <= 1 |\n"
    << "| arm acceleration clips (plant) | " << s.plant_accel_clamps << " ticks | |\n"
    << "| max base speed / yaw rate | " << fmt("%.3f", s.max_base_speed) << " m/s / " << fmt("%.3f", s.max_base_yaw_rate)
    << " rad/s | 1.5 m/s / 3 rad/s |\n"
    << "| base contacts (BeginContact; touching ticks) | " << s.begin_contacts << " (" << s.touching_ticks
    << " ticks) | reported |\n"
    << "| min base clearance to table/walls | " << fmt("%.4f", s.min_clearance) << " m | > 0 |\n"
    << "| max base penetration | " << fmt("%.4f", s.max_penetration) << " m | <= " << fmt("%.3f", s.tol.penetration)
    << " m (Box2D linear slop) |\n"
    << "| min EE height over a table top | "
    << (s.min_ee_table_height > 1e8 ? std::string("never over a table") : fmt("%.4f", s.min_ee_table_height) + " m")
    << " | > 0 |\n"
    << "| controller safe-stop ticks | " << s.controller.safe_stop_ticks << " | 0 |\n"
    << "| controller limit-conflict / resync / torque-saturated ticks | " << s.controller.limits_conflict_ticks << " / "
    << s.controller.resync_ticks << " / " << s.controller.torque_saturated_ticks << " | |\n"
    << "| HQP iterations mean / max | " << fmt("%.2f", s.controller.mean_hqp_iterations) << " / "
    << s.controller.max_hqp_iterations << " | iteration-limit ticks " << s.controller.iteration_limit_ticks << " |\n"
    << "| reference jump at an update (pos / vel) | " << fmt("%.2e", s.max_update_jump_position) << " m / "
    << fmt("%.2e", s.max_update_jump_velocity) << " m/s | no jump |\n"
    << "| max reference step per tick | " << fmt("%.2e", s.max_reference_step) << " m | |\n"
    << "| base yaw range actual / learned | " << fmt("%.3f", s.base_yaw_range) << " / " << fmt("%.3f", s.learned_yaw_range)
    << " rad | " << (s.base_tracking ? "follows the learned yaw" : "without: < " + fmt("%.2f", s.tol.yaw_without) + " rad")
    << " |\n\n";
  o << "Plots: `overview.svg` (like the paper's Figs 5-7), `topdown.svg`, `ee_world.svg`, `ee_arm_frame.svg`, "
       "`base.svg`, `ee_velocity.svg`; per-tick log: `log.csv` and `log.mcap` (Foxglove, PlotJuggler); the run to watch "
       "in a browser: `replay.html`.\n";
  return o.str();
}

std::string summary_json(const Summary& s) {
  std::ostringstream o;
  auto arr = [](const std::array<double, 3>& v) {
    return "[" + fmt("%.6g", v[0]) + ", " + fmt("%.6g", v[1]) + ", " + fmt("%.6g", v[2]) + "]";
  };
  auto v3 = [&](const Vec3& v) { return arr({v[0], v[1], v[2]}); };
  auto str = [](const std::string& x) {
    std::string r = "\"";
    for (char c : x) {
      if (c == '"' || c == '\\') r += '\\';
      if (c == '\n') {
        r += "\\n";
        continue;
      }
      r += c;
    }
    return r + "\"";
  };
  o << "{\n  \"scenario\": " << str(s.scenario) << ",\n  \"scenario_file\": " << str(s.scenario_file)
    << ",\n  \"model\": " << str(s.model) << ",\n  \"success\": " << (s.success() ? "true" : "false")
    << ",\n  \"failures\": [";
  for (std::size_t i = 0; i < s.failures.size(); ++i) o << (i ? ", " : "") << str(s.failures[i]);
  o << "],\n  \"duration_s\": " << s.duration << ",\n  \"ticks\": " << s.ticks << ",\n  \"time_scale\": "
    << s.time_scale << ",\n  \"base_tracking\": " << (s.base_tracking ? "true" : "false") << ",\n  \"log_hash\": "
    << str(s.log_hash) << ",\n  \"rmse\": {\"ee_position_m\": " << arr(s.rmse_ee_position)
    << ", \"ee_velocity_mps\": " << arr(s.rmse_ee_velocity) << ", \"base_m_m_rad\": " << arr(s.rmse_base) << "},\n";
  const PaperRow p = paper_values(s.scenario);
  o << "  \"paper\": {\"table\": " << str(p.table) << ", \"ee_position_m\": " << str(p.ee_position)
    << ", \"ee_velocity_mps\": " << str(p.ee_velocity) << ", \"base_m_m_rad\": " << str(p.base) << "},\n";
  o << "  \"targets\": [";
  for (std::size_t i = 0; i < s.targets.size(); ++i) {
    const auto& t = s.targets[i];
    o << (i ? ",\n    " : "\n    ") << "{\"move\": " << t.move << ", \"kind\": \""
      << (t.kind == MoveKind::kPick ? "pick" : "reach") << "\", \"t_move_s\": " << t.t_move << ", \"t_via_s\": "
      << t.t_via << ", \"target_m\": " << v3(t.target) << ", \"base_goal\": "
      << arr({t.base_goal[0], t.base_goal[1], t.base_goal[2]}) << ", \"outside_demos\": "
      << (t.outside_demos ? "true" : "false") << ", \"min_distance_m\": " << fmt("%.6g", t.min_distance)
      << ", \"t_min_s\": " << t.t_min << ", \"distance_at_via_m\": " << fmt("%.6g", t.distance_at_via)
      << ", \"reached\": " << (t.reached ? "true" : "false") << ", \"status\": " << str(to_string(t.status)) << "}";
  }
  o << "\n  ],\n  \"pick\": {\"required\": " << (s.pick_required ? "true" : "false") << ", \"grasped\": "
    << (s.grasped ? "true" : "false") << ", \"t_grasp_s\": " << s.t_grasp << ", \"ee_velocity_mps\": "
    << v3(s.grasp_velocity) << ", \"requested_velocity_mps\": " << v3(s.requested_velocity)
    << ", \"velocity_error_mps\": " << fmt("%.6g", s.pick_velocity_error) << ", \"tolerance_mps\": "
    << s.tol.pick_velocity << "},\n";
  o << "  \"place\": {\"placed\": " << (s.placed ? "true" : "false") << ", \"t_release_s\": " << s.t_release
    << ", \"object_final_m\": " << v3(s.object_final) << ", \"error_xy_m\": " << fmt("%.6g", s.place_error_xy)
    << "},\n";
  o << "  \"limits\": {\"plant_position_clamps\": " << s.plant_position_clamps << ", \"plant_velocity_clamps\": "
    << s.plant_velocity_clamps << ", \"plant_accel_clamps\": " << s.plant_accel_clamps
    << ", \"max_joint_position_ratio\": " << fmt("%.6g", s.max_joint_position_ratio)
    << ", \"max_joint_velocity_ratio\": " << fmt("%.6g", s.max_joint_velocity_ratio) << ", \"max_base_speed_mps\": "
    << fmt("%.6g", s.max_base_speed) << ", \"max_base_yaw_rate_radps\": " << fmt("%.6g", s.max_base_yaw_rate)
    << "},\n";
  o << "  \"controller\": {\"safe_stop_ticks\": " << s.controller.safe_stop_ticks << ", \"limits_conflict_ticks\": "
    << s.controller.limits_conflict_ticks << ", \"resync_ticks\": " << s.controller.resync_ticks
    << ", \"iteration_limit_ticks\": " << s.controller.iteration_limit_ticks << ", \"torque_saturated_ticks\": "
    << s.controller.torque_saturated_ticks << ", \"hqp_iterations_mean\": " << fmt("%.4g", s.controller.mean_hqp_iterations)
    << ", \"hqp_iterations_max\": " << s.controller.max_hqp_iterations << "},\n";
  o << "  \"contacts\": {\"begin_contacts\": " << s.begin_contacts << ", \"touching_ticks\": " << s.touching_ticks
    << ", \"min_clearance_m\": " << fmt("%.6g", s.min_clearance) << ", \"max_penetration_m\": "
    << fmt("%.6g", s.max_penetration) << ", \"min_ee_table_height_m\": " << fmt("%.6g", s.min_ee_table_height)
    << "},\n";
  o << "  \"continuity\": {\"max_update_jump_position_m\": " << fmt("%.6g", s.max_update_jump_position)
    << ", \"max_update_jump_velocity_mps\": " << fmt("%.6g", s.max_update_jump_velocity)
    << ", \"max_reference_step_m\": " << fmt("%.6g", s.max_reference_step) << "},\n";
  o << "  \"yaw\": {\"actual_range_rad\": " << fmt("%.6g", s.base_yaw_range) << ", \"learned_range_rad\": "
    << fmt("%.6g", s.learned_yaw_range) << ", \"rmse_rad\": " << fmt("%.6g", s.yaw_follow_rmse) << "}\n}\n";
  return o.str();
}

// ---- Plots ----------------------------------------------------------------------------------------------------

namespace {

using plot::Axes;
using plot::Figure;
using plot::Series;

struct PlotData {
  const Runner& r;
  const Summary& s;
  std::vector<double> t;
};

Series line(const std::vector<double>& x, const std::vector<double>& y, const std::string& label, const char* color,
            bool dashed, double width = 1.6) {
  Series se;
  se.x = x;
  se.y = y;
  se.label = label;
  se.color = color;
  se.dashed = dashed;
  se.width = width;
  return se;
}

void add_events(Axes& ax, const PlotData& d) {
  for (const auto& e : d.r.goal_events()) {
    if (e.move_index < 0) continue;
    plot::VLine v;
    v.x = e.t;
    v.color = move_color(e.move_index);
    v.text = "move " + std::to_string(e.move_index + 1);
    ax.vlines.push_back(v);
  }
  if (d.s.t_grasp >= 0) ax.vlines.push_back({d.s.t_grasp, "#444444", "grasp"});
  if (d.s.t_release >= 0) ax.vlines.push_back({d.s.t_release, "#444444", "release"});
}

void add_target_markers(Axes& ax, const PlotData& d, int comp, bool base, bool velocity) {
  for (const auto& e : d.r.goal_events()) {
    plot::Marker m;
    m.x = e.t_via;
    m.size = 6;
    if (e.move_index < 0) {
      m.color = "#555555";
      m.shape = 's';
      m.label = "place B (via)";
    } else {
      m.color = move_color(e.move_index);
      m.label = "target " + std::to_string(e.move_index + 1) + (e.kind == MoveKind::kPick ? " (pick)" : " (reach)");
    }
    if (velocity) {
      if (e.kind != MoveKind::kPick || e.move_index < 0) continue;
      m.y = e.velocity[comp];
      m.label = "contact velocity";
    } else if (base) {
      m.y = e.result.base_pose[comp];
      m.label = e.move_index < 0 ? "M-KMP base for B" : "M-KMP base " + std::to_string(e.move_index + 1);
    } else {
      m.y = e.target[comp];
    }
    ax.markers.push_back(m);
  }
}

Axes time_axes(const std::string& title, const std::string& ylabel) {
  Axes a;
  a.title = title;
  a.xlabel = "t [s]";
  a.ylabel = ylabel;
  return a;
}

std::vector<Axes> ee_world_row(const PlotData& d) {
  std::vector<Axes> row;
  const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    Axes a = time_axes(std::string("EE position ") + names[k] + " (W)", std::string(names[k]) + " [m]");
    a.series.push_back(line(d.t, d.r.log().column(k_ref_px + k), "desired x_d", plot::color::kBlack, true));
    a.series.push_back(line(d.t, d.r.log().column(k_ee_px + k), "actual x_a", plot::color::kBlue, false));
    add_events(a, d);
    add_target_markers(a, d, k, false, false);
    row.push_back(a);
  }
  return row;
}

std::vector<Axes> ee_arm_row(const PlotData& d) {
  std::vector<Axes> row;
  const char* names[] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    Axes a = time_axes(std::string("EE position ") + names[k] + " in arm frame R", std::string(names[k]) + "_R [m]");
    a.series.push_back(line(d.t, d.r.log().column(k_refr_x + k), "demonstrated (x_d rel. q_b,d)", plot::color::kBlack, true));
    a.series.push_back(line(d.t, d.r.log().column(k_ee_rx + k), "actual", plot::color::kGreen, false));
    add_events(a, d);
    row.push_back(a);
  }
  return row;
}

std::vector<Axes> base_row(const PlotData& d) {
  std::vector<Axes> row;
  const char* names[] = {"x [m]", "y [m]", "yaw [rad]"};
  const char* titles[] = {"Base x (W)", "Base y (W)", "Base yaw (W)"};
  for (int k = 0; k < 3; ++k) {
    Axes a = time_axes(titles[k], names[k]);
    a.series.push_back(line(d.t, d.r.log().column(k_ref_bx + k), "desired q_b,d", plot::color::kBlack, true));
    a.series.push_back(line(d.t, d.r.log().column(k_base_x + k), "actual q_b", plot::color::kOrange, false));
    add_events(a, d);
    add_target_markers(a, d, k, true, false);
    row.push_back(a);
  }
  return row;
}

std::vector<Axes> ee_vel_row(const PlotData& d) {
  std::vector<Axes> row;
  const char* names[] = {"vx", "vy", "vz"};
  for (int k = 0; k < 3; ++k) {
    Axes a = time_axes(std::string("EE velocity ") + names[k] + " (W)", std::string(names[k]) + " [m/s]");
    a.series.push_back(line(d.t, d.r.log().column(k_ref_vx + k), "desired", plot::color::kBlack, true));
    a.series.push_back(line(d.t, d.r.log().column(k_ee_vx + k), "actual", plot::color::kVermillion, false, 1.2));
    add_events(a, d);
    add_target_markers(a, d, k, false, true);
    row.push_back(a);
  }
  return row;
}

void footprint(Axes& a, double x, double y, double yaw, double len, double wid, const char* stroke, double op) {
  plot::Polygon p;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double hx[4] = {len / 2, -len / 2, -len / 2, len / 2}, hy[4] = {wid / 2, wid / 2, -wid / 2, -wid / 2};
  for (int k = 0; k < 4; ++k) {
    p.x.push_back(x + c * hx[k] - s * hy[k]);
    p.y.push_back(y + s * hx[k] + c * hy[k]);
  }
  p.x.push_back(x + c * len / 2);  // heading tick
  p.y.push_back(y + s * len / 2);
  p.x.push_back(x);
  p.y.push_back(y);
  p.x.push_back(x + c * len / 2);
  p.y.push_back(y + s * len / 2);
  p.stroke = stroke;
  p.opacity = op;
  a.polygons.push_back(p);
}

Axes topdown(const PlotData& d) {
  Axes a;
  a.title = "Top-down view (W): base and EE paths";
  a.xlabel = "x [m]";
  a.ylabel = "y [m]";
  a.equal_aspect = true;
  const SimConfig& cfg = d.r.sim().config();
  for (int i = 0; i < cfg.scene.count; ++i) {
    const Box& b = cfg.scene.boxes[i];
    if (!b.is_table) continue;
    a.rects.push_back({b.x_min, b.y_min, b.x_max, b.y_max, "#e8dcc8", "#a08060", "table"});
  }
  const TickLog& log = d.r.log();
  a.series.push_back(line(log.column(k_ref_bx), log.column(k_ref_by), "base desired", plot::color::kBlack, true));
  a.series.push_back(line(log.column(k_base_x), log.column(k_base_y), "base actual", plot::color::kOrange, false, 2.0));
  a.series.push_back(line(log.column(k_ref_px), log.column(k_ref_py), "EE desired", plot::color::kGrey, true));
  a.series.push_back(line(log.column(k_ee_px), log.column(k_ee_py), "EE actual", plot::color::kBlue, false, 2.0));
  const std::size_t n = log.size();
  const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(4.0 / 1e-3));
  for (std::size_t i = 0; i < n; i += every) {
    footprint(a, log[i][k_base_x], log[i][k_base_y], log[i][k_base_yaw], cfg.base_length, cfg.base_width,
              plot::color::kOrange, 0.55);
  }
  if (n > 0) {
    footprint(a, log[n - 1][k_base_x], log[n - 1][k_base_y], log[n - 1][k_base_yaw], cfg.base_length,
              cfg.base_width, plot::color::kVermillion, 1.0);
  }
  const Scenario& sc = d.r.scenario();
  plot::Marker ma;
  ma.x = sc.object_start[0];
  ma.y = sc.object_start[1];
  ma.shape = '^';
  ma.color = plot::color::kGreen;
  ma.label = "object start (A)";
  a.markers.push_back(ma);
  if (sc.grasp) {
    plot::Marker mb;
    mb.x = sc.place[0];
    mb.y = sc.place[1];
    mb.shape = 's';
    mb.color = "#555555";
    mb.label = "place B";
    a.markers.push_back(mb);
    plot::Marker mf;
    mf.x = d.s.object_final[0];
    mf.y = d.s.object_final[1];
    mf.shape = 'x';
    mf.color = plot::color::kBlack;
    mf.label = "object final";
    a.markers.push_back(mf);
  }
  for (const auto& e : d.r.goal_events()) {
    if (e.move_index < 0) continue;
    plot::Marker m;
    m.x = e.target[0];
    m.y = e.target[1];
    m.color = move_color(e.move_index);
    m.label = "target " + std::to_string(e.move_index + 1);
    m.size = 6;
    a.markers.push_back(m);
    plot::Marker mb = m;
    mb.x = e.result.base_pose[0];
    mb.y = e.result.base_pose[1];
    mb.shape = 's';
    mb.size = 4.5;
    mb.label = "M-KMP base " + std::to_string(e.move_index + 1);
    a.markers.push_back(mb);
  }
  return a;
}

}  // namespace

bool write_report(const Runner& runner, const Summary& s, const std::string& dir, std::vector<std::string>* files,
                  std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    if (error) *error = dir + ": cannot create the output folder (" + ec.message() + ")";
    return false;
  }
  auto put = [&](const std::string& name, const std::string& text) {
    const std::string p = (fs::path(dir) / name).string();
    std::ofstream f(p, std::ios::binary);
    f << text;
    if (!f) {
      if (error) *error = p + ": write failed";
      return false;
    }
    if (files) files->push_back(p);
    return true;
  };
  if (!put("summary.md", summary_markdown(s)) || !put("summary.json", summary_json(s))) return false;
  const std::string csv = (fs::path(dir) / "log.csv").string();
  if (!runner.log().write_csv(csv, error)) return false;
  if (files) files->push_back(csv);
  const std::string mcap = (fs::path(dir) / "log.mcap").string(), replay = (fs::path(dir) / "replay.html").string();
  if (!write_log_mcap(runner, mcap, error) || !write_replay_html(runner, s, replay, error)) return false;
  if (files) files->insert(files->end(), {mcap, replay});

  PlotData d{runner, s, runner.log().column(k_t)};
  const std::string subtitle = s.scenario + " | RMSE EE pos " + triple(s.rmse_ee_position) + " m, base " +
                               triple(s.rmse_base) + " | " + (s.success() ? "PASS" : "FAIL");
  auto fig = [&](const std::string& title, std::vector<Axes> panels, int cols) {
    Figure f;
    f.title = title;
    f.subtitle = subtitle;
    f.columns = cols;
    f.panels = std::move(panels);
    return f;
  };
  auto save = [&](const std::string& name, const Figure& f) {
    const std::string p = (fs::path(dir) / name).string();
    if (!plot::write_svg(f, p, error)) return false;
    if (files) files->push_back(p);
    return true;
  };
  std::vector<Axes> all;
  for (auto* rowf : {&ee_world_row, &ee_arm_row, &base_row, &ee_vel_row}) {
    auto row = (*rowf)(d);
    all.insert(all.end(), row.begin(), row.end());
  }
  Figure overview = fig("EE (W), EE (arm frame R), base pose, EE velocity: desired vs actual", all, 3);
  overview.panel_height = 250;
  Figure td = fig("Top-down x-y view", {topdown(d)}, 1);
  td.panel_width = 1000;
  td.panel_height = 640;
  return save("overview.svg", overview) && save("topdown.svg", td) &&
         save("ee_world.svg", fig("EE position in the world frame W", ee_world_row(d), 3)) &&
         save("ee_arm_frame.svg", fig("EE position in the arm base frame R", ee_arm_row(d), 3)) &&
         save("base.svg", fig("Mobile base pose", base_row(d), 3)) &&
         save("ee_velocity.svg", fig("EE velocity in W", ee_vel_row(d), 3));
}

}  // namespace wbl::sim::run
