#include "wbl/sim/scenario.hpp"
#include "wbl/sim/simulator.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>
#include <sstream>

namespace wbl::sim {
namespace {

constexpr std::size_t kMaxScenarioBytes = 1u << 20;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split_ws(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream is(s);
  std::string w;
  while (is >> w) out.push_back(w);
  return out;
}

bool to_double(const std::string& w, double& v) {
  if (w.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(w.c_str(), &end);
  return errno == 0 && end == w.c_str() + w.size() && std::isfinite(v);
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

struct Ctx {
  const std::string& file;
  int line = 0;
  std::string err;
  bool fail(const std::string& field, const std::string& what) {
    if (err.empty()) err = file + ":" + std::to_string(line) + ": " + field + ": " + what;
    return false;
  }
};

bool parse_numbers(Ctx& c, const std::string& field, const std::vector<std::string>& w, std::size_t at, int n,
                   double* out) {
  if (w.size() < at + std::size_t(n)) return c.fail(field, "expected " + std::to_string(n) + " numbers");
  for (int i = 0; i < n; ++i) {
    if (!to_double(w[at + std::size_t(i)], out[i])) {
      return c.fail(field, "'" + w[at + std::size_t(i)] + "' is not a finite number");
    }
  }
  return true;
}

bool in_range(Ctx& c, const std::string& field, double v, double lo, double hi, const char* unit) {
  if (v >= lo && v <= hi) return true;
  return c.fail(field, num(v) + " " + unit + " is outside [" + num(lo) + ", " + num(hi) + "] " + unit);
}

/// Positions anywhere in a +-20 m world (Box2D is float32: keep the scene near the origin).
bool position_ok(Ctx& c, const std::string& field, const Vec3& p) {
  return in_range(c, field + " x", p[0], -20.0, 20.0, "m") && in_range(c, field + " y", p[1], -20.0, 20.0, "m") &&
         in_range(c, field + " z", p[2], 0.0, 3.0, "m");
}

bool parse_move(Ctx& c, const std::vector<std::string>& w, ScenarioMove& m) {
  // <t> <x> <y> <z> [via <t_via>] [reach|pick]
  double v[4];
  if (!parse_numbers(c, "move", w, 0, 4, v)) return false;
  m.t = v[0];
  m.position = Vec3(v[1], v[2], v[3]);
  std::size_t i = 4;
  if (i < w.size() && w[i] == "via") {
    if (i + 1 >= w.size() || !to_double(w[i + 1], m.t_via)) return c.fail("move", "'via' needs a time in s");
    if (!(m.t_via > m.t)) return c.fail("move", "via time " + num(m.t_via) + " s must be later than the move time");
    i += 2;
  }
  if (i < w.size()) {
    if (w[i] == "reach") {
      m.intent = hal::TargetIntent::kReach;
    } else if (w[i] == "pick") {
      m.intent = hal::TargetIntent::kPick;
    } else {
      return c.fail("move", "expected 'via <t>', 'reach' or 'pick', got '" + w[i] + "'");
    }
    ++i;
  }
  if (i < w.size()) return c.fail("move", "trailing '" + w[i] + "'");
  if (!in_range(c, "move time", m.t, 0.0, 600.0, "s") || !position_ok(c, "move", m.position)) return false;
  m.line = c.line;
  return true;
}

bool parse_box(Ctx& c, const std::string& key, const std::vector<std::string>& w, Scenario& s) {
  double v[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  if (!parse_numbers(c, key, w, 0, 5, v)) return false;
  if (w.size() != 5) return c.fail(key, "expected <x_min> <x_max> <y_min> <y_max> <top> (5 numbers)");
  if (s.obstacles.count >= kObstacleCapacity) {
    return c.fail(key, "more than " + std::to_string(kObstacleCapacity) + " obstacles (this build's capacity)");
  }
  const world::Obstacle b{v[0], v[1], v[2], v[3], v[4],
                          key == "wall" ? world::ObstacleKind::kWall : world::ObstacleKind::kTable};
  world::ObstacleMap one{};
  one.count = 1;
  one.boxes[0] = b;
  if (world::validate(one) != Status::kOk) {
    return c.fail(key, "needs x_min < x_max, y_min < y_max, 0 < top <= 100 m and |coordinates| <= 1000 m");
  }
  if (!(b.x_max - b.x_min > SimConfig::kMinObstacleSide && b.y_max - b.y_min > SimConfig::kMinObstacleSide)) {
    return c.fail(key, "a side of " + num(std::min(b.x_max - b.x_min, b.y_max - b.y_min)) +
                           " m: the simulator needs every side thicker than " + num(SimConfig::kMinObstacleSide) +
                           " m (Box2D's polygon skin)");
  }
  s.obstacles.boxes[static_cast<std::size_t>(s.obstacles.count++)] = b;
  s.obstacle_lines.push_back(c.line);
  s.obstacles_given = true;
  return true;
}

bool skill_key(const std::string& key) {
  bool found = false;
  struct Finder {
    const std::string& key;
    bool& found;
    void operator()(const skill::FieldSpec& f, const bool&) { found = found || key == f.key; }
    void operator()(const skill::FieldSpec& f, const double&) { found = found || key == f.key; }
    void operator()(const skill::FieldSpec& f, const ArmVec&) { found = found || key == f.key; }
    void obstacles(const world::ObstacleMap&) {}
  } finder{key, found};
  const skill::SkillConfig c{};
  skill::visit_skill_fields(c, finder);
  return found;
}

std::string resolve(const std::string& file, const std::string& val) {
  std::filesystem::path p(val);
  if (p.is_relative()) p = std::filesystem::path(file).parent_path() / p;
  return p.lexically_normal().string();
}

/// LF, CRLF and CR line ends; a UTF-8 byte-order mark is dropped.
std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  std::string cur;
  for (; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch == '\n' || ch == '\r') {
      lines.push_back(cur);
      cur.clear();
      if (ch == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else {
      cur.push_back(ch);
    }
  }
  if (!cur.empty()) lines.push_back(cur);
  return lines;
}

bool valid_name(const std::string& n) {
  if (n.empty() || n.size() > 64 || n == "." || n == "..") return false;
  return std::all_of(n.begin(), n.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
           ch == '-' || ch == '.';
  });
}

}  // namespace

ScenarioResult parse_scenario(const std::string& text, const std::string& file) {
  ScenarioResult r;
  Scenario& s = r.scenario;
  s.file = file;
  Ctx c{file, 0, {}};
  std::set<std::string> seen;
  for (const std::string& raw : split_lines(text)) {
    ++c.line;
    if (raw.find('\0') != std::string::npos) {
      c.fail("(line)", "contains a NUL byte (not a text file?)");
      break;
    }
    const auto hash = raw.find('#');
    const std::string line = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
    if (line.empty()) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) {
      c.fail(line.substr(0, std::min<std::size_t>(40, line.find_first_of(" \t"))), "expected 'key = value'");
      break;
    }
    const std::string key = trim(line.substr(0, eq));
    const std::string val = trim(line.substr(eq + 1));
    const auto w = split_ws(val);
    if (key.empty()) {
      c.fail("(empty key)", "expected 'key = value'");
      break;
    }
    if (val.empty()) {
      c.fail(key, "missing value");
      break;
    }
    const bool repeatable = key == "move" || key == "table" || key == "wall";
    if (!repeatable && !seen.insert(key).second) {
      c.fail(key, "given twice (each key at most once; only move, table and wall repeat)");
      break;
    }
    bool good = true;
    double v3[3];
    if (key == "name") {
      good = valid_name(val) || c.fail(key, "must be one word of letters, digits, '_', '-', '.' (it names the "
                                            "output folder), at most 64 characters");
      s.name = val;
    } else if (key == "description") {
      s.description = val;
    } else if (key == "duration") {
      good = (w.size() == 1 && to_double(w[0], s.duration)) || c.fail(key, "'" + val + "' is not a number");
      if (good && !(s.duration > 0.0 && s.duration <= 600.0)) good = c.fail(key, num(s.duration) + " s is not in (0, 600] s");
    } else if (key == "model") {
      s.model = resolve(file, val);
    } else if (key == "skill") {
      s.skill = resolve(file, val);
    } else if (key == "object_start" || key == "base_start") {
      good = parse_numbers(c, key, w, 0, 3, v3) && (w.size() == 3 || c.fail(key, "expected exactly 3 numbers"));
      (key == "object_start" ? s.object_start_line : s.base_start_line) = c.line;
      if (good && key == "object_start") {
        s.object_start = Vec3(v3[0], v3[1], v3[2]);
        good = position_ok(c, key, s.object_start);
      }
      if (good && key == "base_start") {
        s.base_start = BaseVec(v3[0], v3[1], v3[2]);
        good = in_range(c, "base_start x", v3[0], -20.0, 20.0, "m") && in_range(c, "base_start y", v3[1], -20.0, 20.0, "m") &&
               in_range(c, "base_start yaw", v3[2], -2.0 * 3.14159265358979, 2.0 * 3.14159265358979, "rad");
      }
    } else if (key == "arm_lag") {
      good = (w.size() == 1 && to_double(w[0], s.arm_lag)) || c.fail(key, "'" + val + "' is not a number");
      good = good && in_range(c, key, s.arm_lag, 0.0, 1.0, "s");
    } else if (key == "arm") {
      good = val == "kinematic" || val == "dynamic" || c.fail(key, "expected kinematic|dynamic, got '" + val + "'");
      s.dynamic_arm = val == "dynamic";
    } else if (key == "payload") {
      good = (w.size() == 1 && to_double(w[0], s.payload)) || c.fail(key, "'" + val + "' is not a number");
      good = good && in_range(c, key, s.payload, 0.0, 3.0, "kg");
    } else if (key == "place") {
      good = parse_numbers(c, key, w, 0, 3, v3);
      if (good && w.size() > 3) {
        good = (w.size() == 5 && w[3] == "via" && to_double(w[4], s.place_via) && s.place_via > 0.0) ||
               c.fail(key, "expected '<x> <y> <z> [via <t>]' with t > 0 s");
      }
      s.place = Vec3(v3[0], v3[1], v3[2]);
      s.has_place = good;
      s.place_line = c.line;
      good = good && position_ok(c, key, s.place);
    } else if (key == "move") {
      ScenarioMove m;
      good = parse_move(c, w, m);
      if (good && !s.moves.empty() && !(m.t > s.moves.back().t)) {
        good = c.fail(key, "time " + num(m.t) + " s is not after the previous move's (" + num(s.moves.back().t) +
                               " s): moves must be in strictly increasing time order");
      }
      if (good) s.moves.push_back(m);
    } else if (key == "table" || key == "wall") {
      good = parse_box(c, key, w, s);
    } else if (skill_key(key)) {
      s.overrides.push_back(SkillOverride{key, val, c.line});
    } else {
      good = c.fail(key, "unknown field (scenario keys: name, description, duration, model, skill, object_start, "
                         "base_start, arm_lag, arm, payload, table, wall, place, move; or a skill key: `wbl skill "
                         "keys`)");
    }
    if (!good) break;
  }
  if (c.err.empty()) {
    if (s.name.empty()) {
      c.err = file + ": name: missing (required)";
    } else if (!(s.duration > 0.0)) {
      c.err = file + ": duration: missing (required)";
    } else {
      auto late = [&](int line, const std::string& field, double t) {
        if (c.err.empty() && t >= s.duration) {
          c.err = file + ":" + std::to_string(line) + ": " + field + ": " + num(t) +
                  " s is not before the end of the run (duration " + num(s.duration) + " s)";
        }
      };
      if (s.has_place && s.place_via > 0.0) late(s.place_line, "place via", s.place_via);
      for (const auto& m : s.moves) {
        late(m.line, "move time", m.t);
        if (m.t_via > 0.0) late(m.line, "move via", m.t_via);
      }
    }
  }
  r.ok = c.err.empty();
  r.error = c.err;
  return r;
}

ScenarioResult load_scenario(const std::string& path) {
  ScenarioResult r;
  struct stat st{};
  if (::stat(path.c_str(), &st) != 0) {
    r.error = path + ": cannot open the scenario file (" + std::string(std::strerror(errno)) + ")";
    return r;
  }
  if (!S_ISREG(st.st_mode)) {
    r.error = path + ": not a regular file (a scenario is a text file)";
    return r;
  }
  if (static_cast<std::size_t>(st.st_size) > kMaxScenarioBytes) {
    r.error = path + ": " + std::to_string(st.st_size) + " bytes: larger than the 1 MiB a scenario may have";
    return r;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    r.error = path + ": cannot open the scenario file (" + std::string(std::strerror(errno)) + ")";
    return r;
  }
  std::string text(kMaxScenarioBytes + 1, '\0');
  const std::size_t n = std::fread(text.data(), 1, text.size(), f);
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) {
    r.error = path + ": read error";
    return r;
  }
  if (n > kMaxScenarioBytes) {
    r.error = path + ": larger than the 1 MiB a scenario may have";
    return r;
  }
  text.resize(n);
  return parse_scenario(text, path);
}

bool apply_overrides(const Scenario& s, skill::SkillConfig& config, std::string* error) {
  skill::SkillConfig c = config;
  for (const SkillOverride& o : s.overrides) {
    std::string problem;
    bool matched = false;
    struct Setter {
      const SkillOverride& o;
      std::string& problem;
      bool& matched;
      void operator()(const skill::FieldSpec& f, bool& v) {
        if (o.key != f.key) return;
        matched = true;
        if (o.value == "on" || o.value == "true" || o.value == "1") {
          v = true;
        } else if (o.value == "off" || o.value == "false" || o.value == "0") {
          v = false;
        } else {
          problem = "expected on|off, got '" + o.value + "'";
        }
      }
      void operator()(const skill::FieldSpec& f, double& v) {
        if (o.key != f.key) return;
        matched = true;
        double x = 0.0;
        if (!to_double(o.value, x)) {
          problem = "'" + o.value + "' is not a finite number";
        } else if (x < f.min || x > f.max) {
          problem = num(x) + " " + f.unit + " is outside [" + num(f.min) + ", " + num(f.max) + "] " + f.unit;
        } else {
          v = x;
        }
      }
      void operator()(const skill::FieldSpec& f, ArmVec& v) {
        if (o.key != f.key) return;
        matched = true;
        const auto w = split_ws(o.value);
        if (w.size() != 1 && w.size() != std::size_t(kArmDof)) {
          problem = "expected 1 or " + std::to_string(kArmDof) + " numbers, got " + std::to_string(w.size());
          return;
        }
        ArmVec x;
        for (int j = 0; j < kArmDof; ++j) {
          const std::string& word = w[w.size() == 1 ? 0 : std::size_t(j)];
          if (!to_double(word, x[j])) {
            problem = "'" + word + "' is not a finite number";
            return;
          }
          if (x[j] < f.min || x[j] > f.max) {
            problem = num(x[j]) + " " + f.unit + " is outside [" + num(f.min) + ", " + num(f.max) + "] " + f.unit;
            return;
          }
        }
        v = x;
      }
      void obstacles(world::ObstacleMap&) {}
    } setter{o, problem, matched};
    skill::visit_skill_fields(c, setter);
    if (!matched) problem = "not a skill key";
    if (!problem.empty()) {
      if (error) *error = s.file + ":" + std::to_string(o.line) + ": " + o.key + ": " + problem;
      return false;
    }
  }
  if (s.obstacles_given) c.obstacles = s.obstacles;
  skill::SkillError se;
  if (skill::validate(c, &se) != Status::kOk) {
    if (error) {
      *error = s.file + ": skill configuration after the overrides: " + se.field + ": " + to_string(se.problem) +
               " (" + num(se.found) + ", allowed [" + num(se.min) + ", " + num(se.max) + "])";
    }
    return false;
  }
  config = c;
  return true;
}

/// Separating-axis overlap of the footprint rectangle at `pose` with an axis-aligned box (true = they overlap).
bool footprint_overlaps(const BaseVec& pose, const world::Footprint& fp, const world::Obstacle& b) {
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  const double hx = 0.5 * fp.length, hy = 0.5 * fp.width;
  // Box axes (x, y): the footprint's extent along them.
  const double ex = std::abs(c) * hx + std::abs(s) * hy, ey = std::abs(s) * hx + std::abs(c) * hy;
  if (pose[0] + ex <= b.x_min || pose[0] - ex >= b.x_max || pose[1] + ey <= b.y_min || pose[1] - ey >= b.y_max) {
    return false;
  }
  // Footprint axes: the box's extent along them.
  const double bx = 0.5 * (b.x_min + b.x_max) - pose[0], by = 0.5 * (b.y_min + b.y_max) - pose[1];
  const double bhx = 0.5 * (b.x_max - b.x_min), bhy = 0.5 * (b.y_max - b.y_min);
  const double along_u = c * bx + s * by, along_v = -s * bx + c * by;
  const double ru = std::abs(c) * bhx + std::abs(s) * bhy, rv = std::abs(s) * bhx + std::abs(c) * bhy;
  return std::abs(along_u) < hx + ru && std::abs(along_v) < hy + rv;
}

namespace {

bool inside_box(const Vec3& p, const world::Obstacle& b) {
  return p[0] > b.x_min && p[0] < b.x_max && p[1] > b.y_min && p[1] < b.y_max && p[2] < b.top_z;
}

}  // namespace

bool check_world(const Scenario& s, const skill::SkillConfig& config, std::string* error) {
  auto fail = [&](int line, const std::string& field, const std::string& what) {
    if (error) *error = s.file + ":" + (line > 0 ? std::to_string(line) + ":" : "") + " " + field + ": " + what;
    return false;
  };
  const world::ObstacleMap& m = config.obstacles;
  for (int i = 0; i < m.count; ++i) {
    const world::Obstacle& b = m.boxes[static_cast<std::size_t>(i)];
    const std::string which = (b.kind == world::ObstacleKind::kWall ? "wall " : "table ") + std::to_string(i);
    if (footprint_overlaps(s.base_start, config.footprint, b)) {
      return fail(s.base_start_line, "base_start", "the base footprint at (" + num(s.base_start[0]) + ", " + num(s.base_start[1]) +
                                       ") overlaps " + which);
    }
    if (inside_box(s.object_start, b)) return fail(s.object_start_line, "object_start", "inside " + which + " (below its top)");
    if (s.has_place && inside_box(s.place, b)) return fail(s.place_line, "place", "inside " + which + " (below its top)");
    for (const auto& mv : s.moves) {
      if (inside_box(mv.position, b)) return fail(mv.line, "move", "target inside " + which + " (below its top)");
    }
  }
  return true;
}

std::vector<std::string> describe_differences(const skill::SkillConfig& config, const skill::SkillConfig& reference) {
  struct Lister {
    std::vector<std::pair<std::string, std::string>>& v;
    void operator()(const skill::FieldSpec& f, const bool& x) { v.emplace_back(f.key, x ? "on" : "off"); }
    void operator()(const skill::FieldSpec& f, const double& x) { v.emplace_back(f.key, num(x)); }
    void operator()(const skill::FieldSpec& f, const ArmVec& x) {
      std::string s;
      for (int j = 0; j < kArmDof; ++j) {
        if (j > 0) s += ' ';
        s += num(x[j]);
      }
      v.emplace_back(f.key, s);
    }
    void obstacles(const world::ObstacleMap&) {}
  };
  std::vector<std::pair<std::string, std::string>> a, b;
  Lister la{a}, lb{b};
  skill::visit_skill_fields(config, la);
  skill::visit_skill_fields(reference, lb);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].second != b[i].second) out.push_back(a[i].first + " = " + a[i].second);
  }
  bool same_map = config.obstacles.count == reference.obstacles.count;
  for (int i = 0; same_map && i < config.obstacles.count; ++i) {
    const auto& x = config.obstacles.boxes[static_cast<std::size_t>(i)];
    const auto& y = reference.obstacles.boxes[static_cast<std::size_t>(i)];
    same_map = x.x_min == y.x_min && x.x_max == y.x_max && x.y_min == y.y_min && x.y_max == y.y_max &&
               x.top_z == y.top_z && x.kind == y.kind;
  }
  if (!same_map) out.push_back("obstacles = " + std::to_string(config.obstacles.count) + " boxes (scenario)");
  return out;
}

}  // namespace wbl::sim
