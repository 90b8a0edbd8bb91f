#include "wbl/sim/run/replay_html.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "wbl/kinematics/whole_body.hpp"
#include "replay/replay_assets.hpp"

namespace wbl::sim::run {
namespace {

/// Appends a number with `decimals` after the point, trailing zeros dropped ("1.5", "-0.0123", "2").
void num(std::string& o, double v, int decimals) {
  if (!std::isfinite(v)) {
    o += "null";
    return;
  }
  char b[40];
  const int n = std::snprintf(b, sizeof b, "%.*f", decimals, v);
  int end = n;
  if (std::strchr(b, '.') != nullptr) {
    while (end > 0 && b[end - 1] == '0') --end;
    if (end > 0 && b[end - 1] == '.') --end;
  }
  if (end == 2 && b[0] == '-' && b[1] == '0') {  // "-0"
    o += '0';
    return;
  }
  o.append(b, static_cast<std::size_t>(end));
}

/// JSON string, safe inside a <script> element ("</" written as "<\/").
void str(std::string& o, const std::string& s) {
  o += '"';
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (c == '\n') {
      o += "\\n";
    } else if (static_cast<unsigned char>(c) < 0x20) {
      o += ' ';
    } else if (c == '/' && i > 0 && s[i - 1] == '<') {
      o += "\\/";
    } else {
      o += c;
    }
  }
  o += '"';
}

/// A JSON array of numbers collected as the frames are visited.
struct Series {
  const char* name;
  int decimals;
  std::string text = "[";
  void add(double v) {
    if (text.size() > 1) text += ',';
    num(text, v, decimals);
  }
};

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

}  // namespace

