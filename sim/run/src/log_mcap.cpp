#include "wbl/sim/run/log_mcap.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "wbl/sim/run/mcap_writer.hpp"

#ifndef WBL_VERSION
#define WBL_VERSION "unknown"
#endif

namespace wbl::sim::run {
namespace {

/// How one message field is laid out over the tick log's columns.
enum class Kind {
  kNumber,   ///< one column
  kInteger,  ///< one column, an integer value
  kBool,     ///< one column, 0 or 1
  kXyz,      ///< three columns as {x, y, z}
  kPose,     ///< three columns as {x, y, yaw}
  kTwist,    ///< three columns as {vx, vy, wz}
  kJoints,   ///< seven columns as an array
};
struct Field {
  const char* name;
  Kind kind;
  int column;               ///< first column
  const char* description;  ///< units and frame
};

// The per-tick channels, field by field (columns: tick_log.hpp).
const Field kReference[] = {
    {"t", Kind::kNumber, k_t, "[s] simulation time"},
    {"tau", Kind::kNumber, k_tau, "[s] T-KMP reference time"},
    {"ee_position", Kind::kXyz, k_ref_px, "[m] desired EE position x_d, W"},
    {"ee_velocity", Kind::kXyz, k_ref_vx, "[m/s] desired EE velocity, W"},
    {"base_pose", Kind::kPose, k_ref_bx, "[m, m, rad] desired base pose q_b,d, W"},
    {"ee_in_arm_frame", Kind::kXyz, k_refr_x, "[m] x_d in the arm frame R of q_b,d"},
};
const Field kState[] = {
    {"t", Kind::kNumber, k_t, "[s] simulation time"},
    {"ee_position", Kind::kXyz, k_ee_px, "[m] measured EE (hand TCP) position, W"},
    {"ee_velocity", Kind::kXyz, k_ee_vx, "[m/s] measured EE velocity, W"},
    {"ee_in_arm_frame", Kind::kXyz, k_ee_rx, "[m] measured EE in the arm frame R"},
    {"base_pose", Kind::kPose, k_base_x, "[m, m, rad] measured base pose, W"},
    {"base_rates", Kind::kPose, k_base_dx, "[m/s, m/s, rad/s] measured base rates, W"},
    {"q", Kind::kJoints, k_q1, "[rad] arm joints"},
    {"dq", Kind::kJoints, k_dq1, "[rad/s] arm joint rates"},
    {"object", Kind::kXyz, k_obj_x, "[m] object position, W"},
    {"object_grasped", Kind::kBool, k_obj_grasped, "the object is in the gripper"},
    {"target_sequence", Kind::kInteger, k_obj_seq, "perception's target sequence number (human moves)"},
    {"clearance", Kind::kNumber, k_clearance, "[m] base-obstacle clearance (< 0: penetration)"},
    {"touching", Kind::kBool, k_touching, "the base touches an obstacle"},
};
const Field kCommand[] = {
    {"t", Kind::kNumber, k_t, "[s] simulation time"},
    {"base_twist", Kind::kTwist, k_cmd_vx, "[m/s, m/s, rad/s] base command twist, B"},
    {"base_twist_shaped", Kind::kTwist, k_shaped_vx, "[m/s, m/s, rad/s] base twist after command shaping, B"},
    {"q", Kind::kJoints, k_qc1, "[rad] commanded arm joints q_a*"},
    {"dq", Kind::kJoints, k_dqc1, "[rad/s] commanded arm joint rates dq_a*"},
    {"tau", Kind::kJoints, k_tau1, "[Nm] commanded joint torques (eq. 8)"},
};
const Field kHqp[] = {
    {"t", Kind::kNumber, k_t, "[s] simulation time"},
    {"iterations", Kind::kInteger, k_hqp_iters, "active-set iterations this tick"},
    {"outcome", Kind::kInteger, k_hqp_outcome, "0 optimal, 1 iteration limit, 2 invalid input"},
};

// Bit order of the log's ctrl_faults column (ControllerFaults, the simulator runner's packing) and shaper_faults.
// New flags are appended (row_writer.cpp's fault_bits has the same order).
const char* const kControllerFaultNames[] = {"not_ready",     "state_invalid",      "state_non_finite",
                                             "reference_non_finite", "hqp_failed", "limits_conflict",
                                             "hqp_iteration_limit",  "resynchronized", "torque_saturated",
                                             "eigen_assert", "obstacle_braking_short",
                                             "reference_outside_workspace"};
constexpr int kControllerFaultCount = static_cast<int>(sizeof kControllerFaultNames / sizeof kControllerFaultNames[0]);
const char* const kShaperFaultNames[] = {"watchdog", "speed_limited", "accel_limited"};
const char* const kHqpOutcomeNames[] = {"optimal", "iteration_limit", "invalid_input"};

// ---- JSON text ----

void number(std::string& o, double v) {
  if (!std::isfinite(v)) {
    o += "null";
    return;
  }
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, 9);  // as log.csv
  o.append(b, r.ptr);
}
void key(std::string& o, const char* k) {
  o += '"';
  o += k;
  o += "\":";
}
void quoted(std::string& o, const char* s) {
  o += '"';
  for (const char* c = s; *c != '\0'; ++c) {
    if (*c == '"' || *c == '\\') o += '\\';
    o += *c;
  }
  o += '"';
}
void triple(std::string& o, const char* const names[3], double a, double b, double c) {
  o += '{';
  const double v[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    if (i) o += ',';
    key(o, names[i]);
    number(o, v[i]);
  }
  o += '}';
}
const char* const kXyzNames[] = {"x", "y", "z"};
const char* const kPoseNames[] = {"x", "y", "yaw"};
const char* const kTwistNames[] = {"vx", "vy", "wz"};
const char* const* names_of(Kind k) {
  return k == Kind::kPose ? kPoseNames : k == Kind::kTwist ? kTwistNames : kXyzNames;
}

template <std::size_t N>
void message(std::string& o, const Field (&fields)[N], const TickRow& r) {
  o.clear();
  o += '{';
  for (std::size_t f = 0; f < N; ++f) {
    const Field& fd = fields[f];
    const auto at = [&](int k) { return r[static_cast<std::size_t>(fd.column + k)]; };
    if (f) o += ',';
    key(o, fd.name);
    switch (fd.kind) {
      case Kind::kNumber:
      case Kind::kInteger: number(o, at(0)); break;
      case Kind::kBool: o += at(0) > 0.5 ? "true" : "false"; break;
      case Kind::kXyz:
      case Kind::kPose:
      case Kind::kTwist: triple(o, names_of(fd.kind), at(0), at(1), at(2)); break;
      case Kind::kJoints:
        o += '[';
        for (int j = 0; j < 7; ++j) {
          if (j) o += ',';
          number(o, at(j));
        }
        o += ']';
        break;
    }
  }
  o += '}';
}

// ---- JSON Schema text (draft 2020-12: what Foxglove and PlotJuggler read for "jsonschema") ----

std::string schema_property(Kind k, const char* description) {
  std::string s = "{\"description\":";
  quoted(s, description);
  switch (k) {
    case Kind::kNumber: s += ",\"type\":[\"number\",\"null\"]}"; break;
    case Kind::kInteger: s += ",\"type\":\"integer\"}"; break;
    case Kind::kBool: s += ",\"type\":\"boolean\"}"; break;
    case Kind::kXyz:
    case Kind::kPose:
    case Kind::kTwist: {
      s += ",\"type\":\"object\",\"properties\":{";
      const char* const* n = names_of(k);
      for (int i = 0; i < 3; ++i) {
        if (i) s += ',';
        quoted(s, n[i]);
        s += ":{\"type\":[\"number\",\"null\"]}";
      }
      s += "}}";
      break;
    }
    case Kind::kJoints:
      s += ",\"type\":\"array\",\"items\":{\"type\":[\"number\",\"null\"]},\"minItems\":7,\"maxItems\":7}";
      break;
  }
  return s;
}
std::string schema_head(const char* title, const char* description) {
  std::string s = "{\"$schema\":\"https://json-schema.org/draft/2020-12/schema\",\"title\":";
  quoted(s, title);
  s += ",\"description\":";
  quoted(s, description);
  s += ",\"type\":\"object\",\"properties\":{";
  return s;
}
template <std::size_t N>
std::string schema(const char* title, const char* description, const Field (&fields)[N]) {
  std::string s = schema_head(title, description);
  for (std::size_t f = 0; f < N; ++f) {
    if (f) s += ',';
    quoted(s, fields[f].name);
    s += ':';
    s += schema_property(fields[f].kind, fields[f].description);
  }
  return s + "}}";
}
std::string flags_schema(const char* const* names, int n) {
  std::string s = "{\"type\":\"object\",\"properties\":{";
  for (int i = 0; i < n; ++i) {
    if (i) s += ',';
    quoted(s, names[i]);
    s += ":{\"type\":\"boolean\"}";
  }
  return s + "}}";
}

int width(Kind k) { return k == Kind::kJoints ? 7 : (k == Kind::kXyz || k == Kind::kPose || k == Kind::kTwist) ? 3 : 1; }
template <std::size_t N>
void mark(std::vector<bool>& covered, const Field (&fields)[N]) {
  for (const Field& f : fields) {
    for (int k = 0; k < width(f.kind); ++k) covered[static_cast<std::size_t>(f.column + k)] = true;
  }
}

std::uint64_t ns(double t) { return t <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(t * 1e9)); }

}  // namespace

