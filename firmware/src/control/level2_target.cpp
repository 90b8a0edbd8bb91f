#include "wbl/control/level2_target.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/control/joint_box.hpp"

namespace wbl::control {

double brake_aware_rate(double error, double gain, double decel, double dt) noexcept {
  const double d = std::fabs(error);
  const double speed = std::min(gain * d, brake_speed(d, decel, dt));
  return std::copysign(speed, error);
}

}  // namespace wbl::control
