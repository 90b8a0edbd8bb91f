#pragma once
/// @file log_mcap.hpp
/// The run's log as an MCAP file (log.mcap beside log.csv) for Foxglove and PlotJuggler: typed channels, JSON
/// messages with a JSON Schema each, log time = simulation time (ns since the start of the run).
///   /wbl/reference   every tick: x_d, xd_d, q_b,d (W) and x_d in the arm frame R of q_b,d
///   /wbl/state       every tick: measured EE (W and R), base pose and rates, arm q and dq, object, clearance
///   /wbl/command     every tick: base twist (B) as commanded and after shaping, arm q*, dq*, tau
///   /wbl/hqp         every tick: HQP outcome and iterations
///   /wbl/kmp/update  each tick on which Algorithm 1 ran (set_goal): status, target sequence and, for a human move
///                    or the place goal, the goal event (target, via time, M-KMP base pose, reference jump)
///   /wbl/faults      on the first tick and whenever it changes: controller mode and fault flags, shaper flags
/// The numbers are the log.csv values (9 significant digits; a non-finite value is null).
#include <string>

#include "wbl/sim/run/run_record.hpp"

namespace wbl::sim::run {

/// Writes `path` from a finished run (needs RunOptions::keep_log). false + *error on I/O failure.
[[nodiscard]] bool write_log_mcap(const RunRecord& run, const std::string& path, std::string* error);

}  // namespace wbl::sim::run
