#include "wbl/sim/run/report.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"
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

namespace {

/// The room: the bounding box of the walls (a point outside it, or inside a wall, has left the room).
struct Room {
  bool any = false;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, top = 0.0;
};

Room room_of(const world::ObstacleMap& m) {
  Room r;
  for (int i = 0; i < m.count; ++i) {
    const world::Obstacle& b = m.boxes[static_cast<std::size_t>(i)];
    if (b.kind != world::ObstacleKind::kWall) continue;
    r.any = true;
    r.x0 = std::min(r.x0, b.x_min);
    r.x1 = std::max(r.x1, b.x_max);
    r.y0 = std::min(r.y0, b.y_min);
    r.y1 = std::max(r.y1, b.y_max);
    r.top = std::max(r.top, b.top_z);
  }
  return r;
}

bool outside_room(const Room& r, const world::ObstacleMap& m, double x, double y, double z) {
  if (!r.any) return false;
  if (x < r.x0 || x > r.x1 || y < r.y0 || y > r.y1 || z < 0.0 || z > r.top) return true;
  for (int i = 0; i < m.count; ++i) {
    const world::Obstacle& b = m.boxes[static_cast<std::size_t>(i)];
    if (b.kind == world::ObstacleKind::kWall && x > b.x_min && x < b.x_max && y > b.y_min && y < b.y_max) return true;
  }
  return false;
}

/// Hand points checked against table tops: the wrist (link 6 and link 7 frame origins), the flange and the hand
/// TCP (the fingertips), by the project's forward kinematics (wbl/kinematics/whole_body.hpp).
constexpr int kHandFrames[] = {5, 6, kArmDof, kArmDof + 1};
constexpr const char* kHandFrameNames[] = {"wrist (link 6)", "wrist (link 7)", "flange", "hand TCP"};

void add_check(Summary& s, const std::string& name, double value, double limit, const std::string& unit,
               bool at_least, const std::string& detail = "") {
  Check c{name, value, limit, unit, at_least, true, detail};
  c.pass = std::isfinite(value) && (at_least ? value >= limit : value <= limit);
  if (!c.pass) {
    s.failures.push_back(name + ": " + fmt("%.6g", value) + " " + unit + (at_least ? " < " : " > ") +
                         fmt("%.6g", limit) + " " + unit + (detail.empty() ? "" : " (" + detail + ")"));
  }
  s.checks.push_back(c);
}


/// The plant's truth as far as the log tells it (a run on the robot): the footprint at the odometry pose against the
/// map, the measured joints against the Panda limits, the gripper command's closing and opening.
PlantTruth plant_from_log(const RunRecord& run) {
  PlantTruth p;
  const TickLog& log = *run.log;
  const skill::SkillConfig& cfg = run.config;
  p.contacts.min_clearance = 1e9;
  bool closed = false;
  Vec3 offset = Vec3::Zero();
  for (std::size_t i = 0; i < log.size(); ++i) {
    const TickRow& r = log[i];
    const BaseVec pose(r[k_base_x], r[k_base_y], r[k_base_yaw]);
    for (int b = 0; b < cfg.obstacles.count; ++b) {
      if (footprint_overlaps(pose, cfg.footprint, cfg.obstacles.boxes[static_cast<std::size_t>(b)])) {
        ++p.contacts.touching_ticks;
        break;
      }
    }
    for (int j = 0; j < kArmDof; ++j) {
      const auto k = static_cast<std::size_t>(j);
      const double mid = 0.5 * (kinematics::panda::kQMax[k] + kinematics::panda::kQMin[k]);
      const double half = 0.5 * (kinematics::panda::kQMax[k] - kinematics::panda::kQMin[k]);
      p.arm.max_position_ratio = std::max(p.arm.max_position_ratio, std::abs(r[k_q1 + j] - mid) / half);
      p.arm.max_velocity_ratio = std::max(p.arm.max_velocity_ratio, std::abs(r[k_dq1 + j]) / kinematics::panda::kDqMax[k]);
    }
    const Vec3 ee(r[k_ee_px], r[k_ee_py], r[k_ee_pz]);
    const bool close = r[k_gripper] != 0.0;
    if (close && !closed) {
      p.object.grasped = true;
      p.object.grasp_time = r[k_t];
      p.object.grasp_ee_velocity = Vec3(r[k_ee_vx], r[k_ee_vy], r[k_ee_vz]);
      offset = Vec3(r[k_obj_x], r[k_obj_y], r[k_obj_z]) - ee;
    } else if (!close && closed) {
      p.object.grasped = false;
      p.object.placed = true;
      p.object.release_time = r[k_t];
      p.object.release_position = p.object.position;  // where the hand let go (the previous tick's position)
    }
    if (close) p.object.position = ee + offset;
    closed = close;
  }
  if (!p.object.grasped && !p.object.placed && log.size() > 0) {
    const TickRow& r = log[log.size() - 1];
    p.object.position = Vec3(r[k_obj_x], r[k_obj_y], r[k_obj_z]);
  }
  return p;
}

}  // namespace

