#pragma once
/// @file base_route.hpp
/// A floor path for the base from where it stands to a placed pose, around the tables: the placement
/// (base_placement.hpp) says where the base should stand, this says how it gets there when the straight line would
/// take it through a table (a target at the far edge, or the place point back on the near side after a pick there).
///
/// Method: the shortest path in the visibility graph of the grown obstacles' corners (Lozano-Perez & Wesley, CACM
/// 1979), with at most kBaseRouteCapacity corners. The base centre is kept `pass_radius` from every box (tables and
/// walls): half the footprint width plus half the clearance, so that a base that stands clear of a table (the
/// placement keeps its footprint `clearance` away) can leave it sideways. Corner nodes sit `corner_radius` out from
/// each table corner along both axes: the footprint's circumradius plus the clearance, so that the base turns at a
/// corner with any yaw. A segment's end that already lies nearer a box than pass_radius (a base pressed against a
/// table) is held only to not going nearer that box than it is. Boxes are tested as axis-aligned rectangles grown by
/// the radius (square corners: conservative), by slab clipping; the hop-bounded shortest path is exact over the
/// nodes (Bellman-Ford over at most kBaseRouteCapacity + 1 edges). Bounded work (about 66 nodes for a full map), no
/// allocation: the planner holds its scratch.
#include <array>

#include "wbl/config.hpp"
#include "wbl/status.hpp"
#include "wbl/world/distance.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::world {

struct BaseRouteConfig {
  Footprint footprint{};
  double clearance = 0.10;  ///< [m] as BasePlacementConfig::clearance, in [0, 2]
};

/// The corners of one route, in travel order (frame W, x-y); count 0: the straight line is clear.
struct BaseRoute {
  BaseRoute() noexcept {
    for (Vec2& c : corners) c.setZero();
  }
  std::array<Vec2, kBaseRouteCapacity> corners;  ///< [m] W
  int count = 0;
  double length = 0.0;  ///< [m] from -> corners -> to
};

class BaseRoutePlanner {
 public:
  /// kInvalidConfig (previous configuration kept) unless the footprint validates and clearance is in range.
  [[nodiscard]] Status configure(const BaseRouteConfig& config) noexcept;
  [[nodiscard]] bool configured() const noexcept { return configured_; }
  [[nodiscard]] double pass_radius() const noexcept { return pass_radius_; }
  [[nodiscard]] double corner_radius() const noexcept { return corner_radius_; }

  /// The shortest route from `from` to `to` [m, W] that keeps the base centre pass_radius() from every box of
  /// `map`. kOk: `route` holds it. kOutOfDomain: no route with at most kBaseRouteCapacity corners (route.count =
  /// -1). kInvalidArgument (non-finite point, invalid map), kNotInitialized: `route` untouched.
  [[nodiscard]] Status plan(const Vec2& from, const Vec2& to, const ObstacleMap& map, BaseRoute& route) noexcept;

  /// true if the segment a-b keeps the base centre clear of every box of `map` (the rule of plan(), with the
  /// relaxation for ends already near a box).
  [[nodiscard]] bool clear(const Vec2& a, const Vec2& b, const ObstacleMap& map) const noexcept;

 private:
  static constexpr int kNodeCapacity = 2 + 4 * kObstacleCapacity;
  static constexpr int kHops = kBaseRouteCapacity + 1;

  [[nodiscard]] bool visible(int a, int b, const ObstacleMap& map) noexcept;

  BaseRouteConfig config_{};
  bool configured_ = false;
  double pass_radius_ = 0.0;    ///< [m]
  double corner_radius_ = 0.0;  ///< [m]
  // Per-call scratch.
  std::array<Vec2, kNodeCapacity> nodes_{};
  int n_nodes_ = 0;
  std::array<signed char, kNodeCapacity * kNodeCapacity> visible_{};  ///< -1 unknown, 0 blocked, 1 clear
  std::array<std::array<double, kNodeCapacity>, kHops + 1> cost_{};
  std::array<std::array<int, kNodeCapacity>, kHops + 1> parent_{};
};

}  // namespace wbl::world
