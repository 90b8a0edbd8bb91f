#pragma once
/// @file hqp_row_problem_gen.hpp
/// Seeded inequality rows C dq <= d for the random HQP problems of hqp_problem_gen.hpp (shared by the HQP benchmark
/// and the HQP tests). Rows have the velocity-damper shape of the controller (control/collision_rows.hpp): hand rows
/// -n' J_tcp dq <= d (the TCP's approach rate along the obstacle normal n, n mostly up: a table top below the hand)
/// and base rows -n_b' [dx, dy, lever dyaw] <= d (a footprint corner against a wall), d in m/s.
///
/// Families:
///   kFeasibleActive: a point x_s drawn in the box meets every row with a margin in [0, 30 %] of the row's range
///                    over the box, so the rows are feasible and cut the box-only answer (many are active);
///   kInfeasible:     as kFeasibleActive plus one or two rows no point of the box meets (a row beyond the box's
///                    reach, or a contradictory pair c x <= e - g, -c x <= -e - g);
///   kDegenerate:     as kFeasibleActive with dependent rows: exact and scaled duplicates and sums of two rows;
///   kInactive:       every row far from binding (the rows are present, the answer is the box-only one);
///   kDamperScene:    the controller's scene beside a table: two hand rows (TCP and flange against the table top,
///                    normals near up) and a base corner pair (one wall normal, two levers), margins within 15 % of
///                    each row's range over the box, so most are active at the answer.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "wbl/bench/hqp_problem_gen.hpp"

