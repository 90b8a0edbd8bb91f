// `wbl run <scenario> [--model FILE] [--out DIR] [--quiet]`: one scenario in closed loop, report into out/<name>/.
#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.hpp"
#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/runner.hpp"
#ifdef WBL_HAVE_SOCKETCAN
#include <csignal>

#include "wbl/robot/robot_run.hpp"
#endif

namespace wbl::cli {
namespace {

void run_usage(std::FILE* f) {
  std::fprintf(f,
               "usage: wbl run <scenario> [--model FILE] [--out DIR] [--quiet] [--arm kinematic|dynamic] [--hal sim|socketcan --iface IF "
               "[--lockstep] [--async-update]]\n\n"
               "  <scenario>     a scenario file, or the name of a shipped one (wbl scenarios)\n"
               "  --model FILE   learned model file (default: the scenario's `model`, else %s)\n"
               "  --out DIR      output folder (default: out/<scenario name>)\n"
               "  --quiet, -q    no progress line, no summary on stdout\n"
               "  --arm MODEL    simulated arm: kinematic (ideal servo) or dynamic (torque-driven rigid body);\n"
               "                 default: the scenario's `arm`, else kinematic\n"
               "  --hal socketcan --iface IF   run the skill on the robot's loop against the gateway (or `wbl\n"
               "                 gateway --iface IF`, the emulator) over CAN instead of the in-process simulator\n"
               "  --lockstep     with socketcan: simulated time, tick by tick with `wbl gateway --lockstep`\n"
               "  --async-update with socketcan: compute the reactive update on a worker thread\n\n"
               "writes: summary.md, summary.json (RMSE of eq. 9 + checks), log.csv and log.mcap (per tick),\n"
               "        replay.html (the run to watch in a browser), overview.svg, topdown.svg, ee_world.svg,\n"
               "        ee_arm_frame.svg, base.svg, ee_velocity.svg\n"
               "exit status: 0 = all checks passed, 1 = a check failed, 2 = bad arguments/files\n",
               sim::run::default_model_path().c_str());
}

struct Progress {
  std::chrono::steady_clock::time_point start;
  double duration;
};

void progress_line(double frac, const sim::run::Runner& r, void* user) {
  const auto* p = static_cast<const Progress*>(user);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - p->start).count();
  const auto& row = r.last_row();
  const double err = std::sqrt(std::pow(row[sim::run::k_ref_px] - row[sim::run::k_ee_px], 2) +
                               std::pow(row[sim::run::k_ref_py] - row[sim::run::k_ee_py], 2) +
                               std::pow(row[sim::run::k_ref_pz] - row[sim::run::k_ee_pz], 2));
  std::fprintf(stderr, "\r  [%5.1f / %5.1f s] %3.0f%%  EE err %6.3f m  base (%5.2f, %5.2f, %5.2f)  %s  x%.0f real time ",
               row[sim::run::k_t], p->duration, 100.0 * frac, err, row[sim::run::k_base_x], row[sim::run::k_base_y],
               row[sim::run::k_base_yaw], row[sim::run::k_obj_grasped] > 0.5 ? "holding" : "       ",
               wall > 0 ? row[sim::run::k_t] / wall : 0.0);
  if (frac >= 1.0) std::fputc('\n', stderr);
  std::fflush(stderr);
}

}  // namespace

#ifdef WBL_HAVE_SOCKETCAN
robot::RobotRun* g_robot = nullptr;
extern "C" void on_robot_signal(int) {
  if (g_robot != nullptr) g_robot->request_stop();
}
#endif

