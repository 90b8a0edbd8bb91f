// `wbl bench [--json FILE] [--quick] [--paced S] [--scenario NAME]`: timing figures of this machine for the README:
// control tick p50 / p99 / p99.9 / max, HQP vs ALGLIB (the paper's solver) on identical problems, KMP update
// (ReactiveReference::set_goal) time, simulation speed (wall time of a whole scenario). Wall-clock numbers are
// reported, never asserted: the deterministic budget is the callgrind instruction count (tools/ci/callgrind_budget.sh).
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "tick_source.hpp"
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/rt/histogram.hpp"
#include "wbl/rt/loop_runner.hpp"
#include "wbl/rt/posix_rt.hpp"
#include "wbl/rt/report.hpp"
#include "wbl/sim/run/runner.hpp"

namespace wbl::cli {
namespace {

using Clock = std::chrono::steady_clock;

double us_since(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

struct Dist {
  double p50 = 0, p99 = 0, p999 = 0, max = 0, mean = 0;
  std::size_t n = 0;
};

Dist dist(std::vector<double> v) {
  Dist d;
  if (v.empty()) return d;
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {
    const auto r = static_cast<std::size_t>(std::max(1.0, std::ceil(p * static_cast<double>(v.size()))));
    return v[std::min(r, v.size()) - 1];
  };
  d.p50 = q(0.5);
  d.p99 = q(0.99);
  d.p999 = q(0.999);
  d.max = v.back();
  double s = 0;
  for (double x : v) s += x;
  d.mean = s / static_cast<double>(v.size());
  d.n = v.size();
  return d;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      return c == std::string::npos ? line : line.substr(c + 2);
    }
  }
  return "unknown";
}

std::string json_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) o += c;
  }
  return o;
}

std::string helper_path(const char* name) {
  // Next to this program's build tree: <build>/host/cli/wbl -> <build>/host/bench/<name>.
  std::array<char, 4096> self{};
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  if (n <= 0) return "";
  std::string dir(self.data(), static_cast<std::size_t>(n));
  dir = dir.substr(0, dir.rfind('/'));
  for (const std::string& cand : {dir + "/../bench/" + name, dir + "/" + name}) {
    if (access(cand.c_str(), X_OK) == 0) return cand;
  }
  return "";
}

/// Runs `cmd` and returns its stdout ("" on failure).
std::string capture(const std::string& cmd) {
  std::string out;
  if (FILE* p = popen(cmd.c_str(), "r")) {
    std::array<char, 512> buf{};
    while (std::fgets(buf.data(), static_cast<int>(buf.size()), p)) out += buf.data();
    if (pclose(p) != 0) return "";
  }
  return out;
}

double json_number(const std::string& json, const std::string& key) {
  const auto p = json.find("\"" + key + "\":");
  return p == std::string::npos ? -1.0 : std::atof(json.c_str() + p + key.size() + 3);
}

void usage(std::FILE* f) {
  std::fprintf(f,
               "usage: wbl bench [--json FILE] [--quick] [--paced SECONDS] [--scenario NAME]\n\n"
               "  tick         production control tick (T-KMP sample + controller step; update ticks run set_goal\n"
               "               inline), synthetic task with N = 100 reference points, back to back\n"
               "  paced        the robot configuration (updates on a worker thread) in the 1 kHz loop runner on\n"
               "               CLOCK_MONOTONIC for SECONDS (default 5): wake latency / execution histograms, overruns\n"
               "  hqp          project HQP vs ALGLIB QP-BLEIC (paper §3.2.2) on identical seeded problems\n"
               "  kmp update   ReactiveReference::set_goal (M-KMP + via insertion + anchor + Schur re-solve), shipped model\n"
               "  sim          wall time of a whole scenario (default reactive_pick_and_place) without logging\n\n"
               "  --json FILE      also write the figures as JSON to FILE\n"
               "  --quick          fewer ticks, problems and updates; paced loop at most 1 s\n"
               "  --paced SECONDS  length of the paced 1 kHz loop (0 = skip it)\n"
               "  --scenario NAME  the scenario of the simulation-speed figure\n\n"
               "exit status: 0 = measured, 1 = a measurement could not run or FILE could not be written,\n"
               "             2 = usage error\n");
}

}  // namespace

