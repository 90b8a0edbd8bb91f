#pragma once
/// @file base_placement.hpp
/// Where the base should stand for an EE target: the M-KMP's base pose (paper §2.2.2, eq. 3) is the preference,
/// and the answer is the nearest pose, in the metric
///     |pose - preference|^2 = (x - x_p)^2 + (y - y_p)^2 + (yaw_weight * wrap(yaw - yaw_p))^2,
/// whose footprint clears every obstacle by `clearance` and from which the target is inside the arm's reach shell
/// (arm_reach.hpp) and not over the robot's own footprint. This is base placement as an optimisation over
/// collision-free poses near a preference (Vahrenkamp, Asfour, Dillmann, ICRA 2013, use an inverse reachability
/// map for the same choice; here the reach shell is a closed-form annulus, so no map is stored).
///
/// Method. At a fixed yaw every constraint is planar in the base position: the reach shell is an annular sector
/// around the point below link7 (shifted by the rotated mount offset), and each obstacle is the Minkowski sum of its
/// footprint and the base footprint grown by the clearance. The nearest point of that set is found exactly from a
/// finite list of candidates (feet on, and crossings of, the boundary pieces). Yaw is searched on a grid of
/// `yaw_step` outward from the preferred yaw; the search stops as soon as the yaw term alone costs more than the
/// best pose found (so a preference that is already feasible costs one planar test), and the best grid yaw is then
/// refined by halving steps. Work is bounded by max_yaw_steps and refine_steps; no allocation.
///
/// Cost (callgrind, x86-64 release build, defaults): a feasible preference 12 k instructions; the paper's grasp
/// (moved 3 mm) 0.14 M; a preference inside the paper's table (moved 0.66 m) 1.4 M; a refusal deep in a table
/// 1.1 M; 200 random scenes (preferences 0.2-1.2 m from the target, any yaw) median 0.6 M, 90th percentile 3.3 M,
/// max 9.5 M. Once per target change, where the tick has the room (not every tick).
///
/// A pose on a constraint's boundary is returned as such; feasible() accepts it (kGeometryTolerance).
#include <array>
#include <cstdint>

#include "wbl/kinematics/whole_body.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"
#include "wbl/world/arm_reach.hpp"
#include "wbl/world/detail/nearest_free_point.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::world {

/// Why no pose (place) or this pose (feasible) will do. place() can return the first six.
enum class PlacementReason : std::uint8_t {
  kNone = 0,             ///< feasible
  kTargetInObstacle,     ///< the target is inside an obstacle or within target_clearance of it
  kTargetBelowTableTop,  ///< the target is over a table, below its top + target_clearance
  kTargetTooHigh,        ///< link7 would be higher above the shoulder than any base pose can reach
  kTargetTooLow,         ///< link7 would be more than reach.drop_max below the shoulder
  kNoClearPose,          ///< every pose within reach puts the footprint into an obstacle's clearance
  kOutOfReach,           ///< (feasible) wrist distance > reach.wrist_max from this pose
  kTooNear,              ///< (feasible) too close to the shoulder (reach.wrist_min, reach.horizontal_min)
  kNotInFront,           ///< (feasible) bearing outside reach.cone
  kTargetOverBase,       ///< (feasible) the target is over the robot's own footprint (+ self_clearance)
  kFootprintCollision,   ///< (feasible) the footprint is closer than clearance to obstacle `obstacle`
  kBeyondAWall,          ///< the target, or the only clear base pose for it, lies beyond a wall of the room
  kNoRoute,              ///< no base route with at most kBaseRouteCapacity corners leads to the clear pose in time
};

[[nodiscard]] constexpr const char* to_string(PlacementReason r) noexcept {
  switch (r) {
    case PlacementReason::kNone: return "feasible";
    case PlacementReason::kTargetInObstacle: return "target inside an obstacle";
    case PlacementReason::kTargetBelowTableTop: return "target below a table top";
    case PlacementReason::kTargetTooHigh: return "target too high for the arm";
    case PlacementReason::kTargetTooLow: return "target too low for the arm";
    case PlacementReason::kNoClearPose: return "target out of reach from every clear base pose";
    case PlacementReason::kOutOfReach: return "target out of reach from this pose";
    case PlacementReason::kTooNear: return "target too close to the shoulder";
    case PlacementReason::kNotInFront: return "target not in front of the arm";
    case PlacementReason::kTargetOverBase: return "target over the robot's own base";
    case PlacementReason::kFootprintCollision: return "base footprint too close to an obstacle";
    case PlacementReason::kBeyondAWall: return "target beyond a wall of the room";
    case PlacementReason::kNoRoute: return "no base route around the obstacles to the target";
  }
  return "unknown";
}

