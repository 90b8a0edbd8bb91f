#pragma once
/// @file row_level.hpp
/// The inequality-row level (internal; included by solver_impl.hpp after the level pieces it reuses).
///
/// Problem (the slack formulation of Kanoun, Lamiraux & Wieber, IEEE T-RO 2011): min ||w||^2 s.t. C x - d <= w on
/// the box, i.e. min_{lo <= x <= hi} f(x) = ||max(0, C x - d)||^2. f is piecewise quadratic; on the set where the
/// violated rows V are fixed it is the least-squares level ||C_V x - d_V||^2 with the other rows as hard inequalities.
/// The primal active set therefore runs the ordinary level machinery on the task (C_V, d_V) and adds two moves:
///  * a violated row whose violation reaches 0 along a step blocks the step there and becomes a held row (past that
///    point f no longer charges it, so the least-squares model would be wrong);
///  * a held row with a positive multiplier (the objective pushes against c_i x <= d_i) joins V: its violation costs
///    only second order, so this is a descent direction; a negative one is released as a bound is.
/// Every move keeps f non-increasing, and Settings::max_iterations bounds the iterations with the other levels'.
///
/// Level end: rows still violated (beyond rounding) are relaxed by exactly their violation w*_i: they are the level's
/// task rows, so Z <- Z null(C_V Z) keeps c_i x = d_i + w*_i for every lower level (on the optimal set of this
/// level no violated row can decrease: that would lower f), and the strongly active bounds are locked as at any
/// level. When {box, C x <= d} is feasible nothing is violated at the end and every row stays a hard inequality.
/// A start that violates no row skips the level (no iteration, no arithmetic).
#include <cmath>

#include <Eigen/Core>

#include "wbl/index.hpp"

namespace wbl::hqp::detail {

/// The level's task: the rows of C in the violated set packed into the first rows (s.row_task_rows of them, in row
/// order), zero rows after them (a zero row adds nothing to A Z or the residual), targets d. The packing lets the
/// least-squares step work on the k x k normal matrix of the violated rows (compute_step) instead of the padded one.
template <typename State>
inline void build_violated_task(State& s) noexcept {
  int k = 0;
  for (int i = 0; i < s.row_count; ++i) {
    if (!s.row_violated[to_index(i)]) continue;
    s.violated_a.row(k) = s.row_c->row(i);
    s.violated_b.coeffRef(k) = s.row_bound.coeff(i);
    ++k;
  }
  s.row_task_rows = k;
  for (int i = k; i < State::kIneq; ++i) {
    s.violated_a.row(i).setZero();
    s.violated_b.coeffRef(i) = 0.0;
  }
}

/// Rounding floor of row i's violation at x (relative to the terms of c_i x - d_i).
template <typename State>
[[nodiscard]] inline double violation_floor(const State& s, int row) noexcept {
  const double terms = s.row_c->row(row).cwiseAbs().dot(s.x.cwiseAbs().transpose()) + std::fabs(s.row_bound(row));
  return 1e-10 * terms;
}

/// The held row with the largest multiplier above `above`, or -1.
template <typename State>
[[nodiscard]] inline int held_row_to_relax(const State& s, double above) noexcept {
  int best = -1;
  double bl = above;
  for (int c = 0; c < s.working_size; ++c) {
    const int id = s.working_set[to_index(c)];
    if (id < State::kN) continue;
    const double l = s.multiplier[to_index(id)];
    if (l > bl) {
      bl = l;
      best = id - State::kN;
    }
  }
  return best;
}

/// The level's iterations and its end, from a start with some row violated.
template <typename State>
inline void run_row_level_iterations(State& s, const Settings& cfg) noexcept {
  constexpr int kM = State::kIneq;
  constexpr int kN = State::kN;
  build_violated_task(s);
  const double gscale = gradient_scale<kM>(s, &s.violated_a, s.violated_b);
  assemble_level<kM>(s, &s.violated_a, s.violated_b);
  for (;;) {
    if (s.iterations >= cfg.max_iterations) {
      s.limit_hit = true;
      return;
    }
    ++s.iterations;
    s.violated_changed = false;
    const bool range_step = face_least_squares_step<kM>(s, cfg.rank_tolerance);
    const bool blocked = move_to_first_blocking_bound(s);
    if (s.violated_changed) {  // the task lost a row: new A Z, residual and factors
      build_violated_task(s);
      assemble_level<kM>(s, &s.violated_a, s.violated_b);
      continue;
    }
    update_residual<kM>(s, &s.violated_a, s.violated_b);
    if (blocked) continue;
    if (!range_step) compute_multipliers<kM>(s);
    const int worst = bound_to_release(s, -cfg.dual_tolerance * gscale);
    if (worst >= 0) {
      remove_from_w(s, worst);
      continue;
    }
    const int relax = held_row_to_relax(s, cfg.dual_tolerance * gscale);
    if (relax < 0) break;
    remove_from_w(s, kN + relax);
    s.row_violated[to_index(relax)] = true;
    build_violated_task(s);
    assemble_level<kM>(s, &s.violated_a, s.violated_b);
  }
  // Rows left in the violated set at (numerically) zero violation are met: held rows, hard for the lower levels.
  bool changed = false;
  bool any = false;
  for (int i = 0; i < s.row_count; ++i) {
    if (!s.row_violated[to_index(i)]) continue;
    if (row_value(s, i) - s.row_bound.coeff(i) <= violation_floor(s, i)) {
      s.row_violated[to_index(i)] = false;
      add_row_to_w(s, i);
      s.multiplier[to_index(kN + i)] = 0.0;
      changed = true;
    } else {
      any = true;
    }
  }
  if (!any) return;  // feasible rows: f = 0, every multiplier is 0, nothing to lock
  if (changed) {
    build_violated_task(s);
    assemble_level<kM>(s, &s.violated_a, s.violated_b);
  }
  for (int i = 0; i < s.row_count; ++i) {
    if (!s.row_violated[to_index(i)]) continue;
    s.row_bound.coeffRef(i) = row_value(s, i);  // d_i + w*_i: relaxed by exactly the minimal violation
    s.locked[to_index(kN + i)] = true;
  }
  commit_level<kM>(s, cfg, &s.violated_a, kLockedByRows, gscale);
}

/// Runs the inequality-row level (see the file comment). Leaves the held rows in W for level 0, the relaxed rows
/// locked with row_bound = c_i x, and Z shrunk for the lower levels.
template <typename State>
inline void run_row_level(State& s, const Settings& cfg) noexcept {
  bool any = false;
  for (int i = 0; i < s.row_count; ++i) {
    const bool v = row_value(s, i) > s.row_bound.coeff(i);
    s.row_violated[to_index(i)] = v;
    any = any || v;
  }
  if (!any) return;
  s.clean_task_rows = true;  // see zero_negligible_task_rows
  run_row_level_iterations(s, cfg);
  s.row_task_rows = -1;  // the task levels use all their rows
  // a relaxed row is locked: from then on the task levels clean their rows too
  bool relaxed = false;
  for (int i = 0; i < s.row_count; ++i) relaxed = relaxed || s.locked[to_index(State::kN + i)];
  s.clean_task_rows = relaxed;
}

}  // namespace wbl::hqp::detail
