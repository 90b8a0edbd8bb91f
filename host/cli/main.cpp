// wbl: the project's command-line program. `wbl <command> [args]`; `wbl --help` lists the commands, `wbl help <command>`
// (or `wbl <command> --help`) shows one command's options, `wbl --version` the project version (CMake's).
#include <cstdio>
#include <cstring>
#include <exception>

#include "commands.hpp"

#ifndef WBL_VERSION
#define WBL_VERSION "unknown"
#endif

namespace {

void usage(std::FILE* f) {
  std::fprintf(f,
               "wbl %s - reactive whole-body loco-manipulation (KMP + HQP) on a simulated mobile manipulator\n\n"
               "usage: wbl <command> [options]\n"
               "       wbl help <command>     the command's options (same as wbl <command> --help, or -h)\n"
               "       wbl --version          the version\n\ncommands:\n",
               WBL_VERSION);
  for (int i = 0; i < wbl::cli::kCommandCount; ++i) {
    std::fprintf(f, "  %-10s %s\n", wbl::cli::kCommands[i].name, wbl::cli::kCommands[i].summary);
  }
  std::fprintf(f, "\n%s\nmain job: wbl run reactive_pick_and_place   (or tools/run.sh)\n", wbl::cli::kExitStatusHelp);
}

const wbl::cli::Command* find(const char* name) {
  for (int i = 0; i < wbl::cli::kCommandCount; ++i) {
    if (std::strcmp(name, wbl::cli::kCommands[i].name) == 0) return &wbl::cli::kCommands[i];
  }
  return nullptr;
}

}  // namespace

namespace {

int dispatch(int argc, char** argv) {
  using namespace wbl::cli;
  if (argc < 2) {
    usage(stderr);
    return kExitUsage;
  }
  const char* a = argv[1];
  if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0 || (std::strcmp(a, "help") == 0 && argc == 2)) {
    usage(stdout);
    return kExitPass;
  }
  if (std::strcmp(a, "--version") == 0 || std::strcmp(a, "-V") == 0) {
    std::printf("wbl %s\n", WBL_VERSION);
    return kExitPass;
  }
  if (std::strcmp(a, "help") == 0) {  // wbl help <command>: the command's own --help
    const Command* c = argc == 3 ? find(argv[2]) : nullptr;
    if (c == nullptr) {
      std::fprintf(stderr, "wbl help: name one command ('%s' is none)\n\n", argv[2]);
      usage(stderr);
      return kExitUsage;
    }
    char help[] = "--help";
    char* args[] = {argv[2], help, nullptr};
    return c->run(2, args);
  }
  if (const Command* c = find(a)) return c->run(argc - 1, argv + 1);
  std::fprintf(stderr, "wbl: unknown command '%s'\n\n", a);
  usage(stderr);
  return kExitUsage;
}

}  // namespace

/// Every command runs behind one catch: an exception (a bug, or the C++ library refusing something the checks
/// missed) is reported with the command's name and exit status 3, never an abort.
int main(int argc, char** argv) {
  try {
    return dispatch(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wbl %s: internal error: %s\n", argc > 1 ? argv[1] : "", e.what());
  } catch (...) {
    std::fprintf(stderr, "wbl %s: internal error (unknown exception)\n", argc > 1 ? argv[1] : "");
  }
  return wbl::cli::kExitInternal;
}
