// `wbl scenarios`: lists the shipped scenario files with their description.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "commands.hpp"
#include "wbl/sim/scenario.hpp"

#ifndef WBL_SOURCE_DIR
#define WBL_SOURCE_DIR "."
#endif

namespace wbl::cli {

std::string scenarios_dir() {
  namespace fs = std::filesystem;
  for (const char* base : {".", WBL_SOURCE_DIR}) {
    const fs::path p = fs::path(base) / "host/data/scenarios";
    std::error_code ec;
    if (fs::is_directory(p, ec)) return p.lexically_normal().string();
  }
  return (fs::path(WBL_SOURCE_DIR) / "host/data/scenarios").string();
}

std::string resolve_scenario(const std::string& arg) {
  namespace fs = std::filesystem;
  std::error_code ec;  // a name too long or unreadable is not an exception: load_scenario reports it
  if (fs::exists(arg, ec)) return arg;
  const fs::path p = fs::path(scenarios_dir()) / (arg + ".scn");
  if (fs::exists(p, ec)) return p.string();
  return arg;  // load_scenario reports "cannot open"
}

int cmd_scenarios(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
      std::printf("usage: wbl scenarios\n  lists the scenario files shipped in host/data/scenarios/ (run one with "
                  "`wbl run <name>`)\n\nexit status: 0 = every file is valid, 1 = a file is invalid (listed), "
                  "2 = usage error\n");
      return kExitPass;
    }
    std::fprintf(stderr, "wbl scenarios: unknown argument '%s' (it takes none; wbl help scenarios)\n", argv[i]);
    return kExitUsage;
  }
  namespace fs = std::filesystem;
  const std::string dir = scenarios_dir();
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".scn") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  std::printf("scenarios in %s:\n", dir.c_str());
  int bad = 0;
  for (const auto& f : files) {
    const auto r = sim::load_scenario(f.string());
    if (r.ok) {
      std::printf("  %-26s %5.1f s  %zu moves  %s\n", r.scenario.name.c_str(), r.scenario.duration,
                  r.scenario.moves.size(), r.scenario.description.c_str());
    } else {
      std::printf("  %-26s INVALID: %s\n", f.stem().string().c_str(), r.error.c_str());
      ++bad;
    }
  }
  return bad == 0 ? kExitPass : kExitChecksFailed;
}

}  // namespace wbl::cli
