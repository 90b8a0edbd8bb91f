// wbl_tick_budget: per-tick instruction counts with callgrind, on selected ticks of a whole scenario.
//
//   wbl_tick_budget select  SOURCE --out SEL [--top K]      native: run everything, pick the candidate worst ticks
//   wbl_tick_budget measure SOURCE --ticks SEL              under valgrind --tool=callgrind --instr-atstart=no:
//                                                           one callgrind dump per selected tick
//   wbl_tick_budget report  --pairs scenario|synthetic [--normal-budget N] [--update-budget N] [--json F] DUMPS...
//   SOURCE = --scenario FILE [--model FILE] | --synthetic [--async] [--ticks-total N]
//
// Why two passes: callgrind cannot hand a running program its instruction count, and one dump per tick for 31k
// ticks is far too heavy. The native pass ranks ticks by deterministic proxies (HQP iterations, reactive update)
// plus the measured native time (a noisy proxy that still catches surprises); the callgrind pass re-runs the same
// deterministic closed loop with instrumentation off except for the selected ticks. The report counts exactly the
// calls that make the control tick — caller -> callee edges (callgrind_profile.hpp) — so physics, logging and
// diagnostics done in the same window are excluded.
#include <valgrind/callgrind.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "callgrind_profile.hpp"
#include "tick_source.hpp"

namespace {

using namespace wbl::rt::budget;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

struct Args {
  std::string mode, scenario, model, out, ticks_file, pairs = "scenario", json;
  bool synthetic = false;
  bool async = false;
  int top = 8;
  long ticks_total = 20000;
  std::uint64_t normal_budget = 100'000, update_budget = 2'000'000;
  std::vector<std::string> dumps;
};

int usage() {
  std::fprintf(stderr,
               "usage: wbl_tick_budget select  (--scenario FILE [--model FILE] | --synthetic [--async]) --out SEL [--top K]\n"
               "       wbl_tick_budget measure (--scenario FILE [--model FILE] | --synthetic) --ticks SEL\n"
               "       wbl_tick_budget report --pairs scenario|synthetic [--normal-budget N] [--update-budget N]\n"
               "                              [--json FILE] DUMP...\n");
  return 2;
}

bool parse_args(int argc, char** argv, Args& a) {
  if (argc < 2) return false;
  a.mode = argv[1];
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    auto next = [&](std::string& v) {
      if (i + 1 >= argc) return false;
      v = argv[++i];
      return true;
    };
    std::string v;
    if (s == "--scenario") { if (!next(a.scenario)) return false; }
    else if (s == "--model") { if (!next(a.model)) return false; }
    else if (s == "--out") { if (!next(a.out)) return false; }
    else if (s == "--ticks") { if (!next(a.ticks_file)) return false; }
    else if (s == "--pairs") { if (!next(a.pairs)) return false; }
    else if (s == "--json") { if (!next(a.json)) return false; }
    else if (s == "--synthetic") { a.synthetic = true; }
    else if (s == "--async") { a.async = true; }
    else if (s == "--top") { if (!next(v)) return false; a.top = std::atoi(v.c_str()); }
    else if (s == "--ticks-total") { if (!next(v)) return false; a.ticks_total = std::atol(v.c_str()); }
    else if (s == "--normal-budget") { if (!next(v)) return false; a.normal_budget = std::strtoull(v.c_str(), nullptr, 10); }
    else if (s == "--update-budget") { if (!next(v)) return false; a.update_budget = std::strtoull(v.c_str(), nullptr, 10); }
    else if (!s.empty() && s[0] != '-') { a.dumps.push_back(s); }
    else { std::fprintf(stderr, "wbl_tick_budget: unknown option %s\n", s.c_str()); return false; }
  }
  return true;
}

std::unique_ptr<TickSource> open_source(const Args& a) {
  std::string error;
  std::unique_ptr<TickSource> src =
      a.synthetic ? make_synthetic_source(a.ticks_total, a.async, &error) : make_scenario_source(a.scenario, a.model, &error);
  if (!src) std::fprintf(stderr, "wbl_tick_budget: %s\n", error.c_str());
  return src;
}

struct TickFacts {
  std::size_t index;
  bool update;
  int hqp;
  std::int64_t ns;
};

