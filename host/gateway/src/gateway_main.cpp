// `wbl gateway --iface vcan0 [options]`: the gateway emulator process.
#include <linux/can/error.h>
#include <signal.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "wbl/gateway/emulator.hpp"
#include "wbl/gateway/link_text.hpp"
#include "wbl/hal/socketcan/can_socket.hpp"

namespace wbl::gateway {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void usage(std::FILE* f, const char* cmd) {
  std::fprintf(f,
               "usage: %s --iface IF [--lockstep] [--scenario S] [--duration S] [--summary FILE]\n"
               "          [--idle-exit S] [--command-timeout-ms N] [--quiet]\n\n"
               "The base/arm gateway emulator: the simulator behind the gateway CAN protocol (tools/can/PROTOCOL.md)\n"
               "on interface IF, for `wbl run --hal socketcan --iface IF <scenario>`.\n"
               "  --lockstep        simulated time: one physics step per accepted ARM_CMD (deterministic; CI/UML)\n"
               "  --scenario S      plant settings and object moves of a scenario (file or shipped name)\n"
               "  --duration S      [s] simulated time to run (default: the scenario's, else until stopped)\n"
               "  --summary FILE    write the final plant state (key = value) on exit\n"
               "  --idle-exit S     [s] exit after S s without frames (default 5; 0 = never)\n"
               "  --command-timeout-ms N   gateway command watchdog (default 20)\n"
               "  --quiet, -q       no start line, no summary on stdout\n\n"
               "exit status: 0 = stopped normally, 1 = the CAN interface or the summary file failed,\n"
               "             2 = usage or input error\n",
               cmd);
}

std::string resolve(const std::string& arg) {
  if (std::filesystem::exists(arg)) return arg;
  for (const char* dir : {"host/data/scenarios", WBL_SOURCE_DIR "/host/data/scenarios"}) {
    const std::string p = std::string(dir) + "/" + arg + ".scn";
    if (std::filesystem::exists(p)) return p;
  }
  return arg;
}

}  // namespace

int gateway_main(int argc, char** argv) {
  std::string iface, scenario, summary_path;
  bool lockstep = false, quiet = false;
  double duration = -1.0, idle = 5.0;
  long cmd_timeout_ms = 20;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      usage(stdout, argv[0]);
      return 0;
    } else if (a == "--iface" && has) {
      iface = argv[++i];
    } else if (a == "--lockstep") {
      lockstep = true;
    } else if (a == "--quiet" || a == "-q") {
      quiet = true;
    } else if (a == "--scenario" && has) {
      scenario = argv[++i];
    } else if (a == "--duration" && has) {
      duration = std::atof(argv[++i]);
    } else if (a == "--summary" && has) {
      summary_path = argv[++i];
    } else if (a == "--idle-exit" && has) {
      idle = std::atof(argv[++i]);
    } else if (a == "--command-timeout-ms" && has) {
      cmd_timeout_ms = std::atol(argv[++i]);
    } else {
      std::fprintf(stderr, "%s: unknown or incomplete option '%s'\n\n", argv[0], a.c_str());
      usage(stderr, argv[0]);
      return 2;
    }
  }
  if (iface.empty()) {
    usage(stderr, argv[0]);
    return 2;
  }
  auto cfg = std::make_unique<EmulatorConfig>();
  if (!scenario.empty()) {
    const auto sr = sim::load_scenario(resolve(scenario));
    if (!sr.ok) {
      std::fprintf(stderr, "%s: %s\n", argv[0], sr.error.c_str());
      return 2;
    }
    cfg->apply_scenario(sr.scenario);
  }
  if (duration >= 0.0) cfg->duration_s = duration;
  cfg->lockstep = lockstep;
  cfg->idle_exit_s = idle;
  if (cmd_timeout_ms <= 0) {
    std::fprintf(stderr, "%s: --command-timeout-ms must be > 0\n", argv[0]);
    return 2;
  }
  cfg->gateway.command_timeout_us = static_cast<hal::TimeUs>(cmd_timeout_ms) * 1000u;

  hal::socketcan::CanSocketConfig sc{};
  sc.set_iface(iface.c_str());
  for (std::uint32_t id : {protocol::msg_id::kStop, protocol::msg_id::kClear, protocol::msg_id::kArmCmd,
                           protocol::msg_id::kBaseCmd, protocol::msg_id::kCtrlHeartbeat}) {
    sc.add_filter(id);
  }
  sc.err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  auto sock = std::make_unique<hal::socketcan::CanSocket>();
  if (sock->open(sc) != Status::kOk) {
    std::fprintf(stderr, "%s: cannot open CAN interface %s: %s\n", argv[0], iface.c_str(),
                 std::strerror(sock->last_errno()));
    return 1;
  }
  if (!sock->fd_enabled()) {
    std::fprintf(stderr, "%s: %s is not CAN FD capable (MTU 72 needed: ip link set %s mtu 72)\n", argv[0],
                 iface.c_str(), iface.c_str());
    return 1;
  }
  auto emu = std::make_unique<Emulator>(*sock);
  if (emu->configure(*cfg) != Status::kOk) {
    std::fprintf(stderr, "%s: invalid configuration\n", argv[0]);
    return 2;
  }
  struct sigaction act {};
  act.sa_handler = on_signal;
  sigaction(SIGINT, &act, nullptr);
  sigaction(SIGTERM, &act, nullptr);
  if (!quiet) {
    std::printf("%s: gateway emulator on %s (%s time%s%s)\n", argv[0], iface.c_str(), lockstep ? "lock-step" : "real",
                scenario.empty() ? "" : ", scenario ", scenario.c_str());
    std::fflush(stdout);
  }
  const Status st = emu->run(&g_stop);
  const EmulatorSummary s = emu->summary();
  if (!summary_path.empty() && !s.write(summary_path)) {
    std::fprintf(stderr, "%s: cannot write %s\n", argv[0], summary_path.c_str());
    return 1;
  }
  if (!quiet) {
    static constexpr const char* kModes[] = {"idle", "active", "latched"};
    std::printf("%s: %.3f s simulated (%llu steps); %u ARM_CMD, %u BASE_CMD, %u STOP, %u corrupt, %u unknown, %u "
                "implausible, %u conflicting; mode %s, latch %s%s%s; object %s%s\n",
                argv[0], s.t_end, static_cast<unsigned long long>(s.steps), s.gateway.arm_cmds, s.gateway.base_cmds,
                s.gateway.stops, s.gateway.corrupt, s.gateway.unknown, s.gateway.implausible, s.gateway.conflicting,
                kModes[static_cast<int>(s.mode)], describe_latch_reasons(s.latch_reason).c_str(),
                s.implausible.empty() ? "" : "; first implausible: ", s.implausible.c_str(),
                s.object.grasped ? "grasped" : "not grasped", s.object.placed ? ", placed" : "");
  }
  return st == Status::kOk ? 0 : 1;
}

}  // namespace wbl::gateway