Summary summarize(const RunRecord& run, const Tolerances& tol) {
  Summary s;
  const Scenario& sc = *run.scenario;
  const skill::SkillConfig& cfg = run.config;
  const TickLog& log = *run.log;
  s.scenario = sc.name;
  s.description = sc.description;
  s.scenario_file = sc.file;
  s.model = run.model_path;
  s.skill_file = run.skill_file;
  s.world = run.world;
  s.duration = sc.duration;
  s.time_rate = cfg.time_rate;
  s.ticks = run.ticks;
  s.log_hash = run.log_hash;
  s.base_tracking = cfg.base_tracking;
  s.grasp_skill = cfg.grasp;
  s.overrides = run.overrides;
  s.tol = tol;
  s.counters = run.counters;
  s.mean_hqp_iterations = s.counters.ticks > 0 ? double(s.counters.hqp_iteration_sum) / double(s.counters.ticks) : 0.0;
  const std::size_t n = log.size();
  if (n == 0) {
    s.failures.push_back("no log rows (run not executed or keep_log off)");
    return s;
  }
  if (!log.error().empty()) s.failures.push_back(log.error() + " (rows lost: the checks are incomplete)");
  const PlantTruth plant = run.plant_known ? run.plant : plant_from_log(run);
  const double dt = n > 1 ? log[1][k_t] - log[0][k_t] : 1e-3;

  // RMSE (eq. 9), speeds, the reference.
  const Room room = room_of(cfg.obstacles);
  std::array<double, 3> sp{}, sv{}, sb{};
  double ymin = 1e9, ymax = -1e9, rymin = 1e9, rymax = -1e9;
  kinematics::ArmFrames frames;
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
    const double v = std::sqrt(r[k_ee_vx] * r[k_ee_vx] + r[k_ee_vy] * r[k_ee_vy] + r[k_ee_vz] * r[k_ee_vz]);
    if (!(v <= s.max_ee_speed)) s.max_ee_speed = v, s.t_max_ee_speed = r[k_t];
    if (i + 1 < n) {
      double d2 = 0.0;
      for (int k = 0; k < 3; ++k) d2 += std::pow(log[i + 1][k_ref_px + k] - r[k_ref_px + k], 2);
      s.max_reference_step = std::max(s.max_reference_step, std::sqrt(d2));
    }
    if (outside_room(room, cfg.obstacles, r[k_ref_px], r[k_ref_py], r[k_ref_pz]) ||
        outside_room(room, cfg.obstacles, r[k_ref_bx], r[k_ref_by], 0.0)) {
      ++s.reference_outside_room_ticks;
    }
    // Hand points vs table tops (forward kinematics of the logged joints and base pose).
    ArmVec q;
    for (int j = 0; j < kArmDof; ++j) q[j] = r[k_q1 + j];
    kinematics::arm_frames(q, frames);
    kinematics::Pose r_in_w;
    kinematics::arm_base_pose(cfg.mount, BaseVec(r[k_base_x], r[k_base_y], r[k_base_yaw]), r_in_w);
    for (int h = 0; h < 4; ++h) {
      const Vec3 pw = r_in_w.rotation * frames[static_cast<std::size_t>(kHandFrames[h])].position + r_in_w.position;
      for (int b = 0; b < cfg.obstacles.count; ++b) {
        const world::Obstacle& ob = cfg.obstacles.boxes[static_cast<std::size_t>(b)];
        if (ob.kind != world::ObstacleKind::kTable) continue;
        if (pw[0] < ob.x_min || pw[0] > ob.x_max || pw[1] < ob.y_min || pw[1] > ob.y_max) continue;
        const double height = pw[2] - ob.top_z;
        if (height < s.min_hand_table_height) {
          s.min_hand_table_height = height;
          s.min_hand_point = std::string(kHandFrameNames[h]) + " at t = " + fmt("%.3f", r[k_t]) + " s";
        }
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    s.rmse_ee_position[k] = std::sqrt(sp[k] / double(n));
    s.rmse_ee_velocity[k] = std::sqrt(sv[k] / double(n));
    s.rmse_base[k] = std::sqrt(sb[k] / double(n));
  }
  s.base_yaw_range = ymax - ymin;
  s.learned_yaw_range = rymax - rymin;

  // Targets: the object's goals (the start position and every move). A goal is active from its tick until the
  // next object goal; it is required unless a later move replaced it before its via time.
  std::vector<const RunEvent*> objects;
  const RunEvent* place = nullptr;
  std::uint64_t refused = 0;   // object targets and place points the skill refused
  std::string refused_place;  // why the last refused place point was refused
  for (const auto& e : run.events) {
    if (e.goal.role == hal::TargetRole::kObject) objects.push_back(&e);
    if (e.goal.role == hal::TargetRole::kPlace) place = &e;
    if (e.goal.role == hal::TargetRole::kPlace && !ok(e.goal.status)) {
      ++refused;
      refused_place = std::string("place point refused: ") + skill::to_string(e.goal.refusal);
    }
    s.max_update_jump_position = std::max(s.max_update_jump_position, e.goal.jump_position);
    s.max_update_jump_velocity = std::max(s.max_update_jump_velocity, e.goal.jump_velocity);
  }
  for (std::size_t m = 0; m < objects.size(); ++m) {
    const RunEvent& e = *objects[m];
    TargetCheck tc;
    tc.move = e.move_index + 1;
    tc.pick = e.goal.pick;
    tc.target = e.goal.target;
    tc.t_move = e.t;
    tc.changed = e.goal.changed;
    tc.status = e.goal.status;
    tc.refusal = e.goal.refusal;
    tc.base_goal = e.goal.base_pose;
    tc.outside_demos = e.goal.outside_demos;
    // The demonstrated target (no update) is due at the learned pick time.
    tc.t_via = e.goal.changed ? e.t_via
                              : (run.task.tau_pick - log[0][k_tau]) / std::max(s.time_rate, 1e-9);
    // The via-point is due when the reference clock gets there: the first tick from the update on whose
    // reference time is at or past the via-point's.
    const double tau_via = e.goal.changed ? e.goal.tau_via : run.task.tau_pick;
    for (std::size_t i = 0; i < n && tc.t_reached < 0.0; ++i) {
      if (log[i][k_t] >= e.t && log[i][k_tau] >= tau_via) tc.t_reached = log[i][k_t];
    }
    const double t_end = m + 1 < objects.size() ? objects[m + 1]->t : 1e18;
    if (m + 1 < objects.size()) tc.t_replaced = t_end;
    // Required: accepted, not replaced before its via time, due within the run; a target the reference already
    // encoded (no update) is required only for a pick (the demonstrated reference is not a reach via-point).
    tc.required = ok(e.goal.status) && (tc.t_replaced < 0.0 || tc.t_replaced > tc.t_via) &&
                  tc.t_via < sc.duration && (e.goal.changed || e.goal.pick);
    if (!ok(e.goal.status)) ++refused;
    tc.min_distance = 1e9;
    for (std::size_t i = 0; i < n; ++i) {
      const TickRow& r = log[i];
      if (r[k_t] < e.t || r[k_t] >= t_end) continue;
      const double d = (Vec3(r[k_ee_px], r[k_ee_py], r[k_ee_pz]) - e.goal.target).norm();
      if (d < tc.min_distance) tc.min_distance = d, tc.t_min = r[k_t];
      if (tc.t_reached >= 0.0 && std::abs(r[k_t] - tc.t_reached) < 0.5 * dt) tc.distance_at_via = d;
    }
    tc.reached = tc.min_distance <= tol.target_reach;
    s.targets.push_back(tc);
  }
  for (const auto& tc : s.targets) {
    if (!tc.required) continue;
    const std::string name = tc.move == 0 ? "object at the start" : "target " + std::to_string(tc.move);
    add_check(s, name + " reached (" + (tc.pick ? "pick" : "reach") + ")", tc.min_distance, tol.target_reach, "m",
              false, "closest at t = " + fmt("%.2f", tc.t_min) + " s; via at " + fmt("%.2f", tc.t_via) + " s");
  }
  add_check(s, "targets refused", double(refused), 0.0, "", false, refused_place);

  // Pick and place (what the plant's gripper did).
  const ObjectState& obj = plant.object;
  const TargetCheck* pick = nullptr;
  for (const auto& tc : s.targets) {
    if (tc.pick && tc.required) pick = &tc;
  }
  s.pick_required = pick != nullptr;
  s.grasped = obj.grasp_time >= 0.0;
  s.placed = obj.placed;
  s.t_grasp = obj.grasp_time;
  s.t_release = obj.release_time;
  s.grasp_velocity = obj.grasp_ee_velocity;
  s.object_final = obj.position;
  s.place_point = place != nullptr ? place->goal.target : run.task.place_position;
  // The place is judged where the gripper let the object go: a person may move it afterwards (that is a new
  // target, not a place error).
  const Vec3& placed_at = obj.placed ? obj.release_position : obj.position;
  s.place_error_xy = std::hypot(placed_at[0] - s.place_point[0], placed_at[1] - s.place_point[1]);
  if (s.pick_required) {
    for (const auto& e : run.events) {
      if (e.goal.role == hal::TargetRole::kObject && e.goal.pick) s.requested_velocity = e.goal.velocity;
    }
    if (!pick->changed) s.requested_velocity = run.task.contact_velocity;
    bool at_via = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (pick->t_reached >= 0.0 && std::abs(log[i][k_t] - pick->t_reached) < 0.5 * dt) {
        s.via_velocity = Vec3(log[i][k_ee_vx], log[i][k_ee_vy], log[i][k_ee_vz]);
        at_via = true;
      }
    }
    s.pick_velocity_error = at_via ? (s.via_velocity - s.requested_velocity).norm() : std::nan("");
    add_check(s, "object grasped", s.grasped ? 1.0 : 0.0, 1.0, "", true,
              s.grasped ? "t = " + fmt("%.3f", s.t_grasp) + " s" : "never");
    add_check(s, "pick velocity at the via time", s.pick_velocity_error, tol.pick_velocity, "m/s", false,
              pick->t_reached < 0.0
                  ? "the reference never reached the via-point (planned for t = " + fmt("%.2f", pick->t_via) + " s)"
                  : "EE " + vec3(s.via_velocity) + " vs requested " + vec3(s.requested_velocity) + " at t = " +
                        fmt("%.2f", pick->t_reached) + " s (planned " + fmt("%.2f", pick->t_via) + " s)");
    add_check(s, "object placed", s.placed ? 1.0 : 0.0, 1.0, "", true,
              s.placed ? "t = " + fmt("%.3f", s.t_release) + " s" : "the gripper never opened at the place point");
    if (s.placed) {
      add_check(s, "place error (x-y)", s.place_error_xy, tol.place, "m", false,
                "released at " + vec3(obj.release_position) + "; now at " + vec3(s.object_final));
    }
  }

  // Safety.
  const ContactStats& cs = plant.contacts;
  s.begin_contacts = cs.begin_contacts;
  s.touching_ticks = cs.touching_ticks;
  s.min_clearance = cs.min_clearance;
  s.max_penetration = cs.max_penetration;
  add_check(s, "base footprint touching an obstacle", double(cs.touching_ticks), 0.0, "ticks", false,
            "min clearance " + fmt("%.4f", cs.min_clearance) + " m");
  add_check(s, "hand height over a table top", s.min_hand_table_height > 1e8 ? 1e9 : s.min_hand_table_height,
            tol.hand_table_clearance, "m", true, s.min_hand_table_height > 1e8 ? "never over a table" : s.min_hand_point);
  add_check(s, "EE speed", s.max_ee_speed, tol.ee_speed, "m/s", false, "at t = " + fmt("%.3f", s.t_max_ee_speed) + " s");
  add_check(s, "reference jump at an update", s.max_update_jump_position, tol.update_jump, "m", false);
  add_check(s, "reference outside the room", double(s.reference_outside_room_ticks), 0.0, "ticks", false,
            room.any ? "EE or base reference outside the walls" : "no walls in the map");
  const ArmLimitStats& al = plant.arm;
  s.plant_position_clamps = al.position_clamps;
  s.plant_velocity_clamps = al.velocity_clamps;
  s.plant_accel_clamps = al.accel_clamps;
  s.max_joint_position_ratio = al.max_position_ratio;
  s.max_joint_velocity_ratio = al.max_velocity_ratio;
  add_check(s, "arm joint position limit hits", double(al.position_clamps), 0.0, "ticks", false,
            "max use " + fmt("%.3f", al.max_position_ratio) + " of the half range");
  add_check(s, "arm joint velocity limit hits", double(al.velocity_clamps), 0.0, "ticks", false,
            "max use " + fmt("%.3f", al.max_velocity_ratio));
  add_check(s, "controller safe-stop ticks", double(s.counters.safe_stop_ticks), 0.0, "ticks", false);
  add_check(s, "reference sample errors", double(s.counters.reference_errors), 0.0, "ticks", false);
  add_check(s, "route windows dropped while fading", double(s.counters.route_windows_dropped), 0.0, "windows", false,
            "each steps the reference");
  if (!cfg.base_tracking) {
    add_check(s, "without base tracking: base yaw range", s.base_yaw_range, tol.yaw_without, "rad", false,
              "learned turn " + fmt("%.3f", s.learned_yaw_range) + " rad");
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
    << "| skill | `" << s.skill_file << "` |\n"
    << "| skill overrides (scenario) | " << (s.overrides.empty() ? std::string("none") : "") ;
  for (std::size_t i = 0; i < s.overrides.size(); ++i) o << (i ? ", " : "") << "`" << s.overrides[i] << "`";
  o << " |\n| duration | " << fmt("%.3f", s.duration) << " s (" << s.ticks << " ticks at 1 kHz), time_rate "
    << fmt("%.3f", s.time_rate) << " |\n| base tracking (HQP level 2) | " << (s.base_tracking ? "on" : "off")
    << " |\n| log hash (FNV-1a 64 over every value) | `" << s.log_hash << "` |\n\n";
  o << "## RMSE (eq. 9), paper layout\n\n| Experiment | this run | paper" << (p.table[0] ? std::string(" (") + p.table + ")" : "")
    << " |\n|---|---|---|\n";
  o << "| RMSE_EEPos (m) | " << triple(s.rmse_ee_position) << " | " << p.ee_position << " |\n";
  o << "| RMSE_EEVel (m/s) | " << triple(s.rmse_ee_velocity) << " | " << p.ee_velocity << " |\n";
  o << "| RMSE_base (m, m, rad) | " << triple(s.rmse_base) << (s.base_tracking ? "" : " (not tracked)") << " | "
    << p.base << " |\n\n";
  if (!s.targets.empty()) {
    o << "## Targets (the object as perception reported it)\n\n"
      << "| # | kind | at (s) | target (m, W) | via at (s) | M-KMP base (m, m, rad) | outside demos | "
         "min EE distance (m) | at (s) | required | reached (<= " << fmt("%.3f", s.tol.target_reach) << " m) |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& t : s.targets) {
      o << "| " << (t.move == 0 ? std::string("start") : std::to_string(t.move)) << " | " << (t.pick ? "pick" : "reach")
        << " | " << fmt("%.2f", t.t_move) << " | " << vec3(t.target) << " | " << fmt("%.2f", t.t_via) << " | "
        << (t.changed ? triple({t.base_goal[0], t.base_goal[1], t.base_goal[2]}) : std::string("(demonstrated)"))
        << " | " << (t.outside_demos ? "yes" : "no") << " | " << fmt("%.4f", t.min_distance) << " | "
        << fmt("%.2f", t.t_min) << " | "
        << (t.required               ? std::string("yes")
            : !ok(t.status)          ? std::string("refused: ") + skill::to_string(t.refusal)
            : t.t_replaced >= 0.0 && t.t_replaced <= t.t_via ? "no (replaced at " + fmt("%.2f", t.t_replaced) + " s)"
            : !t.changed             ? std::string("no (the demonstrated target)")
                                     : std::string("no (due after the run)"))
        << " | " << (t.reached ? "yes" : (t.required ? "**no**" : "no")) << " |\n";
    }
    o << "\n";
  }
  o << "## Checks\n\n| check | value | limit | result | detail |\n|---|---|---|---|---|\n";
  for (const Check& c : s.checks) {
    o << "| " << c.name << " | " << fmt("%.6g", c.value) << " " << c.unit << " | " << (c.at_least ? ">= " : "<= ")
      << fmt("%.6g", c.limit) << " " << c.unit << " | " << (c.pass ? "pass" : "**FAIL**") << " | " << c.detail << " |\n";
  }
  o << "\n## Other figures\n\n| figure | value |\n|---|---|\n"
    << "| EE velocity when the gripper closed (m/s, W) | " << vec3(s.grasp_velocity) << " |\n"
    << "| max base speed / yaw rate | " << fmt("%.3f", s.max_base_speed) << " m/s / " << fmt("%.3f", s.max_base_yaw_rate)
    << " rad/s |\n"
    << "| base contacts (BeginContact) / max penetration | " << s.begin_contacts << " / " << fmt("%.4f", s.max_penetration) << " m |\n"
    << "| arm acceleration clips (plant) | " << s.plant_accel_clamps << " ticks |\n"
    << "| controller limit-conflict / resync / torque-saturated ticks | " << s.counters.limits_conflict_ticks << " / "
    << s.counters.resync_ticks << " / " << s.counters.torque_saturated_ticks << " |\n"
    << "| HQP iterations mean / max / iteration-limit ticks | " << fmt("%.2f", s.mean_hqp_iterations) << " / "
    << s.counters.max_hqp_iterations << " / " << s.counters.iteration_limit_ticks << " |\n"
    << "| reference velocity jump at an update | " << fmt("%.2e", s.max_update_jump_velocity) << " m/s |\n"
    << "| max reference step per tick | " << fmt("%.2e", s.max_reference_step) << " m |\n"
    << "| reference past the learned span | " << s.counters.past_span_ticks << " ticks |\n"
    << "| reference clock slowed by a speed cap / by the robot's lag / for the person's schedule | "
    << s.counters.clock_speed_limited_ticks << " / " << s.counters.clock_lag_limited_ticks << " / "
    << s.counters.clock_scheduled_ticks << " ticks |\n"
    << "| base yaw range actual / learned | " << fmt("%.3f", s.base_yaw_range) << " / " << fmt("%.3f", s.learned_yaw_range)
    << " rad |\n\n";
  o << "Velocities are in run time (the reference's d p / d tau times time_rate). Plots: `overview.svg` (like the "
       "paper's Figs 5-7), `topdown.svg`, `ee_world.svg`, `ee_arm_frame.svg`, `base.svg`, `ee_velocity.svg`; per-tick "
       "log: `log.csv` and `log.mcap` (Foxglove, PlotJuggler); the run to watch in a browser: `replay.html`.\n";
  return o.str();
}