int cmd_select(const Args& a) {
  auto src = open_source(a);
  if (!src) return 1;
  std::vector<TickFacts> facts;
  facts.reserve(src->tick_count());
  while (!src->done()) {
    const std::size_t k = src->index();
    const std::int64_t t0 = now_ns();
    src->control_tick();
    const std::int64_t t1 = now_ns();
    facts.push_back({k, src->last_was_update(), src->last_hqp_iterations(), t1 - t0});
    src->after_tick();
  }
  std::set<std::size_t> chosen;
  std::vector<std::string> reasons(facts.size());
  auto pick = [&](std::size_t i, const char* why) {
    if (chosen.insert(i).second) reasons[i] = why;
  };
  int max_hqp = 0, updates = 0;
  for (std::size_t i = 0; i < facts.size(); ++i) {
    max_hqp = std::max(max_hqp, facts[i].hqp);
    if (facts[i].update) {
      ++updates;
      pick(i, "update");
      if (i + 1 < facts.size()) pick(i + 1, "after-update");
    }
  }
  for (std::size_t i = 0; i < std::min<std::size_t>(2, facts.size()); ++i) pick(i, "first");
  std::vector<std::size_t> order(facts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    return facts[x].hqp != facts[y].hqp ? facts[x].hqp > facts[y].hqp : facts[x].ns > facts[y].ns;
  });
  int n = 0;
  for (std::size_t i : order) {
    if (facts[i].update) continue;
    pick(i, "max-hqp-iterations");
    if (++n >= a.top) break;
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return facts[x].ns > facts[y].ns; });
  n = 0;
  for (std::size_t i : order) {
    if (facts[i].update) continue;
    pick(i, "max-native-time");
    if (++n >= a.top) break;
  }
  std::ofstream out(a.out);
  out << "# tick reason hqp_iterations native_ns  (" << src->name() << ", " << facts.size() << " ticks, " << updates
      << " updates, max HQP iterations " << max_hqp << " of " << src->hqp_iteration_bound() << ")\n";
  for (std::size_t i : chosen) out << i << ' ' << reasons[i] << ' ' << facts[i].hqp << ' ' << facts[i].ns << '\n';
  std::printf("%s: %zu ticks, %d reactive updates, max HQP iterations %d (bound %d), %zu ticks selected -> %s\n",
              src->name().c_str(), facts.size(), updates, max_hqp, src->hqp_iteration_bound(), chosen.size(),
              a.out.c_str());
  return max_hqp <= src->hqp_iteration_bound() ? 0 : 1;
}

int cmd_measure(const Args& a) {
  std::set<std::size_t> ticks;
  {
    std::ifstream in(a.ticks_file);
    if (!in) {
      std::fprintf(stderr, "wbl_tick_budget: cannot read %s\n", a.ticks_file.c_str());
      return 1;
    }
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      ticks.insert(static_cast<std::size_t>(std::strtoull(line.c_str(), nullptr, 10)));
    }
  }
  if (!RUNNING_ON_VALGRIND) {
    std::fprintf(stderr, "wbl_tick_budget measure: not running under valgrind --tool=callgrind (no dumps)\n");
  }
  auto src = open_source(a);
  if (!src) return 1;
  bool instrumenting = false;
  while (!src->done()) {
    const std::size_t k = src->index();
    const bool sel = ticks.count(k) != 0;
    if (sel && !instrumenting) {
      CALLGRIND_START_INSTRUMENTATION;
      instrumenting = true;
    }
    if (sel) CALLGRIND_ZERO_STATS;
    src->control_tick();
    if (sel) {
      char label[128];
      std::snprintf(label, sizeof label, "tick=%zu kind=%s hqp=%d", k, src->last_was_update() ? "update" : "normal",
                    src->last_hqp_iterations());
      CALLGRIND_DUMP_STATS_AT(label);
    }
    src->after_tick();
    if (instrumenting && ticks.count(k + 1) == 0) {
      CALLGRIND_STOP_INSTRUMENTATION;
      instrumenting = false;
    }
  }
  return 0;
}

std::vector<CallPair> pairs_for(const std::string& which) {
  // The tick is the skill's step, in both worlds: control (reference sample, controller, gripper) and update (goal
  // policy, M-KMP, T-KMP via-point update). Called by the robot's ControlTick or by the simulator's runner.
  const char* caller = which == "synthetic" ? "wbl::rt::ControlTick::tick(" : "wbl::sim::run::Runner::tick(";
  return {{caller, "wbl::skill::Skill::control("}, {caller, "wbl::skill::Skill::update("}};
}

std::string field(const std::string& desc, const std::string& key) {
  const auto p = desc.find(key + "=");
  if (p == std::string::npos) return "";
  const auto e = desc.find(' ', p);
  return desc.substr(p + key.size() + 1, e == std::string::npos ? std::string::npos : e - p - key.size() - 1);
}

