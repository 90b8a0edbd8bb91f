#pragma once
/// @file route_overlay.hpp
/// The base's way around a table, laid over the T-KMP reference for one window of reference time.
///
/// Why not via-points: a route corner lies metres from the demonstrated base path, and between such via-points the
/// KMP mean is pulled back to the dense demonstration points (Huang et al., IJRR 2019, eq. 3: every reference point
/// enters with its own small variance), so it rings across the table instead of following the corners. Inside the
/// window the overlay therefore replaces the reference: the base follows the route's polyline (world::BaseRoute)
/// with a minimum-jerk time scaling (Flash & Hogan, J. Neurosci. 1985), its yaw turns in step, and the hand is
/// carried at a base-frame offset interpolated from the one the T-KMP has at the window's start to the goal's,
/// at a carry height over the tables. At both ends the overlay blends with the T-KMP over `blend` of reference
/// time (the same time scaling as weight, its rate in the velocity), and it meets the T-KMP where the T-KMP is
/// pinned: the route starts at the T-KMP's base pose at tau_begin (captured when the window opens) and ends at the
/// goal's base pose, which the goal's settle via-point holds at tau_end. From there the base may be held at the goal's
/// pose until the goal's via time (RouteWindow::tau_hold), the hand following the T-KMP. Outside the window, or
/// without a route, the T-KMP sample passes unchanged.
#include <array>

#include "wbl/config.hpp"
#include "wbl/reference_sample.hpp"
#include "wbl/types.hpp"
#include "wbl/world/base_route.hpp"

namespace wbl::skill {

/// [m] `point` (W) in the frame of a base at `base`: x, y rotated into the base frame, z kept in W (the hand offset
/// a route carries, RouteWindow::goal_hand_offset).
[[nodiscard]] Vec3 hand_offset(const BaseVec& base, const Vec3& point) noexcept;

/// One route window, as the goal policy asks for it.
struct RouteWindow {
  double tau_begin = 0.0;               ///< [s] reference time: the window opens
  double tau_end = 0.0;                 ///< [s] reference time: the base stands at goal_base
  BaseVec goal_base = BaseVec::Zero();  ///< [m, m, rad] W
  /// [m] the hand at tau_end: x, y in the goal base frame, z in W
  Vec3 goal_hand_offset = Vec3::Zero();
  double carry_height = 0.0;  ///< [m] W: lowest hand height while carried (over the highest table top)
  double blend = 1.0;         ///< [s] reference time of each end's blend (at most half the window)
  /// [s] reference time: after tau_end the base stays at goal_base until tau_hold (the goal's via time), then
  /// blends back to the T-KMP over `blend`. Between its settle and via via-points the T-KMP's base follows the
  /// demonstrated base motion around the goal, which swings off a pose the placement moved (kBaseSettleMoved);
  /// the arm then makes the last approach at full stretch. tau_hold <= tau_end: no hold.
  double tau_hold = 0.0;
};

class RouteOverlay {
 public:
  /// No window.
  void clear() noexcept;
  /// A window to open at window.tau_begin (replaces any other). Ignored unless tau_end > tau_begin, all finite.
  void arm(const RouteWindow& window) noexcept;
  [[nodiscard]] bool armed() const noexcept { return armed_; }
  [[nodiscard]] bool active() const noexcept { return active_; }

  /// Opens an armed window once tau reaches tau_begin: `kmp` is the T-KMP sample at that tau, the route is planned
  /// from its base position to the goal's (a straight line when nothing is in the way; no route with at most
  /// kBaseRouteCapacity corners: the window is dropped and the T-KMP stays). Returns true if the window is now
  /// active.
  bool open(double tau, const ReferenceSample& kmp, world::BaseRoutePlanner& planner,
            const world::ObstacleMap& map) noexcept;

  /// The reference at tau: `ref` (the T-KMP sample, d p / d tau velocities) overlaid inside an active window.
  void apply(double tau, ReferenceSample& ref) const noexcept;

  /// From tau_from on, the overlay's weight falls to 0 over `duration` of reference time (the minimum-jerk scaling;
  /// route_overlay_slot.hpp retires a replaced window this way). Ignored unless both finite and duration > 0.
  void fade_out(double tau_from, double duration) noexcept;
  /// True while apply() can still change a sample at some tau >= `tau`: active, before the window's (or hold's)
  /// end, and not yet faded out.
  [[nodiscard]] bool acting(double tau) const noexcept;

 private:
  struct Pose {
    BaseVec base = BaseVec::Zero();
    Vec3 hand = Vec3::Zero();
  };
  [[nodiscard]] Pose route_at(double tau) const noexcept;

  RouteWindow window_{};
  bool armed_ = false;
  bool active_ = false;
  std::array<world::Vec2, kBaseRouteCapacity + 2> points_{};  ///< [m] W: start, corners, goal
  std::array<double, kBaseRouteCapacity + 2> at_{};           ///< [m] path length at each point
  int n_points_ = 0;
  double yaw_begin_ = 0.0;                 ///< [rad] T-KMP yaw at tau_begin
  double turn_ = 0.0;                      ///< [rad] goal yaw - yaw_begin, wrapped to [-pi, pi]
  Vec3 hand_offset_begin_ = Vec3::Zero();  ///< [m] x, y in the base frame at tau_begin, z in W
  double fade_from_ = 0.0;                 ///< [s] reference time the fade-out starts (fade_out())
  double fade_length_ = 0.0;               ///< [s] 0: no fade-out
};

}  // namespace wbl::skill
