#pragma once
/// @file mapping.hpp
/// Human -> robot mapping (paper §2.2.1, §3.2.1) and event detection on demonstrations.
///
/// Mapping, per sample, all in frame W:
///   EE position  = wrist position;  EE velocity = wrist velocity
///   base yaw     = pelvis yaw, unwrapped (continuous; the first sample is wrapped into (-pi, pi])
///   base x, y    = pelvis x, y - arm_mount_x * (cos yaw, sin yaw)
/// The pelvis maps to the arm base frame R (link0), which sits arm_mount_x = 0.3875 m ahead of the base centre
/// along the heading (MOCA, paper §3.2.1), so the base is the pelvis shifted back along the heading. The CSV files
/// keep the raw human data; this mapping happens only when learning.
#include <string>
#include <vector>

#include "wbl/demos/demo.hpp"
#include "wbl/types.hpp"

namespace wbl::learning {

struct RobotSample {
  double t = 0.0;                  ///< [s]
  Vec3 ee_position = Vec3::Zero(); ///< [m] W
  Vec3 ee_velocity = Vec3::Zero(); ///< [m/s] W
  BaseVec base = BaseVec::Zero();  ///< [m, m, rad] W, yaw unwrapped
};

struct RobotDemo {
  std::string name;
  std::string source;  ///< the demonstration's file ("" if generated), for messages
  std::vector<RobotSample> samples;
};

/// "name (file)" (or just the name for a generated demo), for messages.
[[nodiscard]] std::string demo_label(const RobotDemo& demo);

/// Unwraps an angle sequence in place (jumps > pi become continuous); the first value is wrapped to (-pi, pi].
void unwrap_angles(std::vector<double>& angles);

/// The mapping above; `arm_mount_x` [m].
[[nodiscard]] RobotDemo map_to_robot(const demos::Demo& demo, double arm_mount_x);

/// Pick/place events of one demonstration, detected from the data (no labels needed):
///   t_pick  = sample of closest approach of the EE to A (the hand passes through A without stopping);
///   t_place = arrival at B: the first sample after t_pick within `near_b` of B where the EE velocity averaged over
///             +-50 ms is below `stop_speed` (the hand stops to release; ~0.1 s before it is exactly at rest on
///             the generated smooth decelerations); the closest approach to B if it never stops.
struct DemoEvents {
  int pick_index = -1;
  int place_index = -1;
  double t_pick = 0.0;                  ///< [s]
  double t_place = 0.0;                 ///< [s]
  double pick_distance = 0.0;           ///< [m] |EE - A| at t_pick
  double place_distance = 0.0;          ///< [m] |EE - B| at t_place
  Vec3 contact_velocity = Vec3::Zero(); ///< [m/s] EE velocity at t_pick
  BaseVec base_at_pick = BaseVec::Zero();
  BaseVec base_at_place = BaseVec::Zero();
};

/// Only samples at a finite distance count (a wrist at 1e200 m is at an infinite computed distance); throws
/// std::invalid_argument naming the demo if the demo is empty or no sample is at a finite distance of A.
[[nodiscard]] DemoEvents detect_events(const RobotDemo& demo, const Vec3& pick_a, const Vec3& place_b,
                                       double near_b = 0.03, double stop_speed = 0.02);

}  // namespace wbl::learning