bool write_replay_html(const RunRecord& runner, const Summary& s, const std::string& path, std::string* error) {
  const TickLog& log = *runner.log;
  const skill::SkillConfig& cfg = runner.config;
  const std::size_t n = log.size();
  const double dt = n > 1 ? log[1][k_t] - log[0][k_t] : 1e-3;
  const auto stride = static_cast<std::size_t>(std::max(1.0, std::round(kReplayFramePeriod / dt)));

  // Frames: every stride-th tick and the last one. Arm points are the project's forward kinematics in W: the arm
  // base R (link0), link1..link7, flange and hand TCP (kinematics::arm_frames), and the TCP's y axis (the finger
  // direction of the Franka Hand).
  Series t{"t", 3}, base{"base", 4}, arm{"arm", 4}, finger{"finger", 3}, ref{"ref", 4}, obj{"obj", 4},
      grasped{"grasped", 0}, err{"err_mm", 3}, iters{"iters", 0}, iters_max{"iters_max", 0}, mode{"mode", 0};
  int iter_peak = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const TickRow& r = log[i];
    iter_peak = std::max(iter_peak, static_cast<int>(r[k_hqp_iters]));
    if (i % stride != 0 && i + 1 != n) continue;
    BaseVec qb(r[k_base_x], r[k_base_y], r[k_base_yaw]);
    ArmVec qa;
    for (int j = 0; j < kArmDof; ++j) qa[j] = r[static_cast<std::size_t>(k_q1 + j)];
    kinematics::Pose r_in_w;
    kinematics::arm_base_pose(cfg.mount, qb, r_in_w);
    kinematics::ArmFrames frames;
    kinematics::arm_frames(qa, frames);
    t.add(r[k_t]);
    for (int k = 0; k < 3; ++k) base.add(qb[k]);
    for (int k = 0; k < 3; ++k) arm.add(r_in_w.position[k]);
    for (const kinematics::Pose& f : frames) {
      const Vec3 p = r_in_w.rotation * f.position + r_in_w.position;
      for (int k = 0; k < 3; ++k) arm.add(p[k]);
    }
    const Vec3 fy = r_in_w.rotation * frames.back().rotation.col(1);
    for (int k = 0; k < 3; ++k) finger.add(fy[k]);
    for (int k = 0; k < 3; ++k) ref.add(r[static_cast<std::size_t>(k_ref_px + k)]);
    for (int k = 0; k < 3; ++k) obj.add(r[static_cast<std::size_t>(k_obj_x + k)]);
    grasped.add(r[k_obj_grasped]);
    const Vec3 e(r[k_ref_px] - r[k_ee_px], r[k_ref_py] - r[k_ee_py], r[k_ref_pz] - r[k_ee_pz]);
    err.add(1e3 * e.norm());
    iters.add(r[k_hqp_iters]);
    iters_max.add(iter_peak);
    mode.add(r[k_ctrl_mode]);
    iter_peak = 0;
  }

  std::string d = "{\"scenario\":";
  str(d, s.scenario);
  d += ",\"description\":";
  str(d, s.description);
  d += ",\"result\":";
  str(d, s.success() ? "PASS" : "FAIL");
  d += ",\"failures\":[";
  for (std::size_t i = 0; i < s.failures.size(); ++i) {
    if (i) d += ',';
    str(d, s.failures[i]);
  }
  d += "],\"rmse\":{\"ee\":[";
  for (int k = 0; k < 3; ++k) {
    if (k) d += ',';
    num(d, s.rmse_ee_position[static_cast<std::size_t>(k)], 4);
  }
  d += "],\"base\":[";
  for (int k = 0; k < 3; ++k) {
    if (k) d += ',';
    num(d, s.rmse_base[static_cast<std::size_t>(k)], 4);
  }
  d += "]},\"duration\":";
  num(d, s.duration, 3);
  d += ",\"frame_period\":";
  num(d, double(stride) * dt, 4);
  d += ",\"base_size\":[";
  num(d, cfg.footprint.length, 3);
  d += ',';
  num(d, cfg.footprint.width, 3);
  d += ',';
  num(d, cfg.mount.z, 3);
  d += "],\"arm_points\":" + std::to_string(kinematics::kArmFrameCount + 1);
  d += ",\"boxes\":[";
  for (int i = 0; i < cfg.obstacles.count; ++i) {
    const world::Obstacle& b = cfg.obstacles.boxes[static_cast<std::size_t>(i)];
    if (i) d += ',';
    d += '[';
    for (double v : {b.x_min, b.x_max, b.y_min, b.y_max, b.top_z}) {
      num(d, v, 3);
      d += ',';
    }
    d += b.kind == world::ObstacleKind::kTable ? "1]" : "0]";
  }
  d += "],\"object_start\":[";
  const Scenario& sc = *runner.scenario;
  for (int k = 0; k < 3; ++k) {
    if (k) d += ',';
    num(d, sc.object_start[k], 4);
  }
  d += "],\"place\":";
  if (s.pick_required) {
    d += '[';
    for (int k = 0; k < 3; ++k) {
      if (k) d += ',';
      num(d, s.place_point[k], 4);
    }
    d += ']';
  } else {
    d += "null";
  }
  // Targets (each human move and the place goal) and the timeline's events.
  d += ",\"targets\":[";
  bool first = true;
  std::string events = "[";
  const auto event = [&](double t0, double t1, const char* kind, const std::string& label) {
    if (events.size() > 1) events += ',';
    events += "{\"t\":";
    num(events, t0, 3);
    events += ",\"t1\":";
    num(events, t1, 3);
    events += ",\"kind\":\"";
    events += kind;
    events += "\",\"label\":";
    str(events, label);
    events += '}';
  };
  for (const RunEvent& e : runner.events) {
    if (!e.goal.changed || !ok(e.goal.status)) continue;  // the reference already encoded it, or it was refused
    if (!first) d += ',';
    first = false;
    const bool place = e.goal.role == hal::TargetRole::kPlace;
    d += "{\"move\":" + std::to_string(e.move_index + 1) + ",\"kind\":\"";
    d += place ? "place" : e.goal.pick ? "pick" : "reach";
    d += "\",\"t\":";
    num(d, e.t, 3);
    d += ",\"t_via\":";
    num(d, e.t_via, 3);
    d += ",\"p\":[";
    for (int k = 0; k < 3; ++k) {
      if (k) d += ',';
      num(d, e.goal.target[k], 4);
    }
    d += "],\"base_goal\":[";
    for (int k = 0; k < 3; ++k) {
      if (k) d += ',';
      num(d, e.goal.base_pose[k], 4);
    }
    d += "]}";
    if (e.move_index >= 0) {
      event(e.t, e.t, "move", "move " + std::to_string(e.move_index + 1) + (e.goal.pick ? " (pick)" : " (reach)"));
    }
  }
  if (s.t_grasp >= 0) event(s.t_grasp, s.t_grasp, "grasp", "grasp");
  if (s.t_release >= 0) event(s.t_release, s.t_release, "release", "release");
  for (std::size_t i = 0; i < n;) {  // safe stops: runs of ticks in mode 1
    if (log[i][k_ctrl_mode] < 0.5) {
      ++i;
      continue;
    }
    const std::size_t a = i;
    while (i < n && log[i][k_ctrl_mode] > 0.5) ++i;
    event(log[a][k_t], log[i - 1][k_t], "safe_stop", "safe stop (" + std::to_string(i - a) + " ticks)");
  }
  events += ']';
  d += "],\"events\":" + events + ",\"frames\":{";
  first = true;
  for (Series* se : {&t, &base, &arm, &finger, &ref, &obj, &grasped, &err, &iters, &iters_max, &mode}) {
    if (!first) d += ',';
    first = false;
    d += '"';
    d += se->name;
    d += "\":" + se->text + ']';
  }
  d += "}}";

  std::ofstream f(path, std::ios::binary);
  f << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<link rel=\"icon\" href=\"data:,\">\n<title>wbl replay: " << html_escape(s.scenario) << "</title>\n<style>\n"
    << replay_css() << "</style>\n</head>\n<body>\n"
    << "<script id=\"wbl-data\" type=\"application/json\">" << d << "</script>\n<script>\n"
    << replay_js() << "</script>\n</body>\n</html>\n";
  f.close();
  if (!f) {
    if (error) *error = path + ": write failed";
    return false;
  }
  return true;
}

}  // namespace wbl::sim::run