/// `--hal socketcan`: the skill on the loop runner against the gateway (or its emulator) over CAN.
int run_on_robot(const sim::Scenario& sc, const model::ModelImage& model, const std::string& model_path,
                 const std::string& iface, bool lockstep, bool async_update, const std::string& out_dir, bool quiet) {
#ifdef WBL_HAVE_SOCKETCAN
  auto run = std::make_unique<robot::RobotRun>();
  robot::RobotRunOptions opt;
  opt.iface = iface;
  opt.lockstep = lockstep;
  opt.async_update = async_update;
  std::string err;
  if (!run->setup(sc, model, model_path, opt, &err)) {
    std::fprintf(stderr, "wbl run: setup failed: %s\n", err.c_str());
    return 2;
  }
  g_robot = run.get();
  std::signal(SIGINT, on_robot_signal);
  std::signal(SIGTERM, on_robot_signal);
  const std::clock_t cpu0 = std::clock();
  const auto wall0 = std::chrono::steady_clock::now();
  const rt::RunExit exit = run->run();
  g_robot = nullptr;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const sim::run::RunRecord rec = run->record();
  const sim::run::Summary s = sim::run::summarize(rec);
  std::vector<std::string> files;
  if (!sim::run::write_report(rec, s, out_dir, &files, &err)) {
    std::fprintf(stderr, "wbl run: %s\n", err.c_str());
    return 2;
  }
  if (!quiet) {
    const rt::RunStats& ls = run->loop_stats();
    std::printf("  %s over %s: %lld ticks in %.2f s wall / %.2f s CPU, loop exit: %s, overruns %lld, missed "
                "periods %lld\n  %s\n  log hash %s\n",
                sc.name.c_str(), rec.world.c_str(), static_cast<long long>(ls.ticks), wall, cpu, rt::to_string(exit),
                static_cast<long long>(ls.overruns), static_cast<long long>(ls.missed_periods),
                run->link_summary().c_str(), s.log_hash.c_str());
    std::printf("\n  result: %s\n", s.success() ? "PASS (all checks)" : "FAIL");
    for (const auto& f : s.failures) std::printf("    - %s\n", f.c_str());
    std::printf("\n  summary: %s/summary.md\n", out_dir.c_str());
  }
  return s.success() ? 0 : 1;
#else
  (void)sc, (void)model, (void)iface, (void)lockstep, (void)async_update, (void)out_dir, (void)quiet;
  std::fprintf(stderr, "wbl run: this build has no SocketCAN HAL\n");
  return 2;
#endif
}

