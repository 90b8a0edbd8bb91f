#pragma once
/// @file generator.hpp
/// Synthetic human whole-body demonstrations of the paper's pick-and-place (§3.1): the subject walks from the
/// origin to the table, turns, picks the bottle at A with the right hand without stopping, places it at B, and
/// stands. No public recording of this task exists (as of 2026), so the project ships these as its default data.
///
/// Model of a demonstration (all signals are jets, see jet.hpp, so velocities are exact derivatives):
///  * Base (= pelvis shifted back by arm_mount_x along the heading) follows a C2 quintic-Hermite path through
///    keyframes: standing start at (0,0,0), cruise, turn toward the table, the pick pose (paper Fig. 6:
///    (2.872, 0.480, 1.049)) passed while still moving, and a stop pose after the place.
///  * Pelvis = base + arm_mount_x * heading + gait sway (lateral, surge, yaw at the stride frequency, faded in/out
///    with walking).
///  * Wrist: carried in front of the pelvis (the robot's ready-pose EE at the start) with arm swing; a reach that
///    arrives at A at t_pick with the contact velocity (paper: [0.056, 0.164, 0.072] m/s); a lifted transport to B;
///    a short release; a retraction to a rest pose.
///  * Human variability per demonstration: timing (walk start, pick, place, duration), path keyframes, speeds,
///    contact velocity, grasp/place points, stride, and band-limited marker noise (sum of sinusoids, as after the
///    usual mocap low-pass filter) on wrist and pelvis.
/// Deterministic: std::mt19937_64 (its sequence is fixed by the C++ standard) with the project's own uniform and
/// Box-Muller normal (libstdc++'s distributions are not portable), so a seed gives byte-identical CSV files.
#include <cstdint>
#include <vector>

#include "wbl/demos/demo.hpp"
#include "wbl/demos/scene.hpp"

namespace wbl::demos {

struct GeneratorConfig {
  Scene scene;
  int count = 5;                 ///< demonstrations (paper §3.1: 5)
  double sample_rate_hz = 100.0; ///< paper §3.1: 100 Hz (ROS/OptiTrack)
  double t_pick = 20.0;          ///< [s] nominal pick time (brief: 19-21 s)
  double t_pick_sigma = 0.35;    ///< [s], clamped to +-0.8 s
  double place_after_pick = 3.5; ///< [s] nominal t_place - t_pick
  double place_sigma = 0.2;      ///< [s]
  double t_place_min = 23.0;     ///< [s] brief: 23-24 s
  double t_place_max = 24.0;     ///< [s]
  double end_after_place = 2.5;  ///< [s] nominal duration - t_place (duration about 26 s)
  Vec3 contact_velocity{0.056, 0.164, 0.072};  ///< [m/s] paper §3.3.2, frame W
  double contact_velocity_sigma = 0.008;       ///< [m/s] per axis
  BaseVec base_at_pick{2.872, 0.480, 1.049};   ///< [m, m, rad] paper Fig. 6 (mean over demos)
  Vec3 base_at_pick_sigma{0.025, 0.025, 0.03}; ///< [m, m, rad]
  BaseVec base_final{2.90, 0.62, 1.22};        ///< [m, m, rad] stop pose after the place
  double wrist_noise_rms = 0.0004;  ///< [m] per axis
  double pelvis_noise_rms = 0.0015; ///< [m] per axis
  double yaw_noise_rms = 0.004;     ///< [rad]
};

/// Generates config.count demonstrations from `seed`. Same seed and config -> identical output.
[[nodiscard]] std::vector<Demo> generate_demos(std::uint64_t seed, const GeneratorConfig& config = {});

}  // namespace wbl::demos
