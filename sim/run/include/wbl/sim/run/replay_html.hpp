#pragma once
/// @file replay_html.hpp
/// The run as a page to watch (replay.html): one self-contained file (inline script, style and data; it loads
/// nothing) that shows the robot moving in a top-down and a 3-D orbit view: the base footprint, the Panda as its
/// links (the project's forward kinematics, firmware kinematics::arm_frames, evaluated here per shown frame), the
/// table and walls, the object, the target moves, the reference and actual EE paths. A timeline with play/pause,
/// speed and the events (moves, grasp, release, safe stops) as marks, and the values at the cursor (EE error, base
/// pose, HQP iterations). Frames are the log decimated to kReplayFramePeriod (about 0.5 MB for a 31 s run).
/// The page's script and style are src/replay/replay.js and replay.css, embedded at build time.
#include <string>

#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/run_record.hpp"

namespace wbl::sim::run {

inline constexpr double kReplayFramePeriod = 0.02;  ///< [s] one shown frame per 20 ms of simulated time

/// Writes `path` from a finished run (needs RunOptions::keep_log). false + *error on I/O failure.
[[nodiscard]] bool write_replay_html(const RunRecord& run, const Summary& summary, const std::string& path,
                                     std::string* error);

}  // namespace wbl::sim::run
