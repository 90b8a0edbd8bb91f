// `wbl skill keys | show FILE | write OUT [--from FILE] [key=value ...]`: the skill configuration file (.wbls) that
// the firmware loads beside the model (firmware/include/wbl/skill/skill_file.hpp, tools/learning/SKILL_FORMAT.md).
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "wbl/sim/run/model_files.hpp"
#include "wbl/sim/scenario.hpp"
#include "wbl/skill/skill_file.hpp"

namespace wbl::cli {
namespace {

void skill_usage(std::FILE* f) {
  std::fprintf(f,
               "usage: wbl skill keys\n"
               "       wbl skill show FILE\n"
               "       wbl skill write OUT [--from FILE] [key=value ...] [table=x0 x1 y0 y1 top ...] "
               "[wall=x0 x1 y0 y1 top ...]\n\n"
               "  keys           every key of the skill configuration: unit, range, default, what it does\n"
               "  show FILE      the configuration a skill file holds, as key = value lines\n"
               "  write OUT      writes a skill file: the built-in defaults (or --from FILE) with the given keys\n"
               "                 changed; table/wall lines replace the obstacle map (all of them, in order)\n\n"
               "The firmware loads <model>.wbls beside the model file <model>.wblm; scenarios may override keys.\n%s",
               kExitStatusHelp);
}

/// key = value lines of every field, then the obstacles.
std::string describe(const skill::SkillConfig& c) {
  struct Printer {
    std::string out;
    void operator()(const skill::FieldSpec& f, const bool& v) { line(f, v ? "on" : "off"); }
    void operator()(const skill::FieldSpec& f, const double& v) { line(f, num(v)); }
    void operator()(const skill::FieldSpec& f, const ArmVec& v) {
      std::string s;
      for (int j = 0; j < kArmDof; ++j) {
        if (j > 0) s += ' ';
        s += num(v[j]);
      }
      line(f, s);
    }
    void obstacles(const world::ObstacleMap& m) {
      for (int i = 0; i < m.count; ++i) {
        const world::Obstacle& b = m.boxes[static_cast<std::size_t>(i)];
        out += std::string(b.kind == world::ObstacleKind::kWall ? "wall" : "table") + " = " + num(b.x_min) + " " +
               num(b.x_max) + " " + num(b.y_min) + " " + num(b.y_max) + " " + num(b.top_z) + "\n";
      }
    }
    void line(const skill::FieldSpec& f, const std::string& v) {
      out += std::string(f.key) + " = " + v + "    # [" + f.unit + "] " + f.help + "\n";
    }
    static std::string num(double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.9g", v);
      return b;
    }
  } p;
  skill::visit_skill_fields(c, p);
  return p.out;
}

int keys() {
  struct Lister {
    void operator()(const skill::FieldSpec& f, const bool&) { row(f, "on|off", ""); }
    void operator()(const skill::FieldSpec& f, const double&) { row(f, f.unit, range(f)); }
    void operator()(const skill::FieldSpec& f, const ArmVec&) { row(f, f.unit, range(f) + " per joint (1 or 7 values)"); }
    void obstacles(const world::ObstacleMap&) {
      std::printf("  %-20s %-10s %s\n", "table / wall", "m", "x_min x_max y_min y_max top: the obstacle map (up to 16)");
    }
    static std::string range(const skill::FieldSpec& f) {
      char b[64];
      std::snprintf(b, sizeof b, "[%g, %g]", f.min, f.max);
      return b;
    }
    void row(const skill::FieldSpec& f, const char* unit, const std::string& range) {
      std::printf("  %-20s %-10s %-28s %s\n", f.key, unit, range.c_str(), f.help);
    }
  } l;
  std::printf("  %-20s %-10s %-28s %s\n", "key", "unit", "range", "what it does");
  const skill::SkillConfig defaults{};
  skill::visit_skill_fields(defaults, l);
  std::printf("\ndefaults (the built-in configuration):\n%s", describe(skill::SkillConfig{}).c_str());
  return kExitPass;
}

int show(const std::string& path) {
  skill::SkillConfig c;
  std::string err;
  if (!sim::run::load_skill(path, c, &err)) {
    std::fprintf(stderr, "wbl skill: %s\n", err.c_str());
    return kExitUsage;
  }
  std::printf("# %s\n%s", path.c_str(), describe(c).c_str());
  return kExitPass;
}

int write(int argc, char** argv, int first) {
  std::string out, from;
  std::string text = "name = skill\nduration = 1\n";  // the overrides go through the scenario parser's checks
  for (int i = first; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--from" && i + 1 < argc) {
      from = argv[++i];
    } else if (out.empty() && a.find('=') == std::string::npos) {
      out = a;
    } else if (a.find('=') != std::string::npos) {
      text += a + "\n";
    } else {
      std::fprintf(stderr, "wbl skill write: unexpected '%s'\n", a.c_str());
      return kExitUsage;
    }
  }
  if (out.empty()) {
    skill_usage(stderr);
    return kExitUsage;
  }
  skill::SkillConfig c;
  std::string err;
  if (!from.empty() && !sim::run::load_skill(from, c, &err)) {
    std::fprintf(stderr, "wbl skill: %s\n", err.c_str());
    return kExitUsage;
  }
  const sim::ScenarioResult sr = sim::parse_scenario(text, "command line");
  if (!sr.ok) {
    std::fprintf(stderr, "wbl skill write: %s\n", sr.error.c_str());
    return kExitUsage;
  }
  if (!sim::apply_overrides(sr.scenario, c, &err)) {
    std::fprintf(stderr, "wbl skill write: %s\n", err.c_str());
    return kExitUsage;
  }
  std::vector<std::uint8_t> bytes(skill::skill_file_size());
  std::size_t n = 0;
  skill::SkillError se;
  if (skill::encode_skill(c, bytes.data(), bytes.size(), &n, &se) != Status::kOk) {
    std::fprintf(stderr, "wbl skill write: %s: %s\n", se.field, skill::to_string(se.problem));
    return kExitUsage;
  }
  std::ofstream f(out, std::ios::binary);
  f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(n));
  f.close();
  if (!f) {
    std::fprintf(stderr, "wbl skill write: %s: write failed\n", out.c_str());
    return kExitUsage;
  }
  std::printf("wrote %s (%zu bytes, format version %u)\n", out.c_str(), n, unsigned(skill::kSkillFormatVersion));
  return kExitPass;
}

}  // namespace

int cmd_skill(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    skill_usage(argc < 2 ? stderr : stdout);
    return argc < 2 ? kExitUsage : kExitPass;
  }
  const std::string verb = argv[1];
  if (verb == "keys" && argc == 2) return keys();
  if (verb == "show" && argc == 3) return show(argv[2]);
  if (verb == "write") return write(argc, argv, 2);
  skill_usage(stderr);
  return kExitUsage;
}

}  // namespace wbl::cli