std::string summary_json(const Summary& s) {
  std::ostringstream o;
  auto num = [](double v) { return std::isfinite(v) ? fmt("%.9g", v) : std::string("null"); };
  auto arr = [&](const std::array<double, 3>& v) { return "[" + num(v[0]) + ", " + num(v[1]) + ", " + num(v[2]) + "]"; };
  auto v3 = [&](const Vec3& v) { return arr({v[0], v[1], v[2]}); };
  auto str = [](const std::string& x) {
    std::string r = "\"";
    for (unsigned char c : x) {
      if (c == '"' || c == '\\') {
        r += '\\';
        r += char(c);
      } else if (c < 0x20) {
        char b[8];
        std::snprintf(b, sizeof b, "\\u%04x", c);
        r += b;
      } else {
        r += char(c);
      }
    }
    return r + "\"";
  };
  auto boolean = [](bool b) { return b ? "true" : "false"; };
  o << "{\n  \"scenario\": " << str(s.scenario) << ",\n  \"scenario_file\": " << str(s.scenario_file)
    << ",\n  \"model\": " << str(s.model) << ",\n  \"skill\": " << str(s.skill_file)
    << ",\n  \"skill_overrides\": [";
  for (std::size_t i = 0; i < s.overrides.size(); ++i) o << (i ? ", " : "") << str(s.overrides[i]);
  o << "],\n  \"success\": " << boolean(s.success()) << ",\n  \"failures\": [";
  for (std::size_t i = 0; i < s.failures.size(); ++i) o << (i ? ", " : "") << str(s.failures[i]);
  o << "],\n  \"duration_s\": " << num(s.duration) << ",\n  \"ticks\": " << s.ticks << ",\n  \"time_rate\": "
    << num(s.time_rate) << ",\n  \"base_tracking\": " << boolean(s.base_tracking) << ",\n  \"log_hash\": "
    << str(s.log_hash) << ",\n  \"rmse\": {\"ee_position_m\": " << arr(s.rmse_ee_position)
    << ", \"ee_velocity_mps\": " << arr(s.rmse_ee_velocity) << ", \"base_m_m_rad\": " << arr(s.rmse_base) << "},\n";
  const PaperRow p = paper_values(s.scenario);
  o << "  \"paper\": {\"table\": " << str(p.table) << ", \"ee_position_m\": " << str(p.ee_position)
    << ", \"ee_velocity_mps\": " << str(p.ee_velocity) << ", \"base_m_m_rad\": " << str(p.base) << "},\n";
  o << "  \"checks\": [";
  for (std::size_t i = 0; i < s.checks.size(); ++i) {
    const Check& c = s.checks[i];
    o << (i ? ",\n    " : "\n    ") << "{\"name\": " << str(c.name) << ", \"value\": " << num(c.value)
      << ", \"limit\": " << num(c.limit) << ", \"unit\": " << str(c.unit) << ", \"relation\": \""
      << (c.at_least ? ">=" : "<=") << "\", \"pass\": " << boolean(c.pass) << ", \"detail\": " << str(c.detail) << "}";
  }
  o << "\n  ],\n  \"targets\": [";
  for (std::size_t i = 0; i < s.targets.size(); ++i) {
    const auto& t = s.targets[i];
    o << (i ? ",\n    " : "\n    ") << "{\"move\": " << t.move << ", \"kind\": \"" << (t.pick ? "pick" : "reach")
      << "\", \"t_move_s\": " << num(t.t_move) << ", \"t_via_s\": " << num(t.t_via) << ", \"t_reached_s\": " << num(t.t_reached) << ", \"target_m\": "
      << v3(t.target) << ", \"changed\": " << boolean(t.changed) << ", \"base_goal\": "
      << arr({t.base_goal[0], t.base_goal[1], t.base_goal[2]}) << ", \"outside_demos\": " << boolean(t.outside_demos)
      << ", \"min_distance_m\": " << num(t.min_distance) << ", \"t_min_s\": " << num(t.t_min)
      << ", \"distance_at_via_m\": " << num(t.distance_at_via) << ", \"required\": " << boolean(t.required)
      << ", \"reached\": " << boolean(t.reached) << ", \"status\": " << str(to_string(t.status))
      << ", \"refusal\": " << str(skill::to_string(t.refusal)) << "}";
  }
  o << "\n  ],\n  \"pick\": {\"required\": " << boolean(s.pick_required) << ", \"grasped\": " << boolean(s.grasped)
    << ", \"t_grasp_s\": " << num(s.t_grasp) << ", \"grasp_ee_velocity_mps\": " << v3(s.grasp_velocity)
    << ", \"via_ee_velocity_mps\": " << v3(s.via_velocity) << ", \"requested_velocity_mps\": "
    << v3(s.requested_velocity) << ", \"velocity_error_mps\": " << num(s.pick_velocity_error) << "},\n";
  o << "  \"place\": {\"placed\": " << boolean(s.placed) << ", \"t_release_s\": " << num(s.t_release)
    << ", \"place_point_m\": " << v3(s.place_point) << ", \"object_final_m\": " << v3(s.object_final)
    << ", \"error_xy_m\": " << num(s.place_error_xy) << "},\n";
  o << "  \"figures\": {\"max_ee_speed_mps\": " << num(s.max_ee_speed) << ", \"min_hand_table_height_m\": "
    << num(s.min_hand_table_height > 1e8 ? std::nan("") : s.min_hand_table_height)
    << ", \"max_update_jump_position_m\": " << num(s.max_update_jump_position)
    << ", \"max_update_jump_velocity_mps\": " << num(s.max_update_jump_velocity) << ", \"max_reference_step_m\": "
    << num(s.max_reference_step) << ", \"min_clearance_m\": " << num(s.min_clearance) << ", \"touching_ticks\": "
    << s.touching_ticks << ", \"max_base_speed_mps\": " << num(s.max_base_speed) << ", \"max_base_yaw_rate_radps\": "
    << num(s.max_base_yaw_rate) << ", \"max_joint_position_ratio\": " << num(s.max_joint_position_ratio)
    << ", \"max_joint_velocity_ratio\": " << num(s.max_joint_velocity_ratio) << ", \"hqp_iterations_mean\": "
    << num(s.mean_hqp_iterations) << ", \"hqp_iterations_max\": " << s.counters.max_hqp_iterations
    << ", \"safe_stop_ticks\": " << s.counters.safe_stop_ticks << ", \"past_span_ticks\": " << s.counters.past_span_ticks
    << ", \"clock_scheduled_ticks\": " << s.counters.clock_scheduled_ticks
    << ", \"route_windows_dropped\": " << s.counters.route_windows_dropped
    << ", \"base_yaw_range_rad\": " << num(s.base_yaw_range) << ", \"learned_yaw_range_rad\": "
    << num(s.learned_yaw_range) << "}\n}\n";
  return o.str();
}