bool write_log_mcap(const RunRecord& runner, const std::string& path, std::string* error) {
  const TickLog& log = *runner.log;
  mcap::Writer w;
  if (!w.open(path, "", std::string("wbl ") + WBL_VERSION, error)) return false;
  const auto channel = [&](const char* topic, const char* schema_name, const std::string& schema_text) {
    const std::uint16_t s = w.add_schema(schema_name, "jsonschema", schema_text);
    return w.add_channel(s, topic, "json");
  };
  const auto ch_ref = channel("/wbl/reference", "wbl.Reference",
                              schema("wbl.Reference", "Algorithm 1 reference at this tick (T-KMP sample)", kReference));
  const auto ch_state = channel("/wbl/state", "wbl.MeasuredState",
                                schema("wbl.MeasuredState", "measured robot and object state", kState));
  const auto ch_cmd = channel("/wbl/command", "wbl.Command",
                              schema("wbl.Command", "controller output sent to the base and the arm", kCommand));
  std::string hqp_schema = schema("wbl.HqpOutcome", "the two-level HQP solve of this tick", kHqp);
  hqp_schema.resize(hqp_schema.size() - 2);  // reopen the properties for the outcome's name
  hqp_schema += ",\"outcome_name\":{\"type\":\"string\",\"enum\":[\"optimal\",\"iteration_limit\",\"invalid_input\",\"?\"]}}}";
  const auto ch_hqp = channel("/wbl/hqp", "wbl.HqpOutcome", hqp_schema);

  std::string kmp_schema = schema_head("wbl.KmpUpdate",
                                       "a goal decision of the skill (Algorithm 1): applied, already encoded, or refused");
  kmp_schema +=
      "\"t\":" + schema_property(Kind::kNumber, "[s] run time of the tick that took the target") +
      ",\"on_tick\":" + schema_property(Kind::kBool, "always true: the skill takes targets in its tick") +
      ",\"status\":" + schema_property(Kind::kInteger, "wbl::Status of the decision (0 = ok)") +
      ",\"status_name\":{\"type\":\"string\"}" +
      ",\"target_sequence\":" + schema_property(Kind::kInteger, "perception's target sequence number") +
      ",\"event\":{\"type\":\"object\",\"description\":\"the goal: a human move of the object, or the place goal B\","
      "\"properties\":{\"move\":" + schema_property(Kind::kInteger, "1-based scenario move; 0 = the start or the place point") +
      ",\"changed\":" + schema_property(Kind::kBool, "false: the reference already encoded the target (no update)") +
      ",\"refusal\":{\"type\":\"string\"}" +
      ",\"kind\":{\"type\":\"string\",\"enum\":[\"pick\",\"reach\",\"place\"]}" +
      ",\"target\":" + schema_property(Kind::kXyz, "[m] target EE position, W") +
      ",\"t_via\":" + schema_property(Kind::kNumber, "[s] when the EE should be there") +
      ",\"velocity\":" + schema_property(Kind::kXyz, "[m/s] requested EE velocity there (pick), W") +
      ",\"base_goal\":" + schema_property(Kind::kPose, "[m, m, rad] M-KMP base pose for the target, W") +
      ",\"base_outside_demos\":" + schema_property(Kind::kBool, "the M-KMP input lies outside the demonstrations") +
      ",\"jump_position\":" + schema_property(Kind::kNumber, "[m] reference position jump across the update") +
      ",\"jump_velocity\":" + schema_property(Kind::kNumber, "[m/s] reference velocity jump across the update") +
      "}}}}";
  const auto ch_kmp = channel("/wbl/kmp/update", "wbl.KmpUpdate", kmp_schema);

  std::string fault_schema = schema_head("wbl.Faults", "controller mode and fault flags; sent when they change");
  fault_schema += "\"t\":" + schema_property(Kind::kNumber, "[s] simulation time") +
                  ",\"mode\":" + schema_property(Kind::kInteger, "0 tracking, 1 safe stop") +
                  ",\"mode_name\":{\"type\":\"string\",\"enum\":[\"tracking\",\"safe_stop\"]}" +
                  ",\"controller_faults\":" + schema_property(Kind::kInteger, "ControllerFaults as bits") +
                  ",\"controller\":" + flags_schema(kControllerFaultNames, kControllerFaultCount) +
                  ",\"shaper_faults\":" + schema_property(Kind::kInteger, "base command shaper flags as bits") +
                  ",\"shaper\":" + flags_schema(kShaperFaultNames, 3) + "}}";
  const auto ch_faults = channel("/wbl/faults", "wbl.Faults", fault_schema);

  // Columns no channel above carries (added to the tick log later): every tick on /wbl/log/other, by column name.
  std::vector<bool> covered(kColumnCount, false);
  mark(covered, kReference);
  mark(covered, kState);
  mark(covered, kCommand);
  mark(covered, kHqp);
  for (int c : {k_goal_update, k_goal_status, k_ctrl_mode, k_ctrl_faults, k_shaper_faults}) {
    covered[static_cast<std::size_t>(c)] = true;  // /wbl/kmp/update and /wbl/faults
  }
  std::vector<int> other;
  for (int c = 0; c < kColumnCount; ++c) {
    if (!covered[static_cast<std::size_t>(c)]) other.push_back(c);
  }
  std::uint16_t ch_other = 0;
  if (!other.empty()) {
    std::string sc = schema_head("wbl.LogOther", "tick-log columns without a typed channel, by log.csv name");
    for (std::size_t k = 0; k < other.size(); ++k) {
      if (k) sc += ',';
      quoted(sc, column_name(other[k]));
      sc += ':' + schema_property(Kind::kNumber, column_description(other[k]));
    }
    ch_other = channel("/wbl/log/other", "wbl.LogOther", sc + "}}");
  }

  const auto& events = runner.events;
  std::size_t next_event = 0;
  std::string m;
  const auto kmp_message = [&](double t, bool on_tick, double status, double sequence, const RunEvent* e) {
    m.clear();  // (not m = "{": GCC 12 reports a false -Wrestrict on that assignment)
    m += '{';
    key(m, "t");
    number(m, t);
    m += ",\"on_tick\":";
    m += on_tick ? "true" : "false";
    m += ",\"status\":";
    number(m, status);
    m += ",\"status_name\":";
    quoted(m, to_string(static_cast<Status>(static_cast<int>(status))));
    m += ",\"target_sequence\":";
    number(m, sequence);
    if (e != nullptr) {
      m += ",\"event\":{\"move\":" + std::to_string(e->move_index + 1) + ",\"changed\":";
      m += e->goal.changed ? "true" : "false";
      m += ",\"refusal\":";
      quoted(m, skill::to_string(e->goal.refusal));
      m += ",\"kind\":";
      quoted(m, e->goal.role == hal::TargetRole::kPlace ? "place" : e->goal.pick ? "pick" : "reach");
      m += ",\"target\":";
      triple(m, kXyzNames, e->goal.target[0], e->goal.target[1], e->goal.target[2]);
      m += ",\"t_via\":";
      number(m, e->t_via);
      m += ",\"velocity\":";
      triple(m, kXyzNames, e->goal.velocity[0], e->goal.velocity[1], e->goal.velocity[2]);
      m += ",\"base_goal\":";
      triple(m, kPoseNames, e->goal.base_pose[0], e->goal.base_pose[1], e->goal.base_pose[2]);
      m += ",\"base_outside_demos\":";
      m += e->goal.outside_demos ? "true" : "false";
      m += ",\"jump_position\":";
      number(m, e->goal.jump_position);
      m += ",\"jump_velocity\":";
      number(m, e->goal.jump_velocity);
      m += '}';
    }
    m += '}';
    w.write(ch_kmp, ns(t), m);
  };

  double last_mode = -1, last_faults = -1, last_shaper = -1;
  for (std::size_t i = 0; i < log.size(); ++i) {
    const TickRow& r = log[i];
    const std::uint64_t time = ns(r[k_t]);
    message(m, kReference, r);
    w.write(ch_ref, time, m);
    message(m, kState, r);
    w.write(ch_state, time, m);
    message(m, kCommand, r);
    w.write(ch_cmd, time, m);
    message(m, kHqp, r);
    m.pop_back();
    m += ",\"outcome_name\":";
    const int outcome = static_cast<int>(r[k_hqp_outcome]);
    quoted(m, outcome >= 0 && outcome < 3 ? kHqpOutcomeNames[outcome] : "?");
    m += '}';
    w.write(ch_hqp, time, m);
    if (ch_other != 0) {
      m.clear();
      m += '{';
      for (std::size_t k = 0; k < other.size(); ++k) {
        if (k) m += ',';
        key(m, column_name(other[k]));
        number(m, r[static_cast<std::size_t>(other[k])]);
      }
      m += '}';
      w.write(ch_other, time, m);
    }
    // Every goal decision of the skill at its tick: applied updates, targets the reference already encoded, refusals.
    while (next_event < events.size() && events[next_event].t <= r[k_t] + 5e-4) {
      const RunEvent& e = events[next_event++];
      kmp_message(e.t, true, double(static_cast<int>(e.goal.status)), double(e.goal.sequence), &e);
    }
    if (r[k_ctrl_mode] != last_mode || r[k_ctrl_faults] != last_faults || r[k_shaper_faults] != last_shaper) {
      last_mode = r[k_ctrl_mode];
      last_faults = r[k_ctrl_faults];
      last_shaper = r[k_shaper_faults];
      const auto cf = static_cast<std::uint32_t>(last_faults), sf = static_cast<std::uint32_t>(last_shaper);
      m.clear();  // (not m = "{": GCC 12 reports a false -Wrestrict on that assignment)
      m += '{';
      key(m, "t");
      number(m, r[k_t]);
      m += ",\"mode\":";
      number(m, last_mode);
      m += ",\"mode_name\":";
      quoted(m, last_mode > 0.5 ? "safe_stop" : "tracking");
      m += ",\"controller_faults\":";
      number(m, last_faults);
      m += ",\"controller\":{";
      for (int b = 0; b < kControllerFaultCount; ++b) {
        if (b) m += ',';
        key(m, kControllerFaultNames[b]);
        m += (cf >> b) & 1u ? "true" : "false";
      }
      m += "},\"shaper_faults\":";
      number(m, last_shaper);
      m += ",\"shaper\":{";
      for (int b = 0; b < 3; ++b) {
        if (b) m += ',';
        key(m, kShaperFaultNames[b]);
        m += (sf >> b) & 1u ? "true" : "false";
      }
      m += "}}";
      w.write(ch_faults, time, m);
    }
  }
  return w.close(error);
}

}  // namespace wbl::sim::run
