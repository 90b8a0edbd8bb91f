#pragma once
/// @file workspace.hpp
/// What the generator knows of the task and the room, all frame W: the demonstrated pick and place points, the
/// learned timing of the shipped model, the skill's obstacle map (world::paper_lab(), the same map the shipped skill
/// file carries) and the Panda's reach with the project's fixed down-pointing hand. The generator only decides
/// where and when a person moves the object and which of those targets a robot could physically serve; whether the
/// skill serves them is what the campaign measures.
#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::campaign {

/// [m] demonstrated pick point A and place point B (host/data/scenarios/reactive_pick_and_place.scn).
inline const Vec3 kPickPointA{3.687, 0.423, 0.93};
inline const Vec3 kPlacePointB{3.73, 0.97, 0.93};
/// [m] the hand TCP at t = 0 with the base at the origin (first row of any shipped run's log.csv).
inline const Vec3 kEeStart{0.694, 0.0, 0.995};

/// The shipped model's learned timing in run time at the skill file's time_rate = 1 (host/data/model/README.md).
struct TaskTiming {
  double t_pick = 19.754;    ///< [s] demonstrated grasp
  double t_place = 23.172;   ///< [s] demonstrated release
  double span_end = 25.34;   ///< [s] end of the T-KMP span: a via time after it is refused by the skill
};

/// The person's pace: the next move waits at least the later of skill::kMinReachLead and the distance at
/// skill::kAutoReachSpeed (wbl/skill/goal_policy.hpp), which is never before the skill's own automatic via time
/// (the skill caps its lead at skill::kMaxReachLead). Used to space the moves so that each target has its time.
[[nodiscard]] double auto_reach_lead(const Vec3& from, const Vec3& to) noexcept;

/// The first table of world::paper_lab() (x 3.40-4.20 m, y -0.30-1.60 m, top 0.723 m).
[[nodiscard]] world::Obstacle lab_table() noexcept;

/// [m] highest hand TCP the robot serves with the hand pointing down, from the default mount: the top of the
/// validated reach shell (world::ArmReach defaults, wbl/world/arm_reach.hpp), 1.312 m. Above it a target is
/// unreachable for this robot: the kinematic bound (mount z + shoulder height + kWristReachBound - hand length =
/// 1.350 m) needs the wrist centre straight above the shoulder, with the hand hanging beside the arm's own upper
/// links; with the hand kept the shell's horizontal_min (0.25 m) off the shoulder axis the bound is 1.331 m, and
/// the last 2 cm below it have the arm within 2 cm of its singular full stretch, where no configuration inside the
/// joint limits is guaranteed (the shell's wrist_max margin). Targets above 1.312 m must be refused up front.
[[nodiscard]] double max_tcp_height() noexcept;

/// True if (x, y) lies over `box` grown by `margin` on every side.
[[nodiscard]] bool over_box(const world::Obstacle& box, double x, double y, double margin) noexcept;

}  // namespace wbl::campaign
