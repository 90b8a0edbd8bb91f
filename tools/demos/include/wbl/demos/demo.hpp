#pragma once
/// @file demo.hpp
/// One recorded (or generated) human demonstration and its CSV file format (host/data/demos/README.md).
#include <cstddef>
#include <string>
#include <vector>

#include "wbl/types.hpp"

namespace wbl::demos {

/// One 100 Hz sample of raw human data, all in frame W (z up, origin at the start, x toward the table).
struct DemoSample {
  double t = 0.0;                   ///< [s] since the start of the recording
  Vec3 wrist_position = Vec3::Zero();  ///< [m] right wrist, frame W
  Vec3 wrist_velocity = Vec3::Zero();  ///< [m/s] time derivative of wrist_position, frame W
  double pelvis_x = 0.0;            ///< [m] pelvis, frame W
  double pelvis_y = 0.0;            ///< [m] pelvis, frame W
  double pelvis_yaw = 0.0;          ///< [rad] pelvis heading about +z (unwrapped in generated files)
};

/// Ground truth a generator knows (a recording does not): written as `# truth.*` header comments, never read back
/// by the learner (which detects the events from the data).
struct DemoTruth {
  bool valid = false;
  double t_pick = 0.0;                  ///< [s] wrist at A
  double t_place = 0.0;                 ///< [s] wrist at B (start of the release)
  Vec3 contact_velocity = Vec3::Zero(); ///< [m/s] wrist velocity at t_pick, frame W
  BaseVec base_at_pick = BaseVec::Zero(); ///< [m, m, rad] pelvis mapped to the base at t_pick
};

struct Demo {
  std::string name;                 ///< e.g. "demo_01"
  std::string source;               ///< the file it was read from ("" if generated), for messages
  std::vector<std::string> comments;///< extra header comment lines (without the leading "# ")
  std::vector<DemoSample> samples;  ///< strictly increasing t
  DemoTruth truth;
};

/// CSV column names, in the order the writer emits them. The reader maps columns by name (any order, extra columns
/// ignored); the wrist velocity columns are optional (central differences of the position when absent).
inline constexpr const char* kColumnNames[10] = {"t",        "wrist_x",  "wrist_y",  "wrist_z",  "wrist_vx",
                                                 "wrist_vy", "wrist_vz", "pelvis_x", "pelvis_y", "pelvis_yaw"};

/// Limits of what the reader accepts as a demonstration (the workspace and time span are the model's,
/// wbl/model/plausibility.hpp; the rest are about a person, not the robot). Anything outside is refused with the file,
/// line and column, and a guess at the unit where one fits (ms or us timestamps, mm positions, degrees).
namespace demo_limits {
inline constexpr std::size_t kMaxFileBytes = std::size_t{64} << 20;  ///< 64 MiB: 10 min at 1 kHz is ~60 MB of CSV
inline constexpr std::size_t kMaxFiles = 1000;       ///< *.csv files in one demonstration directory
inline constexpr std::size_t kMinSamples = 10;        ///< fewer cannot hold a pick and a place (learn_model)
/// [s] median time step: 0.1 ms (10 kHz) .. 1 s (1 Hz); a step of 10 at 100 Hz is milliseconds, 10000 microseconds.
inline constexpr double kMinMedianStep = 1e-4;
inline constexpr double kMaxMedianStep = 1.0;
/// [m/s] wrist and pelvis speed (velocity columns and position steps): faster than any hand in a pick-and-place; a
/// marker swap, a unit error (mm) or a time-stamp glitch gives more.
inline constexpr double kMaxSpeed = 10.0;
/// [rad/s] pelvis yaw rate (wrap-aware step): two turns per second; a heading in degrees gives 57x the real rate.
inline constexpr double kMaxYawRate = 4.0 * 3.14159265358979323846;
}  // namespace demo_limits

/// Writes `demo` as CSV (header comments + column line + one row per sample, fixed decimals: t 0.001 s, positions
/// and velocities 1e-6, yaw 1e-6 rad). Returns false (with `error` = "<path>: <why>") on any I/O failure.
[[nodiscard]] bool write_demo_csv(const std::string& path, const Demo& demo, std::string* error);

/// Parses demo CSV text (see write_demo_csv and host/data/demos/README.md); `file` names it in messages and becomes
/// Demo::source. False, with "<file>:<line>: <what>" in *error, on: a missing or duplicated column, a partial set of
/// velocity columns, a short row, a non-numeric or non-finite cell, a time that does not increase or does not start
/// at 0, a median time step outside [kMinMedianStep, kMaxMedianStep] (named: milliseconds, microseconds, ...), a
/// time past the model's span, a position outside the workspace or a heading beyond its range, a speed or yaw rate
/// beyond demo_limits, fewer than kMinSamples samples. Handles LF, CRLF and CR-only line ends and a UTF-8 BOM.
[[nodiscard]] bool parse_demo_csv(const std::string& text, const std::string& file, Demo& demo, std::string* error);

/// Reads the regular file `path` (at most demo_limits::kMaxFileBytes; wbl::io::read_file) and parses it.
[[nodiscard]] bool read_demo_csv(const std::string& path, Demo& demo, std::string* error);

/// All `*.csv` files in `dir` (at most demo_limits::kMaxFiles), sorted by file name. False, with a message naming the
/// directory or the file, if the directory cannot be read, has none, or one of them is refused.
[[nodiscard]] bool read_demo_dir(const std::string& dir, std::vector<Demo>& demos, std::string* error);

}  // namespace wbl::demos