// ---- Plots ----------------------------------------------------------------------------------------------------

namespace {

using plot::Axes;
using plot::Figure;
using plot::Series;

struct PlotData {
  const RunRecord& r;
  const Summary& s;
  std::vector<double> t;
};

Series line(const std::vector<double>& x, const std::vector<double>& y, const std::string& label, const char* color,
            bool dashed, double width = 1.6) {
  Series se;
  // Thinned here as the renderer would (the same buckets, so the SVG is unchanged): the figure then holds
  // 2000 points per series, not one per tick (a 600 s run has 600 000).
  plot::decimate(x, y, plot::Figure{}.max_points_per_series, se.x, se.y);
  se.label = label;
  se.color = color;
  se.dashed = dashed;
  se.width = width;
  return se;
}

void add_events(Axes& ax, const PlotData& d) {
  for (const auto& e : d.r.events) {
    if (e.move_index < 0 || !e.goal.changed) continue;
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
  for (const auto& e : d.r.events) {
    if (!e.goal.changed || !ok(e.goal.status)) continue;
    plot::Marker m;
    m.x = e.t_via;
    m.size = 6;
    if (e.move_index < 0) {
      m.color = "#555555";
      m.shape = 's';
      m.label = "place B (via)";
    } else {
      m.color = move_color(e.move_index);
      m.label = "target " + std::to_string(e.move_index + 1) + (e.goal.pick ? " (pick)" : " (reach)");
    }
    if (velocity) {
      if (!e.goal.pick || e.move_index < 0) continue;
      m.y = e.goal.velocity[comp];
      m.label = "contact velocity";
    } else if (base) {
      m.y = e.goal.base_pose[comp];
      m.label = e.move_index < 0 ? "M-KMP base for B" : "M-KMP base " + std::to_string(e.move_index + 1);
    } else {
      m.y = e.goal.target[comp];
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
    a.series.push_back(line(d.t, (*d.r.log).column(k_ref_px + k), "desired x_d", plot::color::kBlack, true));
    a.series.push_back(line(d.t, (*d.r.log).column(k_ee_px + k), "actual x_a", plot::color::kBlue, false));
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
    a.series.push_back(line(d.t, (*d.r.log).column(k_refr_x + k), "demonstrated (x_d rel. q_b,d)", plot::color::kBlack, true));
    a.series.push_back(line(d.t, (*d.r.log).column(k_ee_rx + k), "actual", plot::color::kGreen, false));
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
    a.series.push_back(line(d.t, (*d.r.log).column(k_ref_bx + k), "desired q_b,d", plot::color::kBlack, true));
    a.series.push_back(line(d.t, (*d.r.log).column(k_base_x + k), "actual q_b", plot::color::kOrange, false));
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
    a.series.push_back(line(d.t, (*d.r.log).column(k_ref_vx + k), "desired", plot::color::kBlack, true));
    a.series.push_back(line(d.t, (*d.r.log).column(k_ee_vx + k), "actual", plot::color::kVermillion, false, 1.2));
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
  const skill::SkillConfig& cfg = d.r.config;
  for (int i = 0; i < cfg.obstacles.count; ++i) {
    const world::Obstacle& b = cfg.obstacles.boxes[static_cast<std::size_t>(i)];
    if (b.kind != world::ObstacleKind::kTable) continue;
    a.rects.push_back({b.x_min, b.y_min, b.x_max, b.y_max, "#e8dcc8", "#a08060", "table"});
  }
  const TickLog& log = *d.r.log;
  a.series.push_back(line(log.column(k_ref_bx), log.column(k_ref_by), "base desired", plot::color::kBlack, true));
  a.series.push_back(line(log.column(k_base_x), log.column(k_base_y), "base actual", plot::color::kOrange, false, 2.0));
  a.series.push_back(line(log.column(k_ref_px), log.column(k_ref_py), "EE desired", plot::color::kGrey, true));
  a.series.push_back(line(log.column(k_ee_px), log.column(k_ee_py), "EE actual", plot::color::kBlue, false, 2.0));
  const std::size_t n = log.size();
  const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(4.0 / 1e-3));
  for (std::size_t i = 0; i < n; i += every) {
    footprint(a, log[i][k_base_x], log[i][k_base_y], log[i][k_base_yaw], cfg.footprint.length, cfg.footprint.width,
              plot::color::kOrange, 0.55);
  }
  if (n > 0) {
    footprint(a, log[n - 1][k_base_x], log[n - 1][k_base_y], log[n - 1][k_base_yaw], cfg.footprint.length,
              cfg.footprint.width, plot::color::kVermillion, 1.0);
  }
  const Scenario& sc = *d.r.scenario;
  plot::Marker ma;
  ma.x = sc.object_start[0];
  ma.y = sc.object_start[1];
  ma.shape = '^';
  ma.color = plot::color::kGreen;
  ma.label = "object start (A)";
  a.markers.push_back(ma);
  if (d.s.pick_required) {
    plot::Marker mb;
    mb.x = d.s.place_point[0];
    mb.y = d.s.place_point[1];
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
  for (const auto& e : d.r.events) {
    if (e.move_index < 0 || !e.goal.changed || !ok(e.goal.status)) continue;
    plot::Marker m;
    m.x = e.goal.target[0];
    m.y = e.goal.target[1];
    m.color = move_color(e.move_index);
    m.label = "target " + std::to_string(e.move_index + 1);
    m.size = 6;
    a.markers.push_back(m);
    plot::Marker mb = m;
    mb.x = e.goal.base_pose[0];
    mb.y = e.goal.base_pose[1];
    mb.shape = 's';
    mb.size = 4.5;
    mb.label = "M-KMP base " + std::to_string(e.move_index + 1);
    a.markers.push_back(mb);
  }
  return a;
}

}  // namespace

bool prepare_output_dir(const std::string& dir, std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    if (error) *error = dir + ": cannot create the output folder (" + ec.message() + ")";
    return false;
  }
  std::string probe = (fs::path(dir) / ".wbl-write-probe-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    if (error) *error = dir + ": cannot write in the output folder (" + std::strerror(errno) + ")";
    return false;
  }
  ::close(fd);
  ::unlink(probe.c_str());
  return true;
}

bool write_report(const RunRecord& runner, const Summary& s, const std::string& dir, std::vector<std::string>* files,
                  std::string* error) {
  namespace fs = std::filesystem;
  if (!prepare_output_dir(dir, error)) return false;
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
  if (!runner.log->write_csv(csv, error)) return false;
  if (files) files->push_back(csv);
  const std::string mcap = (fs::path(dir) / "log.mcap").string(), replay = (fs::path(dir) / "replay.html").string();
  if (!write_log_mcap(runner, mcap, error) || !write_replay_html(runner, s, replay, error)) return false;
  if (files) files->insert(files->end(), {mcap, replay});

  PlotData d{runner, s, runner.log->column(k_t)};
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
