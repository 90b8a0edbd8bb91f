#pragma once
/// @file inequality_rows.hpp
/// The general inequality rows c_i x <= d_i in the primal active set (internal; included by solver_impl.hpp).
///
/// A row is handled exactly like an upper bound whose row of Y_W is c_i Z instead of a row of Z: it joins the working
/// set W when it blocks a step (ratio test), its multiplier comes out of the same KKT solve as the bounds' (range-space
/// V'V system or the QR of Y_W'), it is released when its multiplier is negative and locked for the lower levels when
/// it is strongly positive (Z <- Z null(c_i Z)). Constraint id N + i is row i (solver_state.hpp).
///
/// The first level's cheap column-selection basis cannot express a held row (the face is no longer a set of
/// coordinates), so the first row that is held turns Z into the explicit matrix of the same columns; nothing else
/// changes (A Z, the range-space factor and V are the same numbers in both forms).
#include <cstdint>

#include <Eigen/Core>

#include "wbl/index.hpp"

namespace wbl::hqp::detail {

/// Z as an explicit N x r matrix (the unit columns of the selected variables) instead of a column selection.
template <typename State>
inline void leave_selection_mode(State& s) noexcept {
  if (!s.basis_is_selection) return;
  s.basis.setZero();
  for (int j = 0; j < s.basis_dim; ++j) s.basis.coeffRef(s.selected_var[to_index(j)], j) = 1.0;
  s.basis_is_selection = false;
  s.held_qr_cols = 0;
}

/// c_i x (in d's units).
template <typename State>
[[nodiscard]] inline double row_value(const State& s, int row) noexcept {
  return s.row_c->row(row).dot(s.x.transpose());
}

/// out(0:r) = (c_i Z)' (explicit Z).
template <typename State, typename V>
inline void row_in_basis(const State& s, int row, V& out) noexcept {
  for (int j = 0; j < s.basis_dim; ++j) out.coeffRef(j) = s.row_c->row(row).dot(s.basis.col(j).transpose());
}

/// Holds row i at c_i x = d_i (x is not moved: the ratio test put it there).
template <typename State>
inline void add_row_to_w(State& s, int row) noexcept {
  leave_selection_mode(s);
  const int id = State::kN + row;
  s.bound_side[to_index(id)] = 1;
  s.in_working_set[to_index(id)] = true;
  s.working_set[to_index(s.working_size++)] = id;
}

/// Ratio test of the rows against x + alpha step: an inactive row (c_i x <= d_i) blocks where it reaches d_i; in the
/// inequality-row level a violated row (its least-squares set) blocks where its violation reaches 0, after which it
/// is a held row like the others (s.violated_changed). Updates alpha and block (id N + i) when a row comes first.
template <typename State>
inline void ratio_test_rows(State& s, double& alpha, int& block) noexcept {
  constexpr int kN = State::kN;
  // Rounding noise of c_i step: relative to the whole step (as the bounds' threshold), so a step that lies in a held
  // dependent row's nullspace up to rounding does not count as moving toward it.
  const double step_max = s.step.cwiseAbs().maxCoeff();
  for (int i = 0; i < s.row_count; ++i) {
    const auto id = to_index(kN + i);
    if (s.locked[id] || s.in_working_set[id]) continue;
    const auto c = s.row_c->row(i);
    const double cs = c.dot(s.step.transpose());
    const double thr = 1e-12 * step_max * s.row_abs_sum.coeff(i);
    const double room = s.row_bound.coeff(i) - c.dot(s.x.transpose());  // < 0 for a violated row
    if (s.row_violated[to_index(i)]) {
      if (cs < -thr && -room < alpha * -cs) {
        // A violated row can already be met (room >= 0): a full step may end exactly on c_i x = d_i, or rounding
        // puts it just inside. It blocks at once then, as an inactive row without room does: room / cs would be a
        // negative step length, which moves x backwards and, through the box clamp of the free variables, off the
        // rows and bounds that are held.
        alpha = room < 0.0 ? room / cs : 0.0;  // room / cs > 0: room < 0 and cs < 0
        block = kN + i;
      }
    } else if (cs > thr && room < alpha * cs) {
      alpha = room > 0.0 ? room / cs : 0.0;
      block = kN + i;
    }
  }
}

/// Takes the blocking row `row` into W (a violated one leaves the row level's least-squares set first).
template <typename State>
inline void hold_blocking_row(State& s, int row) noexcept {
  if (s.row_violated[to_index(row)]) {
    s.row_violated[to_index(row)] = false;
    s.violated_changed = true;
  }
  add_row_to_w(s, row);
}

/// The cold-start seed (clamping a step into the box) is a valid start with rows only if no row is held or locked
/// (clamping moves x off a held row) and the clamped point x_new satisfies every row.
template <typename State, typename V>
[[nodiscard]] inline bool rows_allow_seed(const State& s, const V& x_new) noexcept {
  constexpr int kN = State::kN;
  for (int i = 0; i < s.row_count; ++i) {
    const auto id = to_index(kN + i);
    if (s.locked[id] || s.in_working_set[id] || s.row_violated[to_index(i)]) return false;
    if (s.row_c->row(i).dot(x_new.transpose()) > s.row_bound.coeff(i)) return false;
  }
  return true;
}

}  // namespace wbl::hqp::detail
