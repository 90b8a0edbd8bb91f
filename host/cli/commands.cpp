// The `wbl` dispatch table: one line per subcommand (keep it in this one small file).
#include "commands.hpp"

namespace wbl::cli {

const Command kCommands[] = {
    {"run", "run a scenario in simulation: wbl run <scenario> [--model FILE] [--out DIR] [--quiet]", cmd_run},
    {"scenarios", "list the shipped scenarios", cmd_scenarios},
    {"campaign", "seeded random scenarios, run and tallied: wbl campaign --seed S --n N [--family F] [--jobs J]", cmd_campaign},
    {"skill", "the skill configuration file: wbl skill keys | show FILE | write OUT [key=value ...]", cmd_skill},
    {"bench", "timing on this machine: tick p50/p99/p99.9/max, HQP vs ALGLIB, KMP update, sim speed", cmd_bench},
    {"gateway", "gateway emulator on a CAN interface: wbl gateway --iface vcan0 [--lockstep] [--scenario S]", cmd_gateway},
};
const int kCommandCount = static_cast<int>(sizeof(kCommands) / sizeof(kCommands[0]));

}  // namespace wbl::cli