int cmd_report(const Args& a) {
  const auto pairs = pairs_for(a.pairs);
  struct Row {
    std::size_t tick;
    bool update;
    int hqp;
    std::uint64_t sample, step, update_cost, total, window;
  };
  std::vector<Row> rows;
  for (const auto& path : a.dumps) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    Profile p;
    std::string err;
    if (!parse_profile(ss.str(), pairs, p, &err)) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), err.c_str());
      return 1;
    }
    if (p.description.find("tick=") == std::string::npos) continue;  // the final dump at program exit
    Row r{};
    r.tick = std::strtoull(field(p.description, "tick").c_str(), nullptr, 10);
    r.update = field(p.description, "kind") == "update";
    r.hqp = std::atoi(field(p.description, "hqp").c_str());
    r.sample = p.inclusive_matching("::sample(") + p.inclusive_matching("::begin_tick(");
    r.step = p.inclusive_matching("Controller::step(");
    r.update_cost = p.inclusive_matching("Skill::update(");
    r.total = p.inclusive();
    r.window = p.totals;
    rows.push_back(r);
  }
  if (rows.empty()) {
    std::fprintf(stderr, "wbl_tick_budget report: no per-tick dumps\n");
    return 1;
  }
  std::sort(rows.begin(), rows.end(), [](const Row& x, const Row& y) { return x.tick < y.tick; });
  const Row* worst_normal = nullptr;
  const Row* worst_update = nullptr;
  std::printf("  tick  kind    hqp_it   sample     step    update     TICK   window(all)\n");
  for (const auto& r : rows) {
    std::printf("%6zu  %-6s  %6d %8llu %8llu %9llu %8llu %12llu\n", r.tick, r.update ? "update" : "normal", r.hqp,
                static_cast<unsigned long long>(r.sample), static_cast<unsigned long long>(r.step),
                static_cast<unsigned long long>(r.update_cost), static_cast<unsigned long long>(r.total),
                static_cast<unsigned long long>(r.window));
    const Row*& w = r.update ? worst_update : worst_normal;
    if (!w || r.total > w->total) w = &r;
  }
  bool pass = true;
  if (worst_normal) {
    const bool ok = worst_normal->total <= a.normal_budget;
    pass = pass && ok;
    std::printf("worst normal tick: %llu instructions (tick %zu) <= %llu: %s\n",
                static_cast<unsigned long long>(worst_normal->total), worst_normal->tick,
                static_cast<unsigned long long>(a.normal_budget), ok ? "PASS" : "FAIL");
  }
  if (worst_update && a.update_budget == 0) {
    std::printf("worst update tick: %llu instructions (tick %zu; update %llu): report only (update budget 0)\n",
                static_cast<unsigned long long>(worst_update->total), worst_update->tick,
                static_cast<unsigned long long>(worst_update->update_cost));
  } else if (worst_update) {
    const bool ok = worst_update->total <= a.update_budget;
    pass = pass && ok;
    std::printf("worst update tick: %llu instructions (tick %zu; Skill::update %llu) <= %llu: %s\n",
                static_cast<unsigned long long>(worst_update->total), worst_update->tick,
                static_cast<unsigned long long>(worst_update->update_cost),
                static_cast<unsigned long long>(a.update_budget), ok ? "PASS" : "FAIL");
  } else {
    std::printf("no update tick in this run\n");
  }
  if (!a.json.empty()) {
    std::ofstream j(a.json);
    j << "{\"normal_budget\":" << a.normal_budget << ",\"update_budget\":" << a.update_budget
      << ",\"worst_normal\":" << (worst_normal ? worst_normal->total : 0)
      << ",\"worst_normal_tick\":" << (worst_normal ? worst_normal->tick : 0)
      << ",\"worst_update\":" << (worst_update ? worst_update->total : 0)
      << ",\"worst_update_tick\":" << (worst_update ? worst_update->tick : 0)
      << ",\"worst_set_goal\":" << (worst_update ? worst_update->update_cost : 0)
      << ",\"ticks_measured\":" << rows.size() << ",\"pass\":" << (pass ? "true" : "false") << "}\n";
  }
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse_args(argc, argv, a)) return usage();
  if (a.mode == "select") return (a.out.empty() || (!a.synthetic && a.scenario.empty())) ? usage() : cmd_select(a);
  if (a.mode == "measure") {
    return (a.ticks_file.empty() || (!a.synthetic && a.scenario.empty())) ? usage() : cmd_measure(a);
  }
  if (a.mode == "report") return cmd_report(a);
  return usage();
}
