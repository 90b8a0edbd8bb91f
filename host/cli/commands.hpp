#pragma once
/// @file commands.hpp
/// Subcommands of the `wbl` program. Each is `int main_like(int argc, char** argv)` with argv[0] = the subcommand
/// name. To add one: write host/cli/cmd_<name>.cpp defining it, declare it here, add one line to commands.cpp.
/// Extra libraries: a host/cli/<anything>.cmake file is included by host/cli/CMakeLists.txt.
#include <string>

namespace wbl::cli {

/// Exit status of `wbl` and of every command (documented in `wbl --help` and README).
enum ExitCode : int {
  kExitPass = 0,          ///< done; for commands that check something (run, scenarios): every check passed
  kExitChecksFailed = 1,  ///< the command ran to the end but a check failed (a target missed, an invalid file listed)
  kExitUsage = 2,         ///< usage or input error: unknown option, missing argument, unreadable or invalid input
  kExitInternal = 3,      ///< an exception reached main (a bug): reported on stderr, never an abort
};
inline constexpr const char* kExitStatusHelp =
    "exit status: 0 = passed, 1 = checks failed (the run or listing completed), 2 = usage or input error,\n"
    "3 = internal error (reported)\n";

struct Command {
  const char* name;     ///< subcommand word
  const char* summary;  ///< one line for `wbl --help`
  int (*run)(int argc, char** argv);
};

/// The dispatch table (commands.cpp) and its length.
extern const Command kCommands[];
extern const int kCommandCount;

int cmd_run(int argc, char** argv);
int cmd_scenarios(int argc, char** argv);
int cmd_gateway(int argc, char** argv);
int cmd_bench(int argc, char** argv);
int cmd_skill(int argc, char** argv);
int cmd_campaign(int argc, char** argv);

/// Folder of the shipped scenarios (host/data/scenarios, found from the working directory or the source tree).
[[nodiscard]] std::string scenarios_dir();
/// A scenario argument: a path, or the name of a shipped scenario ("reactive_reaching").
[[nodiscard]] std::string resolve_scenario(const std::string& arg);

}  // namespace wbl::cli
