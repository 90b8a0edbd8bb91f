#include "wbl/control/joint_box.hpp"

#include <algorithm>
#include <cmath>

namespace wbl::control {
namespace {

// Gaps below this [rad/s | m/s] are rounding, not a conflict (the brake-aware bound is recursively feasible in exact
// arithmetic, see joint_box()).
constexpr double kConflictTolerance = 1e-12;

// Intersects [lo, hi] (the higher-priority set) with [lo2, hi2]; if they do not overlap, collapses to the point of
// [lo, hi] nearest to [lo2, hi2].
inline void intersect(double& lo, double& hi, double lo2, double hi2, bool& conflict) noexcept {
  const double nlo = std::max(lo, lo2);
  const double nhi = std::min(hi, hi2);
  if (nlo <= nhi) {
    lo = nlo;
    hi = nhi;
    return;
  }
  const double v = (hi < lo2) ? hi : lo;  // [lo, hi] lies below [lo2, hi2] -> its top, else its bottom
  if (nlo - nhi > kConflictTolerance) conflict = true;
  lo = v;
  hi = v;
}

}  // namespace

// v dt + v^2 / (2 a) <= d  <=>  v <= -a dt + sqrt(a^2 dt^2 + 2 a d).
double brake_speed(double d, double decel, double dt) noexcept {
  if (d <= 0.0) return d / dt;  // already at/over the point: the one-step value (move back)
  return -decel * dt + std::sqrt(decel * decel * dt * dt + 2.0 * decel * d);
}

JointBox joint_box(const JointBoxInput& in, double dt) noexcept {
  JointBox box{in.dq_prev + in.ddq_min * dt, in.dq_prev + in.ddq_max * dt, false};
  intersect(box.lo, box.hi, in.dq_min, in.dq_max, box.conflict);
  if (in.has_position) {
    const double d_hi = in.q_max - in.q_star;
    const double d_lo = in.q_star - in.q_min;
    double pos_hi = d_hi / dt;
    double pos_lo = -d_lo / dt;
    if (in.brake_aware) {
      // Recursively feasible: if last tick's dq satisfied the bound, dq - ddq dt satisfies this tick's.
      pos_hi = brake_speed(d_hi, in.ddq_max, dt);
      pos_lo = -brake_speed(d_lo, -in.ddq_min, dt);
    }
    intersect(box.lo, box.hi, pos_lo, pos_hi, box.conflict);
  }
  return box;
}

}  // namespace wbl::control