int cmd_bench(int argc, char** argv) {
  std::string json_path, scenario_name = "reactive_pick_and_place";
  bool quick = false;
  double paced_s = 5.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--json" && i + 1 < argc) json_path = argv[++i];
    else if (a == "--quick") quick = true;
    else if (a == "--paced" && i + 1 < argc) paced_s = std::atof(argv[++i]);
    else if (a == "--scenario" && i + 1 < argc) scenario_name = argv[++i];
    else if (a == "--help" || a == "-h") { usage(stdout); return 0; }
    else { usage(stderr); return 2; }
  }
  if (quick) paced_s = std::min(paced_s, 1.0);
  std::string error;

  // ---- machine ----
  utsname u{};
  uname(&u);
  const std::string machine = cpu_model();
  const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
  std::fprintf(stderr, "wbl bench on %s (%ld CPUs), Linux %s, RT kernel: %s\n", machine.c_str(), cpus, u.release,
               rt::is_rt_kernel() ? "yes" : "no");

  // ---- control tick, back to back ----
  const long ticks = quick ? 8000 : 26000;
  auto src = rt::budget::make_synthetic_source(ticks, /*async=*/false, &error);  // inline: set_goal timed in its tick
  if (!src) {
    std::fprintf(stderr, "wbl bench: %s\n", error.c_str());
    return 1;
  }
  std::vector<double> t_normal, t_update;
  t_normal.reserve(static_cast<std::size_t>(ticks));
  int max_hqp = 0;
  while (!src->done()) {
    const auto a = Clock::now();
    src->control_tick();
    const auto b = Clock::now();
    (src->last_was_update() ? t_update : t_normal).push_back(us_since(a, b));
    max_hqp = std::max(max_hqp, src->last_hqp_iterations());
    src->after_tick();
  }
  std::vector<double> t_all = t_normal;
  t_all.insert(t_all.end(), t_update.begin(), t_update.end());
  const Dist tick = dist(t_all), tick_normal = dist(t_normal), tick_update = dist(t_update);
  src.reset();  // the next source re-initialises the same static KMPs and controller

  // ---- paced 1 kHz loop ----
  rt::RunStats paced{};
  rt::RunExit paced_exit = rt::RunExit::kMaxTicks;
  if (paced_s > 0) {
    auto psrc = rt::budget::make_synthetic_source(static_cast<long>(paced_s * 1000) + 1, /*async=*/true, &error);
    if (psrc) psrc->start_worker_thread();  // the robot configuration: set_goal on a worker thread
    struct Body final : rt::TickBody {
      rt::budget::TickSource* s;
      rt::TickAction tick(const rt::TickInfo&) noexcept override {
        s->control_tick();
        s->after_tick();
        return s->done() ? rt::TickAction::kStop : rt::TickAction::kContinue;
      }
    } body;
    body.s = psrc.get();
    static rt::LoopRunner runner;  // two 160 KB histograms: not on the stack
    rt::LoopConfig lc;
    lc.schedule.watchdog_overruns = 0;  // report-only on a non-RT machine
    lc.max_ticks = static_cast<std::int64_t>(paced_s * 1000);
    if (psrc && ok(runner.configure(lc))) {
      rt::MonotonicClock clk;
      rt::AbsoluteSleeper sl;
      paced_exit = runner.run(clk, sl, body);
      paced = runner.stats();
    }
  }

  // ---- KMP update (set_goal) on the shipped model ----
  std::vector<double> t_goal;
  int model_n = 0;
  {
    static kmp::Tkmp tkmp;
    static kmp::Mkmp mkmp;
    auto model = std::make_unique<model::ModelImage>();
    const bool have_model = sim::run::load_model_file(sim::run::default_model_path(), *model, &error) &&
                            ok(tkmp.init(kmp::KmpConfig{model->tkmp_hyper}, model->tkmp)) &&
                            ok(mkmp.init(kmp::KmpConfig{model->mkmp_hyper}, model->mkmp, model->mkmp_prior));
    kmp::Tkmp& tk = have_model ? tkmp : rt::budget::synthetic_tkmp();
    const kmp::Mkmp& mk = have_model ? mkmp : rt::budget::synthetic_mkmp();
    model_n = have_model ? model->tkmp.count : 100;
    kmp::ReactiveReference ref;
    const double t0 = tk.input_min()(0), t1 = tk.input_max()(0);
    ReferenceSample s0;
    if (ok(ref.init(kmp::ReactiveReference::Config{}, tk, mk)) && ok(ref.sample(t0, s0)) &&
        ok(ref.start(t0, s0.ee_position, s0.base_pose))) {
      const int reps = quick ? 100 : 400;
      const Vec3 pick = have_model ? model->task.pick_position : Vec3(2.2, 0.9, 0.85);
      for (int i = 0; i < reps; ++i) {
        const double t_now = t0 + (t1 - t0) * (0.05 + 0.5 * (i % 50) / 50.0);
        kmp::Goal g;
        g.id = 0;
        g.ee_position = pick + Vec3(0.01 * (i % 7), -0.01 * (i % 5), 0.0);
        g.t_via = std::min(t1, t_now + 0.3 * (t1 - t0));
        if (have_model && i % 2 == 0) {
          g.velocity = kmp::GoalVelocity::kGiven;
          g.ee_velocity = model->task.contact_velocity;
        }
        const auto a = Clock::now();
        const Status st = ref.set_goal(t_now, g);
        const auto b = Clock::now();
        if (ok(st)) t_goal.push_back(us_since(a, b));
      }
    }
  }
  const Dist goal = dist(t_goal);

  // ---- HQP vs ALGLIB: the benchmark program wbl_bench_hqp, when it was built with ALGLIB (exit 3 without) ----
  std::string hqp_json;
  const std::string helper = helper_path("wbl_bench_hqp");
  if (!helper.empty()) {
    hqp_json = capture(helper + (quick ? " --json --problems 500" : " --json --problems 3000") + " 2>/dev/null");
  }
  const double hqp_ours = json_number(hqp_json, "ours_median_us"), hqp_alg = json_number(hqp_json, "alglib_median_us");
  const double hqp_ratio = json_number(hqp_json, "speedup_median");

  // ---- simulation speed ----
  double sim_wall = -1, sim_time = 0;
  std::string sim_name;
  {
    const sim::ScenarioResult sr = sim::load_scenario(resolve_scenario(scenario_name));
    auto model = std::make_unique<model::ModelImage>();
    std::string mp = sr.ok && !sr.scenario.model.empty() ? sr.scenario.model : sim::run::default_model_path();
    auto runner = std::make_unique<sim::run::Runner>();
    sim::run::RunOptions opt;
    opt.keep_log = false;
    if (sr.ok && sim::run::load_model_file(mp, *model, &error) && runner->setup(sr.scenario, *model, mp, opt, &error)) {
      const auto a = Clock::now();
      runner->run();
      sim_wall = us_since(a, Clock::now()) * 1e-6;
      sim_time = static_cast<double>(runner->tick_count()) * 1e-3;
      sim_name = sr.scenario.name;
    } else {
      std::fprintf(stderr, "wbl bench: simulation skipped: %s\n", sr.ok ? error.c_str() : sr.error.c_str());
    }
  }

  // ---- table ----
  std::printf("machine: %s, %ld CPUs, Linux %s%s\n\n", machine.c_str(), cpus, u.release,
              rt::is_rt_kernel() ? " (PREEMPT_RT)" : " (not PREEMPT_RT)");
  std::printf("| measurement | p50 | p99 | p99.9 | max | n |\n|---|---|---|---|---|---|\n");
  std::printf("| control tick, all [us] | %.1f | %.1f | %.1f | %.1f | %zu |\n", tick.p50, tick.p99, tick.p999,
              tick.max, tick.n);
  std::printf("| control tick, no update [us] | %.1f | %.1f | %.1f | %.1f | %zu |\n", tick_normal.p50,
              tick_normal.p99, tick_normal.p999, tick_normal.max, tick_normal.n);
  std::printf("| control tick with reactive update [us] | %.1f | - | - | %.1f | %zu |\n", tick_update.p50,
              tick_update.max, tick_update.n);
  std::printf("| KMP update set_goal, N = %d [us] | %.1f | %.1f | %.1f | %.1f | %zu |\n", model_n, goal.p50,
              goal.p99, goal.p999, goal.max, goal.n);
  if (paced.ticks > 0) {
    std::printf("| 1 kHz loop wake latency [us] | %.1f | %.1f | %.1f | %.1f | %lld |\n",
                paced.latency.quantile(0.5) / 1e3, paced.latency.quantile(0.99) / 1e3,
                paced.latency.quantile(0.999) / 1e3, paced.latency.max() / 1e3,
                static_cast<long long>(paced.ticks));
    std::printf("| 1 kHz loop execution [us] | %.1f | %.1f | %.1f | %.1f | %lld |\n",
                paced.execution.quantile(0.5) / 1e3, paced.execution.quantile(0.99) / 1e3,
                paced.execution.quantile(0.999) / 1e3, paced.execution.max() / 1e3,
                static_cast<long long>(paced.ticks));
  }
  std::printf("\n");
  if (hqp_ours > 0) {
    std::printf("HQP solve (median): project %.2f us, ALGLIB QP-BLEIC %.2f us -> project is %.1fx faster\n",
                hqp_ours, hqp_alg, hqp_ratio);
  } else {
    std::printf("HQP vs ALGLIB: the comparison is not built (it needs libalglib-dev and libbenchmark-dev: "
                "tools/ci/install_deps.sh test, then build the target wbl_bench_hqp)\n");
  }
  if (sim_wall > 0) {
    std::printf("simulation: %s, %.1f s simulated in %.2f s wall (%.1fx real time)\n", sim_name.c_str(), sim_time,
                sim_wall, sim_time / sim_wall);
  }
  if (paced.ticks > 0) {
    std::printf("1 kHz loop: %lld ticks, %lld overruns, %lld missed periods (report only; not an RT kernel here)\n",
                static_cast<long long>(paced.ticks), static_cast<long long>(paced.overruns),
                static_cast<long long>(paced.missed_periods));
  }
  std::printf("max HQP iterations in the tick run: %d\n", max_hqp);

  // ---- JSON ----
  auto jd = [](const Dist& d) {
    char b[256];
    std::snprintf(b, sizeof b, "{\"p50_us\":%.3f,\"p99_us\":%.3f,\"p999_us\":%.3f,\"max_us\":%.3f,\"mean_us\":%.3f,\"n\":%zu}",
                  d.p50, d.p99, d.p999, d.max, d.mean, d.n);
    return std::string(b);
  };
  std::string j = "{\"machine\":{\"cpu\":\"" + json_escape(machine) + "\",\"cpus\":" + std::to_string(cpus) +
                  ",\"kernel\":\"" + json_escape(u.release) + "\",\"rt_kernel\":" +
                  (rt::is_rt_kernel() ? "true" : "false") + "},";
  j += "\"tick\":" + jd(tick) + ",\"tick_normal\":" + jd(tick_normal) + ",\"tick_update\":" + jd(tick_update);
  j += ",\"kmp_update\":" + jd(goal) + ",\"kmp_reference_points\":" + std::to_string(model_n);
  j += ",\"max_hqp_iterations\":" + std::to_string(max_hqp);
  j += ",\"hqp_vs_alglib\":" + (hqp_json.empty() ? std::string("null") : hqp_json.substr(0, hqp_json.find('\n')));
  char b[256];
  std::snprintf(b, sizeof b, ",\"simulation\":{\"scenario\":\"%s\",\"simulated_s\":%.3f,\"wall_s\":%.3f}",
                json_escape(sim_name).c_str(), sim_time, sim_wall);
  j += b;
  if (paced.ticks > 0) j += ",\"paced_loop\":" + rt::format_report_json(paced, paced_exit);
  j += "}";
  std::printf("\n%s\n", j.c_str());
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    f << j << '\n';
    if (!f) {
      std::fprintf(stderr, "wbl bench: cannot write %s\n", json_path.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace wbl::cli
