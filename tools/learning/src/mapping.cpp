#include "wbl/learning/mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace wbl::learning {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

void unwrap_angles(std::vector<double>& a) {
  if (a.empty()) return;
  a[0] = std::remainder(a[0], 2.0 * kPi);  // (-pi, pi]
  if (a[0] == -kPi) a[0] = kPi;
  for (std::size_t i = 1; i < a.size(); ++i) {
    // Bring a[i] to within pi of a[i-1] (the raw a[i] may be wrapped or not).
    a[i] = a[i - 1] + std::remainder(a[i] - a[i - 1], 2.0 * kPi);
  }
}

RobotDemo map_to_robot(const demos::Demo& demo, double arm_mount_x) {
  RobotDemo out;
  out.name = demo.name;
  out.source = demo.source;
  std::vector<double> yaw;
  yaw.reserve(demo.samples.size());
  for (const auto& s : demo.samples) yaw.push_back(s.pelvis_yaw);
  unwrap_angles(yaw);
  out.samples.reserve(demo.samples.size());
  for (std::size_t i = 0; i < demo.samples.size(); ++i) {
    const auto& s = demo.samples[i];
    RobotSample r;
    r.t = s.t;
    r.ee_position = s.wrist_position;
    r.ee_velocity = s.wrist_velocity;
    r.base = BaseVec(s.pelvis_x - arm_mount_x * std::cos(yaw[i]), s.pelvis_y - arm_mount_x * std::sin(yaw[i]), yaw[i]);
    out.samples.push_back(r);
  }
  return out;
}

std::string demo_label(const RobotDemo& d) { return d.source.empty() ? d.name : d.name + " (" + d.source + ")"; }

DemoEvents detect_events(const RobotDemo& d, const Vec3& a, const Vec3& b, double near_b, double stop_speed) {
  if (d.samples.empty()) throw std::invalid_argument("demo " + demo_label(d) + ": no samples");
  DemoEvents e;
  // Closest approach to A among the samples at a finite distance (the first of equals).
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < d.samples.size(); ++i) {
    const double dist = (d.samples[i].ee_position - a).norm();
    if (std::isfinite(dist) && (e.pick_index < 0 || dist < best)) {
      best = dist;
      e.pick_index = static_cast<int>(i);
    }
  }
  if (e.pick_index < 0) {
    throw std::invalid_argument("demo " + demo_label(d) +
                                ": no sample has a finite distance to the pick point A (wrist positions overflow)");
  }
  // Arrival at B: the first sample after the pick within `near_b` of B whose velocity, averaged over +-5 samples
  // (marker noise is ~1 cm/s), is below `stop_speed`; fall back to the closest approach if the hand never stops.
  const std::size_t n = d.samples.size();
  std::size_t i_b = static_cast<std::size_t>(e.pick_index);
  double best_b = std::numeric_limits<double>::infinity();
  for (std::size_t i = static_cast<std::size_t>(e.pick_index); i < n; ++i) {
    const double dist = (d.samples[i].ee_position - b).norm();
    if (dist < best_b) {  // not finite: never closer, i_b stays a valid index
      best_b = dist;
      i_b = i;
    }
  }
  e.place_index = static_cast<int>(i_b);
  for (std::size_t i = static_cast<std::size_t>(e.pick_index); i < n; ++i) {
    if ((d.samples[i].ee_position - b).norm() > near_b) continue;
    const std::size_t lo = i >= 5 ? i - 5 : 0, hi = std::min(n - 1, i + 5);
    Vec3 v = Vec3::Zero();
    for (std::size_t j = lo; j <= hi; ++j) v += d.samples[j].ee_velocity;
    if ((v / static_cast<double>(hi - lo + 1)).norm() < stop_speed) {
      e.place_index = static_cast<int>(i);
      break;
    }
  }
  const auto& p = d.samples[static_cast<std::size_t>(e.pick_index)];
  const auto& q = d.samples[static_cast<std::size_t>(e.place_index)];
  e.t_pick = p.t;
  e.t_place = q.t;
  e.pick_distance = best;
  e.place_distance = (q.ee_position - b).norm();
  e.contact_velocity = p.ee_velocity;
  e.base_at_pick = p.base;
  e.base_at_place = q.base;
  return e;
}

}  // namespace wbl::learning
