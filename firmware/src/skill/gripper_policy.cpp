#include "wbl/skill/gripper_policy.hpp"

namespace wbl::skill {

void GripperPolicy::reset(double grasp_tolerance, double release_tolerance) noexcept {
  *this = GripperPolicy{};
  grasp_tol_ = grasp_tolerance;
  release_tol_ = release_tolerance;
}

void GripperPolicy::set_object_goal(bool pick, const Vec3& target, double tau_via) noexcept {
  pick_active_ = pick;
  pick_target_ = target;
  pick_tau_ = tau_via;
  min_pick_distance_ = 1e300;
  holding_ = false;  // the object moved: if it was in the hand, the person took it
  placed_ = false;
  min_place_distance_ = 1e300;
}

GripperTick GripperPolicy::tick(const Vec3& ee, double tau) noexcept {
  GripperTick t{};
  if (holding_) {
    const double d = (ee + grasp_offset_ - place_).norm();
    if (d < release_tol_ && d > min_place_distance_ + kClosestApproachHysteresis) {
      holding_ = false;
      placed_ = true;
      pick_active_ = false;
      t.released_now = true;
    }
    if (d < min_place_distance_) min_place_distance_ = d;
  } else if (pick_active_ && !placed_) {
    const double d = (ee - pick_target_).norm();
    if (d < grasp_tol_ && (tau >= pick_tau_ || d > min_pick_distance_ + kClosestApproachHysteresis)) {
      holding_ = true;
      grasp_offset_ = pick_target_ - ee;
      min_place_distance_ = 1e300;
      t.grasped_now = true;
    }
    if (d < min_pick_distance_) min_pick_distance_ = d;
  }
  t.closed = holding_;
  return t;
}

}  // namespace wbl::skill
