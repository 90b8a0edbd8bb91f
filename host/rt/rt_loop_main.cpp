// wbl_rt_loop: the 1 kHz loop runner on this machine's real clock, with the robot-PC setup (mlockall, stack
// prefault, SCHED_FIFO, CPU pinning, PM QoS) and the runner's own histogram report on exit (acceptance procedure,
// host/rt/ACCEPTANCE.md).
//   wbl_rt_loop [--seconds S] [--body idle|control] [--cpu N] [--worker-cpu N] [--priority P] [--no-mlock]
//               [--watchdog K] [--require-rt] [--json FILE]
//   --body idle     an empty tick: the loop's own wake-up latency (compare with cyclictest)
//   --body control  the production tick (T-KMP sample + whole-body controller step, reactive updates on a worker
//                   thread every 2 s) on the synthetic task and a kinematic plant: latency + execution
// Exit status: 0 = ran (and, with --require-rt, the setup was real-time and no watchdog trip), 1 = not real-time
// with --require-rt or watchdog tripped, 2 = bad arguments.
#include <cstdio>
#include <exception>
#include <pthread.h>
#include <sched.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <string>

#include "tick_source.hpp"
#include "wbl/rt/loop_runner.hpp"
#include "wbl/rt/posix_rt.hpp"
#include "wbl/rt/report.hpp"

namespace {

wbl::rt::LoopRunner g_runner;  // histograms (~320 KB) in static storage

extern "C" void on_signal(int) { g_runner.request_stop(); }

struct IdleBody final : wbl::rt::TickBody {
  wbl::rt::TickAction tick(const wbl::rt::TickInfo&) noexcept override { return wbl::rt::TickAction::kContinue; }
};

struct ControlBody final : wbl::rt::TickBody {
  wbl::rt::budget::TickSource* src = nullptr;
  wbl::rt::TickAction tick(const wbl::rt::TickInfo&) noexcept override {
    src->control_tick();
    src->after_tick();
    return src->done() ? wbl::rt::TickAction::kStop : wbl::rt::TickAction::kContinue;
  }
};

int usage() {
  std::fprintf(stderr,
               "usage: wbl_rt_loop [--seconds S] [--body idle|control] [--cpu N] [--worker-cpu N] [--priority P]\n"
               "                   [--no-mlock] [--watchdog K] [--require-rt] [--json FILE]\n");
  return 2;
}

}  // namespace

static int run(int argc, char** argv) {
  double seconds = 10.0;
  std::string body_name = "control", json;
  int worker_cpu = -1;
  bool require_rt = false;
  std::uint32_t watchdog = 10;
  wbl::rt::RtSetupConfig setup;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--seconds" && (v = val())) seconds = std::atof(v);
    else if (a == "--body" && (v = val())) body_name = v;
    else if (a == "--cpu" && (v = val())) setup.cpu = std::atoi(v);
    else if (a == "--worker-cpu" && (v = val())) worker_cpu = std::atoi(v);
    else if (a == "--priority" && (v = val())) setup.fifo_priority = std::atoi(v);
    else if (a == "--watchdog" && (v = val())) watchdog = static_cast<std::uint32_t>(std::atoi(v));
    else if (a == "--json" && (v = val())) json = v;
    else if (a == "--no-mlock") setup.lock_memory = false;
    else if (a == "--require-rt") require_rt = true;
    else return usage();
  }
  if (seconds <= 0 || (body_name != "idle" && body_name != "control")) return usage();

  // Build everything (allocations, the O(n^3) KMP init, the worker thread) BEFORE locking memory and going RT.
  std::unique_ptr<wbl::rt::budget::TickSource> src;
  IdleBody idle;
  ControlBody control;
  wbl::rt::TickBody* body = &idle;
  if (body_name == "control") {
    std::string error;
    src = wbl::rt::budget::make_synthetic_source(static_cast<long>(seconds * 1000) + 1, /*async=*/true, &error);
    if (!src) {
      std::fprintf(stderr, "wbl_rt_loop: %s\n", error.c_str());
      return 1;
    }
    src->start_worker_thread();  // SCHED_OTHER, inherits this thread's (not yet real-time) policy
    (void)worker_cpu;            // pinning of the worker: see ACCEPTANCE.md (taskset on its TID)
    control.src = src.get();
    body = &control;
  }
  wbl::rt::LoopConfig lc;
  lc.schedule.watchdog_overruns = watchdog;
  lc.max_ticks = static_cast<std::int64_t>(seconds * 1000);
  if (!wbl::ok(g_runner.configure(lc))) return usage();

  const wbl::rt::RtSetupReport rep = wbl::rt::apply_rt_setup(setup);
  std::printf("setup: PREEMPT_RT %s, mlockall %s, SCHED_FIFO %s (priority %d), CPU %s, PM QoS %s\n",
              rep.rt_kernel ? "yes" : "no", rep.memory_locked ? "yes" : "no", rep.fifo ? "yes" : "no",
              setup.fifo_priority, rep.pinned ? std::to_string(setup.cpu).c_str() : "not pinned",
              rep.pm_qos ? "0 us" : "no");
  if (!rep.messages.empty()) std::printf("%s\n", rep.messages.c_str());
  if (require_rt && !rep.real_time()) {
    std::fprintf(stderr, "wbl_rt_loop: --require-rt: this setup is not real-time (see above)\n");
    return 1;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  wbl::rt::MonotonicClock clock;
  wbl::rt::AbsoluteSleeper sleeper;
  const wbl::rt::RunExit exit = g_runner.run(clock, sleeper, *body);
  wbl::rt::release_rt_setup();

  std::printf("%s", wbl::rt::format_report(g_runner.stats(), exit).c_str());
  if (!json.empty()) {
    std::ofstream f(json);
    f << wbl::rt::format_report_json(g_runner.stats(), exit) << '\n';
  }
  src.reset();  // joins the worker
  return (exit == wbl::rt::RunExit::kWatchdog || (require_rt && !rep.real_time())) ? 1 : 0;
}

/// An exception that reaches here (a bug, or the C++ library refusing something the checks missed) is reported
/// and ends the program with exit status 3, never an abort.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", "wbl_rt_loop", e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: internal error (unknown exception)\n", "wbl_rt_loop");
  }
  return 3;
}
