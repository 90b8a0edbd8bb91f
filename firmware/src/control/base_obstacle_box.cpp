#include "wbl/control/base_obstacle_box.hpp"

#include <algorithm>

#include "wbl/index.hpp"

namespace wbl::control {

BaseObstacleBoxResult tighten_base_box(const CollisionRows& rows, BaseVec& lo, BaseVec& hi) noexcept {
  BaseObstacleBoxResult r;
  const int n = std::min(rows.count, kHqpMaxInequalityRows);
  for (int k = 0; k < n; ++k) {
    if (rows.info[to_index(k)].body != CollisionBody::kBase) continue;
    const BaseVec c = rows.c.row(k).head<kBaseDof>().transpose();
    const double d = rows.d.coeff(k);
    double best = 0.0, worst = 0.0;
    for (int j = 0; j < kBaseDof; ++j) {
      const double a = c.coeff(j) * lo.coeff(j), b = c.coeff(j) * hi.coeff(j);
      best += std::min(a, b);
      worst += std::max(a, b);
    }
    if (worst <= d) continue;
    ++r.rows_applied;
    // s in [0, 1): the fraction of each coordinate's approaching range kept. 0 = the corner of least approach.
    double s = 0.0;
    if (best <= d) {
      s = (d - best) / (worst - best);
    } else {
      r.short_of_braking = true;
    }
    for (int j = 0; j < kBaseDof; ++j) {
      const double cj = c.coeff(j);
      if (cj > 0.0) {
        hi.coeffRef(j) = lo.coeff(j) + s * (hi.coeff(j) - lo.coeff(j));
      } else if (cj < 0.0) {
        lo.coeffRef(j) = hi.coeff(j) - s * (hi.coeff(j) - lo.coeff(j));
      }
    }
  }
  return r;
}

}  // namespace wbl::control