struct BasePlacementConfig {
  Footprint footprint{};
  kinematics::MountConfig mount{};
  /// Fixed hand TCP orientation in W (the controller's ee_rotation); its z axis (the hand axis) must point down
  /// to within 1e-3 rad, which makes the reach region the same annulus for every base yaw.
  Mat3 hand_rotation = ready_hand_rotation();
  ArmReach reach{};
  double clearance = 0.10;                 ///< [m] footprint to every obstacle, in [0, 2]
  double target_clearance = 0.02;          ///< [m] target (hand TCP) to every obstacle surface, in [0, 1]
  double self_clearance = 0.02;            ///< [m] target horizontally outside the robot's own footprint, in [0, 1]
  double yaw_weight = 0.5;                 ///< [m/rad] metric weight of yaw against position, in (0, 100]
  double yaw_step = 0.017453292519943295;  ///< [rad] yaw grid spacing (1 deg), in [1e-4, pi/4]
  int max_yaw_steps = 180;                 ///< grid yaws tried on each side of the preference, in [1, 100000]
  int refine_steps = 8;                    ///< halvings of the yaw step around the best grid yaw, in [0, 40]

  /// The hand TCP orientation at the libfranka ready pose with base yaw 0 (pointing down).
  [[nodiscard]] static Mat3 ready_hand_rotation() noexcept;
};

struct PlacementResult {
  /// [m, m, rad] W: the placed pose (place; its yaw is the preference's plus an offset in [-pi, pi], not wrapped)
  /// or the tested pose (feasible)
  BaseVec pose = BaseVec::Zero();
  PlacementReason reason = PlacementReason::kNone;
  int obstacle = -1;       ///< map index behind kTargetInObstacle / kTargetBelowTableTop / kFootprintCollision
  double distance = 0.0;   ///< [m] metric distance of `pose` from the preference (place)
  double clearance = 0.0;  ///< [m] smallest footprint distance to an obstacle at `pose` (1e300: empty map)
  ReachGeometry reach{};   ///< reach quantities at `pose`
  int planar_solves = 0;   ///< fixed-yaw subproblems solved (place)
};

/// Placement of the base for one target at a time. Holds its configuration and scratch (about 50 kB): give it
/// static storage on small targets. Not thread-safe.
class BasePlacement {
 public:
  /// kInvalidConfig (previous configuration kept) unless footprint, mount and reach validate, hand_rotation is a
  /// rotation with its z axis down, and every number is in its range.
  [[nodiscard]] Status configure(const BasePlacementConfig& config) noexcept;
  [[nodiscard]] bool configured() const noexcept { return configured_; }
  [[nodiscard]] const BasePlacementConfig& config() const noexcept { return config_; }

  /// The nearest feasible pose to `preference` for `target` (hand TCP, W). kOk: result.pose is feasible.
  /// kOutOfDomain: no such pose, result.reason says why (one of the first six reasons), result.pose = preference.
  /// kInvalidArgument (non-finite input, invalid map) and kNotInitialized leave `result` untouched.
  [[nodiscard]] Status place(const BaseVec& preference, const Vec3& target, const ObstacleMap& map,
                             PlacementResult& result) noexcept;

  /// Checks one pose with the same rules. kOk if feasible; kOutOfDomain with the first failing reason (target
  /// checks, then reach, then the own footprint, then obstacle clearance) otherwise. Errors as place().
  [[nodiscard]] Status feasible(const BaseVec& pose, const Vec3& target, const ObstacleMap& map,
                                PlacementResult& result) const noexcept;

 private:
  /// The reasons that depend on the target alone (obstacles, shell height); kNone if none applies.
  [[nodiscard]] PlacementReason target_reason(const Vec3& target, const ObstacleMap& map, int& obstacle) const noexcept;
  /// Nearest free base position at `yaw` cheaper than bound2 (squared metres); true and `best` if found.
  [[nodiscard]] bool solve_at_yaw(double yaw, const Vec3& link7, const Vec3& target, const ObstacleMap& map,
                                  double bound2, Vec2& best, double& best2) noexcept;

  BasePlacementConfig config_{};
  bool configured_ = false;
  bool self_constraint_ = false;  ///< the own footprint can cover a target inside the reach shell
  double cone_cos_ = 0.0;         ///< cos, sin of reach.cone
  double cone_sin_ = 1.0;
  // Per-call scratch.
  double rho_lo_ = 0.0;  ///< [m] sector radii: link7 from the shoulder's vertical axis
  double rho_hi_ = 0.0;
  Vec2 p0_ = Vec2::Zero();  ///< [m] preferred base position
  std::array<planar::Polygon, planar::FreePointProblem::kPolygonCapacity> polygons_{};
  planar::FreePointProblem problem_{};
  planar::FreePointWorkspace ws_{};
};

}  // namespace wbl::world