int cmd_run(int argc, char** argv) {
  std::string scenario_arg, model_arg, out_arg, hal_arg = "sim", iface_arg, arm_arg;
  bool quiet = false, lockstep = false, async_update = false;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      run_usage(stdout);
      return 0;
    } else if (std::strcmp(a, "--quiet") == 0 || std::strcmp(a, "-q") == 0) {
      quiet = true;
    } else if ((std::strcmp(a, "--model") == 0 || std::strcmp(a, "--out") == 0) && i + 1 < argc) {
      (a[2] == 'm' ? model_arg : out_arg) = argv[++i];
    } else if (std::strcmp(a, "--arm") == 0 && i + 1 < argc) {
      arm_arg = argv[++i];
    } else if (std::strcmp(a, "--hal") == 0 && i + 1 < argc) {
      hal_arg = argv[++i];
    } else if (std::strcmp(a, "--iface") == 0 && i + 1 < argc) {
      iface_arg = argv[++i];
    } else if (std::strcmp(a, "--lockstep") == 0) {
      lockstep = true;
    } else if (std::strcmp(a, "--async-update") == 0) {
      async_update = true;
    } else if (a[0] == '-') {
      std::fprintf(stderr, "wbl run: unknown or incomplete option '%s'\n\n", a);
      run_usage(stderr);
      return 2;
    } else if (scenario_arg.empty()) {
      scenario_arg = a;
    } else {
      std::fprintf(stderr, "wbl run: more than one scenario given ('%s')\n", a);
      return 2;
    }
  }
  if (scenario_arg.empty() || (hal_arg != "sim" && hal_arg != "socketcan") ||
      (hal_arg == "socketcan" && iface_arg.empty()) ||
      (!arm_arg.empty() && arm_arg != "kinematic" && arm_arg != "dynamic")) {
    run_usage(stderr);
    return 2;
  }
  const auto sr = sim::load_scenario(resolve_scenario(scenario_arg));
  if (!sr.ok) {
    std::fprintf(stderr, "wbl run: %s\n", sr.error.c_str());
    return 2;
  }
  sim::Scenario sc = sr.scenario;
  if (!arm_arg.empty()) sc.dynamic_arm = arm_arg == "dynamic";
  const std::string model_path =
      !model_arg.empty() ? model_arg : (!sc.model.empty() ? sc.model : sim::run::default_model_path());
  auto model = std::make_unique<model::ModelImage>();
  std::string err;
  // The skill file beside the model is checked here too, so that a bad one is refused before anything is printed
  // or created (the runner reads it again at setup).
  skill::SkillConfig model_skill;
  if (!sim::run::load_model_file(model_path, *model, &err) ||
      !sim::run::load_model_skill(model_path, model_skill, nullptr, &err)) {
    std::fprintf(stderr, "wbl run: %s\n", err.c_str());
    return 2;
  }
  const std::string out_dir = !out_arg.empty() ? out_arg : (std::filesystem::path("out") / sc.name).string();
  if (!quiet) {
    std::printf("wbl run: %s (%s)\n  model %s\n  %.1f s simulated at 1 kHz, %s arm, %zu object moves, output %s/\n",
                sc.name.c_str(), sc.file.c_str(), model_path.c_str(), sc.duration,
                sc.dynamic_arm ? "dynamic" : "kinematic", sc.moves.size(), out_dir.c_str());
    std::fflush(stdout);
  }
  if (!sim::run::prepare_output_dir(out_dir, &err)) {  // found now, not after the run
    std::fprintf(stderr, "wbl run: %s\n", err.c_str());
    return 2;
  }
  if (hal_arg == "socketcan") return run_on_robot(sc, *model, model_path, iface_arg, lockstep, async_update, out_dir, quiet);
  auto runner = std::make_unique<sim::run::Runner>();
  sim::run::RunOptions run_opts{};
  if (!runner->setup(sc, *model, model_path, run_opts, &err)) {
    std::fprintf(stderr, "wbl run: setup failed: %s\n", err.c_str());
    return 2;
  }
  if (!quiet && !runner->overrides().empty()) {
    std::printf("  skill overrides:");
    for (const auto& o : runner->overrides()) std::printf(" %s;", o.c_str());
    std::printf("\n");
  }
  Progress prog{std::chrono::steady_clock::now(), sc.duration};
  const std::clock_t cpu0 = std::clock();
  runner->run(quiet ? nullptr : &progress_line, &prog);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - prog.start).count();
  const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  const sim::run::Summary s = sim::run::summarize(*runner);
  std::vector<std::string> files;
  if (!sim::run::write_report(*runner, s, out_dir, &files, &err)) {
    std::fprintf(stderr, "wbl run: %s\n", err.c_str());
    return 2;
  }
  if (!quiet) {
    const auto p = sim::run::paper_values(sc.name);
    std::printf("\n  simulated %.1f s in %.2f s wall / %.2f s CPU (x%.0f real time on CPU time), log hash %s\n",
                sc.duration, wall, cpu, cpu > 0 ? sc.duration / cpu : 0.0, s.log_hash.c_str());
    std::printf("\n  %-22s %-26s %s\n", "RMSE (eq. 9)", "this run", p.table[0] ? p.table : "");
    auto row = [&](const char* name, const std::array<double, 3>& v, const char* paper) {
      std::printf("  %-22s (%.3f, %.3f, %.3f)%6s %s\n", name, v[0], v[1], v[2], "", paper);
    };
    row("EE position (m)", s.rmse_ee_position, p.ee_position);
    row("EE velocity (m/s)", s.rmse_ee_velocity, p.ee_velocity);
    row("base (m, m, rad)", s.rmse_base, p.base);
    std::printf("\n");
    for (const auto& t : s.targets) {
      if (!t.required && t.move == 0) continue;
      std::printf("  %s %d (%s) at (%.3f, %.3f, %.3f): EE within %.4f m at t = %.2f s  %s\n",
                  t.move == 0 ? "start object" : "target", t.move, t.pick ? "pick" : "reach", t.target[0], t.target[1],
                  t.target[2], t.min_distance, t.t_min,
                  !t.required ? (ok(t.status) ? "(replaced)" : skill::to_string(t.refusal)) : (t.reached ? "ok" : "NOT REACHED"));
    }
    if (s.pick_required) {
      std::printf("  grasp at t = %.2f s; EE velocity at the via time (%.3f, %.3f, %.3f) m/s vs requested "
                  "(%.3f, %.3f, %.3f): error %.4f m/s\n  placed: %s, place error %.4f m\n",
                  s.t_grasp, s.via_velocity[0], s.via_velocity[1], s.via_velocity[2], s.requested_velocity[0],
                  s.requested_velocity[1], s.requested_velocity[2], s.pick_velocity_error, s.placed ? "yes" : "no",
                  s.place_error_xy);
    }
    std::printf("\n  result: %s\n", s.success() ? "PASS (all checks)" : "FAIL");
    for (const auto& f : s.failures) std::printf("    - %s\n", f.c_str());
    std::printf("\n  summary: %s/summary.md\n  plots:   %s/overview.svg, %s/topdown.svg (+ 4 more)\n  log:     %s/log.csv\n",
                out_dir.c_str(), out_dir.c_str(), out_dir.c_str(), out_dir.c_str());
  }
  return s.success() ? 0 : 1;
}

}  // namespace wbl::cli
