#pragma once
/// @file scene.hpp
/// The demonstration scene of the paper's pick-and-place (§3.1) and the robot geometry the demos must respect
/// (team brief "Shared robot/world conventions"). Host tools only (demo generator, learning, their tests).
#include "wbl/types.hpp"

namespace wbl::demos {

/// Table, pick/place points and the robot geometry used to keep the demos feasible for MOCA. Frame W: z up, origin
/// at the start, x toward the table.
struct Scene {
  // Table: axis-aligned box in W.
  double table_x_min = 3.40;  ///< [m]
  double table_x_max = 4.20;  ///< [m]
  double table_y_min = -0.30; ///< [m]
  double table_y_max = 1.60;  ///< [m]
  double table_top_z = 0.723; ///< [m]
  Vec3 pick_a{3.687, 0.423, 0.93};  ///< [m] bottle at A, at the grasp height (object reference point), frame W
  Vec3 place_b{3.73, 0.97, 0.93};   ///< [m] place point B at the grasp height, frame W
  // Robot geometry (MOCA): arm link0 frame R at (arm_mount_x, 0, arm_mount_z) in B, axes parallel to B.
  double arm_mount_x = 0.3875;   ///< [m] paper §3.2.1: pelvis -> R, base = pelvis shifted back along the heading
  double arm_mount_z = 0.508;    ///< [m] an estimate of the MOCA mount
  double shoulder_height = 0.333;///< [m] joint-2 origin above link0 (Franka FCI docs, DH d1)
  double arm_reach = 0.855;      ///< [m] max shoulder -> EE distance used for feasibility (datasheet reach)
  double footprint_length = 0.72;///< [m] base footprint along x_B, centred on the base origin
  double footprint_width = 0.58; ///< [m] base footprint along y_B
};

/// Shoulder (joint-2 origin) in W for base pose (x, y, yaw) [m, m, rad].
[[nodiscard]] Vec3 shoulder_position(const Scene& scene, const BaseVec& base) noexcept;

/// Shoulder -> point distance [m]; the point is reachable when this is <= scene.arm_reach.
[[nodiscard]] double shoulder_distance(const Scene& scene, const BaseVec& base, const Vec3& point) noexcept;

/// Signed clearance [m] between the base footprint rectangle at `base` and the table rectangle in the x-y plane:
/// the exact Euclidean distance when they are apart, minus the SAT penetration depth when they overlap.
[[nodiscard]] double table_clearance(const Scene& scene, const BaseVec& base) noexcept;

}  // namespace wbl::demos
