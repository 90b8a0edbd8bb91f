#include "wbl/skill/route_overlay_slot.hpp"

#include "wbl/index.hpp"

namespace wbl::skill {

void RouteOverlaySlot::clear() noexcept {
  current_.clear();
  for (RouteOverlay& r : retiring_) r.clear();
  n_retiring_ = 0;
}

void RouteOverlaySlot::replace(double tau_anchor, const RouteWindow* window, double fade) noexcept {
  // Windows that no longer act at the anchor leave (order kept).
  int kept = 0;
  for (int i = 0; i < n_retiring_; ++i) {
    if (retiring_[to_index(i)].acting(tau_anchor)) retiring_[to_index(kept++)] = retiring_[to_index(i)];
  }
  n_retiring_ = kept;
  if (current_.acting(tau_anchor)) {
    if (n_retiring_ == kRouteRetiringCapacity) {  // full: the oldest goes (its remaining offset is a step)
      for (int i = 1; i < n_retiring_; ++i) retiring_[to_index(i - 1)] = retiring_[to_index(i)];
      --n_retiring_;
      ++dropped_;
    }
    RouteOverlay& r = retiring_[to_index(n_retiring_++)];
    r = current_;
    r.fade_out(tau_anchor, fade);
  }
  if (window != nullptr) {
    current_.arm(*window);
  } else {
    current_.clear();
  }
}

bool RouteOverlaySlot::open(double tau, const ReferenceSample& kmp, world::BaseRoutePlanner& planner,
                            const world::ObstacleMap& map) noexcept {
  if (n_retiring_ == 0) return current_.open(tau, kmp, planner, map);
  ReferenceSample shaped = kmp;
  for (int i = 0; i < n_retiring_; ++i) retiring_[to_index(i)].apply(tau, shaped);
  return current_.open(tau, shaped, planner, map);
}

void RouteOverlaySlot::apply(double tau, ReferenceSample& ref) const noexcept {
  for (int i = 0; i < n_retiring_; ++i) retiring_[to_index(i)].apply(tau, ref);
  current_.apply(tau, ref);
}

}  // namespace wbl::skill
