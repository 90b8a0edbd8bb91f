#include "wbl/skill/route_overlay.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/index.hpp"
#include "wbl/kinematics/panda.hpp"

namespace wbl::skill {
namespace {

constexpr double kTwoPi = 2.0 * kinematics::panda::kPi;

// Minimum-jerk scaling h(u) = 10u^3 - 15u^4 + 6u^5 on [0, 1] and its derivative.
[[nodiscard]] double scaling(double u) noexcept {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}
[[nodiscard]] double scaling_rate(double u) noexcept {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 30.0 * u * u * (1.0 - u) * (1.0 - u);
}

}  // namespace

Vec3 hand_offset(const BaseVec& b, const Vec3& p) noexcept {
  const double c = std::cos(b.z()), s = std::sin(b.z());
  const double dx = p.x() - b.x(), dy = p.y() - b.y();
  return Vec3(c * dx + s * dy, -s * dx + c * dy, p.z());
}

void RouteOverlay::clear() noexcept {
  armed_ = false;
  active_ = false;
  n_points_ = 0;
  fade_from_ = 0.0;
  fade_length_ = 0.0;
}

void RouteOverlay::fade_out(double tau_from, double duration) noexcept {
  if (!std::isfinite(tau_from) || !std::isfinite(duration) || !(duration > 0.0)) return;
  fade_from_ = tau_from;
  fade_length_ = duration;
}

bool RouteOverlay::acting(double tau) const noexcept {
  if (!active_) return false;
  const double end = window_.tau_hold > window_.tau_end ? window_.tau_hold + window_.blend : window_.tau_end;
  if (!(tau < end)) return false;
  return !(fade_length_ > 0.0) || tau < fade_from_ + fade_length_;
}

void RouteOverlay::arm(const RouteWindow& window) noexcept {
  clear();
  const bool finite = std::isfinite(window.tau_begin) && std::isfinite(window.tau_end) &&
                      window.goal_base.allFinite() && window.goal_hand_offset.allFinite() &&
                      std::isfinite(window.carry_height) && std::isfinite(window.blend) && window.blend >= 0.0 &&
                      std::isfinite(window.tau_hold);
  if (!finite || !(window.tau_end > window.tau_begin)) return;
  window_ = window;
  window_.blend = std::min(window.blend, 0.5 * (window.tau_end - window.tau_begin));
  armed_ = true;
}

bool RouteOverlay::open(double tau, const ReferenceSample& kmp, world::BaseRoutePlanner& planner,
                        const world::ObstacleMap& map) noexcept {
  if (!armed_ || active_ || !(tau >= window_.tau_begin)) return active_;
  armed_ = false;
  if (!(tau < window_.tau_end) || !kmp.base_pose.allFinite() || !kmp.ee_position.allFinite()) return false;
  world::BaseRoute route;
  const world::Vec2 start = kmp.base_pose.head<2>(), goal = window_.goal_base.head<2>();
  if (planner.plan(start, goal, map, route) != Status::kOk) return false;
  // The window opens now: the remaining time carries the whole route.
  window_.tau_begin = tau;
  window_.blend = std::min(window_.blend, 0.5 * (window_.tau_end - window_.tau_begin));
  points_[0] = start;
  at_[0] = 0.0;
  n_points_ = 1;
  for (int k = 0; k < route.count; ++k) {
    points_[to_index(n_points_)] = route.corners[to_index(k)];
    at_[to_index(n_points_)] =
        at_[to_index(n_points_ - 1)] + (points_[to_index(n_points_)] - points_[to_index(n_points_ - 1)]).norm();
    ++n_points_;
  }
  points_[to_index(n_points_)] = goal;
  at_[to_index(n_points_)] = at_[to_index(n_points_ - 1)] + (goal - points_[to_index(n_points_ - 1)]).norm();
  ++n_points_;
  yaw_begin_ = kmp.base_pose.z();
  turn_ = std::remainder(window_.goal_base.z() - yaw_begin_, kTwoPi);
  hand_offset_begin_ = hand_offset(kmp.base_pose, kmp.ee_position);
  active_ = true;
  return true;
}

RouteOverlay::Pose RouteOverlay::route_at(double tau) const noexcept {
  const double f = scaling((tau - window_.tau_begin) / (window_.tau_end - window_.tau_begin));
  const double s = f * at_[to_index(n_points_ - 1)];
  int k = 0;
  while (k + 2 < n_points_ && s > at_[to_index(k + 1)]) ++k;
  const double seg = at_[to_index(k + 1)] - at_[to_index(k)];
  const double g = seg > 0.0 ? std::clamp((s - at_[to_index(k)]) / seg, 0.0, 1.0) : 1.0;
  const world::Vec2 xy = (1.0 - g) * points_[to_index(k)] + g * points_[to_index(k + 1)];
  Pose p;
  p.base = BaseVec(xy.x(), xy.y(), yaw_begin_ + turn_ * f);
  const Vec3 off = (1.0 - f) * hand_offset_begin_ + f * window_.goal_hand_offset;
  const double c = std::cos(p.base.z()), sn = std::sin(p.base.z());
  p.hand = Vec3(xy.x() + c * off.x() - sn * off.y(), xy.y() + sn * off.x() + c * off.y(),
                std::max(window_.carry_height, off.z()));
  return p;
}

void RouteOverlay::apply(double tau, ReferenceSample& ref) const noexcept {
  if (!active_ || !(tau > window_.tau_begin)) return;
  // Fade-out factor (fade_out()) and its rate: 1 and 0 without one.
  double fade = 1.0, fade_rate = 0.0;
  if (fade_length_ > 0.0 && tau > fade_from_) {
    const double u = (tau - fade_from_) / fade_length_;
    if (!(u < 1.0)) return;
    fade = 1.0 - scaling(u);
    fade_rate = -scaling_rate(u) / fade_length_;
  }
  const double b = window_.blend;
  const bool hold = window_.tau_hold > window_.tau_end;
  if (!(tau < window_.tau_end)) {
    // The base hold at the goal's pose, then its blend back to the T-KMP over `blend` after tau_hold.
    if (!hold || !(tau < window_.tau_hold + b)) return;
    const double w = (tau > window_.tau_hold && b > 0.0 ? scaling((window_.tau_hold + b - tau) / b) : 1.0) * fade;
    BaseVec base = window_.goal_base;
    base.z() = ref.base_pose.z() + std::remainder(base.z() - ref.base_pose.z(), kTwoPi);
    ref.base_pose = (1.0 - w) * ref.base_pose + w * base;
    return;
  }
  // Blend weight: up over the first `blend`, down over the last (the minimum-jerk scaling as the weight). A held
  // base does not blend down: it stays on the route's end.
  double w = 1.0, w_rate = 0.0, w_base = 1.0;
  if (b > 0.0) {
    const double up = (tau - window_.tau_begin) / b, down = (window_.tau_end - tau) / b;
    if (up < 1.0 && up <= down) {
      w = scaling(up);
      w_rate = scaling_rate(up) / b;
      w_base = w;
    } else if (down < 1.0) {
      w = scaling(down);
      w_rate = -scaling_rate(down) / b;
      w_base = hold ? 1.0 : w;
    }
  }
  w_rate = w_rate * fade + w * fade_rate;
  w *= fade;
  w_base *= fade;
  // The route's pose and its rate (central difference inside the window).
  const double h = std::min({1e-3, tau - window_.tau_begin, window_.tau_end - tau});
  const Pose now = route_at(tau), before = route_at(tau - h), after = route_at(tau + h);
  const Vec3 hand_rate = (after.hand - before.hand) / (2.0 * h);
  // Yaw: the route's, taken on the T-KMP's branch.
  BaseVec base = now.base;
  base.z() = ref.base_pose.z() + std::remainder(base.z() - ref.base_pose.z(), kTwoPi);
  const Vec3 hand_kmp = ref.ee_position;
  ref.ee_position = (1.0 - w) * hand_kmp + w * now.hand;
  ref.ee_velocity = (1.0 - w) * ref.ee_velocity + w * hand_rate + w_rate * (now.hand - hand_kmp);
  ref.base_pose = (1.0 - w_base) * ref.base_pose + w_base * base;
}

}  // namespace wbl::skill
