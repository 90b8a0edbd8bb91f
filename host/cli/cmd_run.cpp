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
#include "wbl/gateway/can_hal.hpp"
#endif

namespace wbl::cli {
namespace {

void run_usage(std::FILE* f) {
  std::fprintf(f,
               "usage: wbl run <scenario> [--model FILE] [--out DIR] [--quiet] [--hal sim|socketcan --iface IF "
               "[--lockstep]]\n\n"
               "  <scenario>     a scenario file, or the name of a shipped one (wbl scenarios)\n"
               "  --model FILE   learned model file (default: the scenario's `model`, else %s)\n"
               "  --out DIR      output folder (default: out/<scenario name>)\n"
               "  --quiet, -q    no progress line, no summary on stdout\n"
               "  --hal socketcan --iface IF   drive the gateway (or `wbl gateway --iface IF`) over CAN instead of\n"
               "                 the in-process simulator (which then runs as the local twin)\n"
               "  --lockstep     with socketcan: simulated time, tick by tick with `wbl gateway --lockstep`\n\n"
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

int cmd_run(int argc, char** argv) {
  std::string scenario_arg, model_arg, out_arg, hal_arg = "sim", iface_arg;
  bool quiet = false, lockstep = false;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      run_usage(stdout);
      return 0;
    } else if (std::strcmp(a, "--quiet") == 0 || std::strcmp(a, "-q") == 0) {
      quiet = true;
    } else if ((std::strcmp(a, "--model") == 0 || std::strcmp(a, "--out") == 0) && i + 1 < argc) {
      (a[2] == 'm' ? model_arg : out_arg) = argv[++i];
    } else if (std::strcmp(a, "--hal") == 0 && i + 1 < argc) {
      hal_arg = argv[++i];
    } else if (std::strcmp(a, "--iface") == 0 && i + 1 < argc) {
      iface_arg = argv[++i];
    } else if (std::strcmp(a, "--lockstep") == 0) {
      lockstep = true;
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
      (hal_arg == "socketcan" && iface_arg.empty())) {
    run_usage(stderr);
    return 2;
  }
  const auto sr = sim::load_scenario(resolve_scenario(scenario_arg));
  if (!sr.ok) {
    std::fprintf(stderr, "wbl run: %s\n", sr.error.c_str());
    return 2;
  }
  const sim::Scenario& sc = sr.scenario;
  const std::string model_path =
      !model_arg.empty() ? model_arg : (!sc.model.empty() ? sc.model : sim::run::default_model_path());
  auto model = std::make_unique<sim::run::ModelData>();
  std::string err;
  if (!sim::run::load_model(model_path, *model, &err)) {
    std::fprintf(stderr, "wbl run: %s\n", err.c_str());
    return 2;
  }
  const std::string out_dir = !out_arg.empty() ? out_arg : (std::filesystem::path("out") / sc.name).string();
  if (!quiet) {
    std::printf("wbl run: %s (%s)\n  model %s\n  %.1f s simulated at 1 kHz, %zu object moves, output %s/\n",
                sc.name.c_str(), sc.file.c_str(), model_path.c_str(), sc.duration, sc.moves.size(), out_dir.c_str());
    std::fflush(stdout);
  }
  auto runner = std::make_unique<sim::run::Runner>();
  sim::run::RunOptions run_opts{};
#ifdef WBL_HAVE_SOCKETCAN
  // --hal socketcan: the plant is the gateway (or its emulator) on a CAN interface; the simulator is the local twin.
  std::unique_ptr<gateway::CanHal> can;
  if (hal_arg == "socketcan") {
    can = gateway::open_can_hal(iface_arg, lockstep, runner->sim().clock(), 10.0, &err);
    if (!can) {
      std::fprintf(stderr, "wbl run: %s\n", err.c_str());
      return 2;
    }
    run_opts.base_io = &can->client->base();
    run_opts.arm_io = &can->client->arm();
  }
#else
  if (hal_arg == "socketcan") {
    std::fprintf(stderr, "wbl run: this build has no SocketCAN HAL\n");
    return 2;
  }
#endif
  if (!runner->setup(sc, *model, run_opts, &err)) {
    std::fprintf(stderr, "wbl run: setup failed: %s\n", err.c_str());
    return 2;
  }
  Progress prog{std::chrono::steady_clock::now(), sc.duration};
  const std::clock_t cpu0 = std::clock();
#ifdef WBL_HAVE_SOCKETCAN
  if (can && !can->lockstep) {  // real time: one tick per 1 ms of CLOCK_MONOTONIC
    gateway::Pacer pace(1000);
    while (!runner->done()) {
      runner->tick();
      if (!quiet && (runner->tick_index() % 1000 == 0 || runner->done())) {
        progress_line(double(runner->tick_index()) / double(runner->tick_count()), *runner, &prog);
      }
      pace.wait();
    }
  } else {
    runner->run(quiet ? nullptr : &progress_line, &prog);
  }
  if (can) {
    (void)can->client->request_stop();  // end of the run: the gateway stops the base and holds the arm
    if (!quiet) std::printf("  %s\n", gateway::describe(*can->client, can->socket).c_str());
  }
#else
  runner->run(quiet ? nullptr : &progress_line, &prog);
#endif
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
      std::printf("  target %d (%s) at (%.3f, %.3f, %.3f): EE within %.4f m at t = %.2f s  %s\n", t.move,
                  t.kind == sim::MoveKind::kPick ? "pick" : "reach", t.target[0], t.target[1], t.target[2],
                  t.min_distance, t.t_min, t.reached ? "ok" : "NOT REACHED");
    }
    if (s.pick_required) {
      std::printf("  grasp at t = %.2f s, EE velocity (%.3f, %.3f, %.3f) m/s vs requested (%.3f, %.3f, %.3f): "
                  "error %.4f m/s\n  placed: %s, place error %.4f m\n",
                  s.t_grasp, s.grasp_velocity[0], s.grasp_velocity[1], s.grasp_velocity[2], s.requested_velocity[0],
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
