#pragma once
/// @file gripper_policy.hpp
/// When the gripper closes and opens (the paper's Franka gripper "was preconfigured to close/open at defined
/// positions", §3.3.2): it closes at the pick's via time when the measured EE is within
/// SkillConfig::grasp_tolerance of the pick target (the reference passes the target there, at the contact
/// velocity), or earlier at the closest approach if the EE is within tolerance and already moving away; it opens at
/// the closest approach of the held object's reference point to the place point once it is within
/// release_tolerance. "Moving away" means the distance has risen kClosestApproachHysteresis above its smallest
/// value so far: measured positions carry noise (a CAN link quantises every joint), and a rise at the noise level
/// is not a closest approach. A new object target while holding means the person took the object: the gripper
/// opens. Pure logic on the measured EE position, no I/O.
#include "wbl/types.hpp"

namespace wbl::skill {

struct GripperTick {
  bool closed = false;        ///< command this tick: 1 = close
  bool grasped_now = false;   ///< closed at this tick
  bool released_now = false;  ///< opened at the place point at this tick
};

inline constexpr double kClosestApproachHysteresis = 1e-3;  ///< [m]

class GripperPolicy {
 public:
  void reset(double grasp_tolerance, double release_tolerance) noexcept;
  /// The object goal changed: `pick` true = grasp at `target` at reference time tau_via [s]. Opens the gripper if
  /// it was holding.
  void set_object_goal(bool pick, const Vec3& target, double tau_via) noexcept;
  void set_place_point(const Vec3& place) noexcept { place_ = place; }
  /// One tick at the measured EE position [m, W] and reference time tau [s].
  [[nodiscard]] GripperTick tick(const Vec3& ee, double tau) noexcept;

  [[nodiscard]] bool holding() const noexcept { return holding_; }
  [[nodiscard]] bool placed() const noexcept { return placed_; }
  [[nodiscard]] const Vec3& place_point() const noexcept { return place_; }

 private:
  double grasp_tol_ = 0.02, release_tol_ = 0.03;
  bool pick_active_ = false;
  Vec3 pick_target_ = Vec3::Zero();
  double pick_tau_ = 0.0;
  double min_pick_distance_ = 1e300;  ///< [m] smallest EE-target distance since the goal was set
  Vec3 place_ = Vec3::Zero();
  bool holding_ = false;
  bool placed_ = false;
  Vec3 grasp_offset_ = Vec3::Zero();   ///< [m] object reference point - EE at the grasp
  double min_place_distance_ = 1e300;  ///< [m] smallest object-place distance since the grasp
};

}  // namespace wbl::skill
