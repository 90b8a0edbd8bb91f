#pragma once
/// @file row_writer.hpp
/// One log row from one tick of the skill, for the simulator's runner and the robot runner alike. What the row says
/// about the robot comes from a PlantView: the simulator's ground truth in simulation, the measured state (forward
/// kinematics of the joint state, odometry) on the robot.
#include <cstdint>

#include "wbl/kinematics/whole_body.hpp"
#include "wbl/sim/run/tick_log.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::sim::run {

struct PlantView {
  Vec3 ee = Vec3::Zero();               ///< [m] EE (hand TCP) position, W
  Vec3 ee_velocity = Vec3::Zero();      ///< [m/s] W
  BaseVec base_pose = BaseVec::Zero();  ///< [m, m, rad] W
  BaseVec base_rates = BaseVec::Zero(); ///< [m/s, m/s, rad/s] W
  Vec3 object = Vec3::Zero();           ///< [m] object (or its last observed) position, W
  bool grasped = false;
  std::uint32_t object_sequence = 0;
  double shaped_vx = 0.0, shaped_vy = 0.0, shaped_wz = 0.0;  ///< base twist after the base's command shaping, B
  int shaper_faults = 0;                ///< bit0 watchdog, bit1 speed limited, bit2 accel limited
  double clearance = 0.0;               ///< [m] base-obstacle clearance (NaN = unknown)
};

/// The measured view (robot): EE and its velocity by the project's kinematics at the measured q and dq, the
/// odometry pose and rates; `object` and `holding` from perception and the skill.
[[nodiscard]] PlantView measured_view(const kinematics::MountConfig& mount, const skill::SkillInput& in,
                                      const Vec3& object, std::uint32_t object_sequence, bool holding) noexcept;

/// Fills every column except `touching` (known after the plant step).
void fill_row(TickRow& r, double t, const kinematics::MountConfig& mount, const skill::SkillInput& in,
              const skill::SkillOutput& out, const PlantView& plant) noexcept;

}  // namespace wbl::sim::run
