#pragma once
/// @file workspace.hpp
/// Where the controller may send the robot: an axis-aligned box in frame W (z up). The desired EE position
/// (x, y, z) and the desired base position (x, y) of every reference sample must lie in it, bounds inclusive;
/// Controller::step refuses a sample outside it with a safe stop (ControllerFaults::reference_outside_workspace,
/// wbl/control/controller.hpp), and the skill's goal policy refuses a target outside it before planning
/// (GoalRefusal::kOutsideWorkspace, wbl/skill/goal_policy.hpp).
///
/// The default is the model plausibility workspace (wbl/model/plausibility.hpp: |x|, |y| <= kWorkspaceHalfExtent,
/// EE z in [kEeMinZ, kEeMaxZ]), the same bounds parse_model() holds a learned model to. The skill narrows it to its
/// room (skill::skill_workspace, wbl/skill/skill_config.hpp).
#include <cmath>

#include "wbl/model/plausibility.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::control {

/// Axis-aligned box in W [m]. x/y bound the EE and the base, z the EE only (the base moves on the floor).
/// Valid (validate()) when every bound is finite and min < max on every axis.
struct Workspace {
  double x_min = -model::plausible::kWorkspaceHalfExtent;  ///< [m] W
  double x_max = model::plausible::kWorkspaceHalfExtent;   ///< [m] W
  double y_min = -model::plausible::kWorkspaceHalfExtent;  ///< [m] W
  double y_max = model::plausible::kWorkspaceHalfExtent;   ///< [m] W
  double ee_z_min = model::plausible::kEeMinZ;             ///< [m] W, EE height
  double ee_z_max = model::plausible::kEeMaxZ;             ///< [m] W, EE height
};

/// kInvalidConfig unless every bound is finite and x_min < x_max, y_min < y_max, ee_z_min < ee_z_max (an empty or
/// zero-width box would stop the robot on any sample); kOk otherwise.
[[nodiscard]] inline Status validate(const Workspace& w) noexcept {
  const double v[] = {w.x_min, w.x_max, w.y_min, w.y_max, w.ee_z_min, w.ee_z_max};
  for (double b : v) {
    if (!std::isfinite(b)) return Status::kInvalidConfig;
  }
  if (!(w.x_min < w.x_max && w.y_min < w.y_max && w.ee_z_min < w.ee_z_max)) return Status::kInvalidConfig;
  return Status::kOk;
}

/// A base (or any floor) position (x, y) [m] in W inside the box's x/y bounds, inclusive (false for NaN).
[[nodiscard]] constexpr bool contains_xy(const Workspace& w, double x, double y) noexcept {
  return model::plausible::in_range(x, w.x_min, w.x_max) && model::plausible::in_range(y, w.y_min, w.y_max);
}

/// An EE position p [m] in W inside the box, inclusive (false for NaN).
[[nodiscard]] inline bool contains_ee(const Workspace& w, const Vec3& p) noexcept {
  return contains_xy(w, p.x(), p.y()) && model::plausible::in_range(p.z(), w.ee_z_min, w.ee_z_max);
}

/// The intersection of two boxes (may be empty: check with validate()).
[[nodiscard]] constexpr Workspace intersect(const Workspace& a, const Workspace& b) noexcept {
  Workspace r;
  r.x_min = a.x_min > b.x_min ? a.x_min : b.x_min;
  r.x_max = a.x_max < b.x_max ? a.x_max : b.x_max;
  r.y_min = a.y_min > b.y_min ? a.y_min : b.y_min;
  r.y_max = a.y_max < b.y_max ? a.y_max : b.y_max;
  r.ee_z_min = a.ee_z_min > b.ee_z_min ? a.ee_z_min : b.ee_z_min;
  r.ee_z_max = a.ee_z_max < b.ee_z_max ? a.ee_z_max : b.ee_z_max;
  return r;
}

}  // namespace wbl::control