namespace wbl::hqp::testing {

enum class RowFamily : int { kFeasibleActive = 0, kInfeasible = 1, kDegenerate = 2, kInactive = 3, kDamperScene = 4 };

inline const char* to_string(RowFamily f) {
  switch (f) {
    case RowFamily::kFeasibleActive: return "rows-feasible";
    case RowFamily::kInfeasible: return "rows-infeasible";
    case RowFamily::kDegenerate: return "rows-degenerate";
    case RowFamily::kInactive: return "rows-inactive";
    case RowFamily::kDamperScene: return "rows-damper-scene";
  }
  return "?";
}

/// Range of c x over the box [lo, hi]: (min, max).
inline std::pair<double, double> row_range(const Eigen::Matrix<double, 1, 10>& c, const Vec10& lo, const Vec10& hi) {
  double mn = 0.0, mx = 0.0;
  for (int j = 0; j < 10; ++j) {
    mn += std::min(c(j) * lo(j), c(j) * hi(j));
    mx += std::max(c(j) * lo(j), c(j) * hi(j));
  }
  return {mn, mx};
}

/// One damper-shaped row: a hand row (60 %) or a base row.
inline Eigen::Matrix<double, 1, 10> damper_row(Generator& g, const Jac& j) {
  Eigen::Matrix<double, 1, 10> c = Eigen::Matrix<double, 1, 10>::Zero();
  if (g.uni(0, 1) < 0.6) {
    Eigen::Vector3d n(0.3 * g.gauss(), 0.3 * g.gauss(), 1.0);  // mostly up: a table top under the hand
    n.normalize();
    c = -(n.transpose() * j.topRows<3>());
  } else {
    const double a = g.uni(-M_PI, M_PI);
    c(0) = -std::cos(a);
    c(1) = -std::sin(a);
    c(2) = -g.uni(-0.5, 0.5);  // corner lever [m]
  }
  return c;
}

/// The kDamperScene rows (see the file comment), feasible at a point x_s of the box.
inline void add_damper_scene_rows(Generator& g, WholeBodyHqpProblem& p) {
  Vec10 xs;
  for (int i = 0; i < 10; ++i) xs(i) = p.lo(i) + g.uni(0, 1) * (p.hi(i) - p.lo(i));
  p.c.setZero();
  p.d.setZero();
  const auto& j = p.level<0>().a;
  for (int i = 0; i < 2; ++i) {
    Eigen::Vector3d n(0.05 * g.gauss(), 0.05 * g.gauss(), 1.0);
    n.normalize();
    p.c.row(i) = -(n.transpose() * j.topRows<3>());
  }
  const double a = g.uni(-M_PI, M_PI);
  for (int i = 2; i < 4; ++i) {
    p.c(i, 0) = -std::cos(a);
    p.c(i, 1) = -std::sin(a);
    p.c(i, 2) = i == 2 ? -0.3 : 0.3;  // the two corners of the face toward the wall [m]
  }
  for (int i = 0; i < 4; ++i) {
    const auto [mn, mx] = row_range(p.c.row(i), p.lo, p.hi);
    p.d(i) = p.c.row(i).dot(xs) + g.uni(0, 0.15) * (mx - mn);
  }
  p.row_count = 4;
}

/// Fills p.c, p.d, p.row_count (1..16 rows) for the family; `p` already holds the levels and the box.
inline void add_rows(Generator& g, WholeBodyHqpProblem& p, RowFamily f) {
  if (f == RowFamily::kDamperScene) {
    add_damper_scene_rows(g, p);
    return;
  }
  constexpr int kCap = WholeBodyHqpProblem::kMaxRows;
  const int m = std::min(kCap, 1 + static_cast<int>(g.uni(0, kCap)));
  Vec10 xs;
  for (int i = 0; i < 10; ++i) xs(i) = p.lo(i) + g.uni(0, 1) * (p.hi(i) - p.lo(i));
  p.c.setZero();
  p.d.setZero();
  for (int i = 0; i < m; ++i) {
    const Eigen::Matrix<double, 1, 10> c = damper_row(g, p.level<0>().a);
    const auto [mn, mx] = row_range(c, p.lo, p.hi);
    p.c.row(i) = c;
    const double span = mx - mn;
    p.d(i) = f == RowFamily::kInactive ? mx + 0.1 * span + 1e-3 : c.dot(xs) + g.uni(0, 0.3) * span;
  }
  p.row_count = m;
  if (f == RowFamily::kDegenerate && m >= 2) {
    const int k = std::min(kCap - m, 1 + static_cast<int>(g.uni(0, 4)));
    for (int r = 0; r < k; ++r) {
      const int a = static_cast<int>(g.uni(0, m)), b = static_cast<int>(g.uni(0, m));
      const double u = g.uni(0, 1);
      const int dst = p.row_count++;
      if (u < 0.34) {  // exact duplicate
        p.c.row(dst) = p.c.row(a);
        p.d(dst) = p.d(a);
      } else if (u < 0.67) {  // scaled duplicate
        const double s = g.uni(0.5, 3.0);
        p.c.row(dst) = s * p.c.row(a);
        p.d(dst) = s * p.d(a);
      } else {  // sum of two rows: implied by them
        p.c.row(dst) = p.c.row(a) + p.c.row(b);
        p.d(dst) = p.d(a) + p.d(b);
      }
    }
  }
  if (f == RowFamily::kInfeasible) {
    const int dst = std::min(p.row_count, kCap - 2);
    const Eigen::Matrix<double, 1, 10> c = damper_row(g, p.level<0>().a);
    const auto [mn, mx] = row_range(c, p.lo, p.hi);
    const double span = mx - mn;
    if (g.uni(0, 1) < 0.5) {  // beyond the box's reach
      p.c.row(dst) = c;
      p.d(dst) = mn - g.uni(0.05, 1.0) * span;
      p.row_count = std::max(p.row_count, dst + 1);
    } else {  // contradictory pair around c x_s
      const double e = c.dot(xs), gap = g.uni(0.05, 0.5) * span;
      p.c.row(dst) = c;
      p.d(dst) = e - gap;
      p.c.row(dst + 1) = -c;
      p.d(dst + 1) = -e - gap;
      p.row_count = std::max(p.row_count, dst + 2);
    }
  }
}

}  // namespace wbl::hqp::testing
