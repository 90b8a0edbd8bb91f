#pragma once
/// @file route_overlay_slot.hpp
/// One goal's route window (route_overlay.hpp) and the windows it replaced, so that the reference stays
/// continuous when a person moves the target while the base is on its way.
///
/// Why: an update pins the T-KMP at its anchor (reactive_reference.hpp), not the overlaid reference the robot
/// follows; dropping the active window there would step the reference by the window's whole offset (metres for a
/// base on a route). A replaced window is therefore kept and fades out over kRouteBlend from the update's anchor,
/// and the new window blends in from the reference the old one still shapes (apply() runs the retiring windows
/// first, oldest first, then the current one, which blends from their result), starting its route where that
/// reference has the base. With nothing retiring, every call is the plain RouteOverlay's.
#include <array>
#include <cstdint>

#include "wbl/config.hpp"
#include "wbl/skill/route_overlay.hpp"

namespace wbl::skill {

class RouteOverlaySlot {
 public:
  /// No window, nothing retiring (start of a run).
  void clear() noexcept;
  /// At an update anchored at reference time tau_anchor: the current window, if it still acts then, retires and
  /// fades out over `fade` from tau_anchor; `window` (nullptr: none) becomes the current one, armed.
  void replace(double tau_anchor, const RouteWindow* window, double fade) noexcept;
  /// RouteOverlay::open of the current window, on `kmp` as the retiring windows shape it.
  bool open(double tau, const ReferenceSample& kmp, world::BaseRoutePlanner& planner,
            const world::ObstacleMap& map) noexcept;
  /// The retiring windows (oldest first), then the current one.
  void apply(double tau, ReferenceSample& ref) const noexcept;

  [[nodiscard]] bool armed() const noexcept { return current_.armed(); }
  [[nodiscard]] bool active() const noexcept { return current_.active(); }
  /// Retiring windows dropped while still acting because kRouteRetiringCapacity were fading (a reference step).
  [[nodiscard]] std::uint32_t dropped() const noexcept { return dropped_; }

 private:
  RouteOverlay current_{};
  std::array<RouteOverlay, kRouteRetiringCapacity> retiring_{};  ///< oldest first
  int n_retiring_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace wbl::skill
