#pragma once
/// @file solver_impl.hpp
/// Template definitions of wbl::hqp::Solver (included by hqp.hpp; do not include directly).
///
/// Algorithm (per level k, in priority order; "primal active set on the box with a nullspace per level"):
///  * Z (N x r, orthonormal) spans the directions that keep every earlier level at its optimum: the nullspace of the
///    earlier task matrices with the bounds those levels locked held fixed. Level 0 starts with Z = the unlocked
///    variables' unit vectors (kept as a column selection, no products).
///  * Working set W: bounds held at their value. Free directions D = Z P with P = null(Z_W) (QR of Z_W'; rows that
///    became linearly dependent on the others are dropped, they cannot move anyway).
///  * Step: the minimum-norm least-squares step s = argmin ||A D s - (b - A x)|| (pivoted QR of (A D)', plus a second
///    QR when the level is unreachable in the current face), then the usual ratio test against the other bounds.
///  * After a full step: multipliers of W from Z' g = Z_W' mu (g the level gradient); release the most negative one
///    (below -dual_tolerance * scale) or stop.
///  * Range-space path: when A Z (M x r) has full column rank, H = (AZ)'(AZ) is factored once for the level and each
///    step comes with its multipliers from the w x w system of the held rows (its Cholesky grows with W); the
///    nullspace path above takes over for an iteration whose held rows are dependent.
///  * Level end: bounds with multiplier > lock_tolerance * scale are locked (fixed for all lower levels); the rest
///    of W stays as the start working set of the next level; Z <- Z null([Z_L; A Z]). The level's residual is left
///    as it is, so an unreachable level never becomes an (infeasible) equality.
///  * Optional tie-break level: min ||x - x_tie||^2 in what remains (unique answer).
///  * Inequality rows (row_count > 0): held, released and locked like bounds (inequality_rows.hpp), and first of
///    all the inequality-row level, which minimises their violation over the box (row_level.hpp).
#include <cmath>
#include <utility>

#include "wbl/hqp/detail/inequality_rows.hpp"
#include "wbl/index.hpp"
#include "wbl/linalg/cholesky.hpp"

namespace wbl::hqp {
namespace detail {

/// No NaN or Inf in m: x * 0 is 0 for every finite x and NaN otherwise, and NaN survives the sum (one vectorised
/// multiply-add pass, no per-entry branches, no boolean reduction).
template <typename M>
[[nodiscard]] inline bool all_finite(const M& m) noexcept {
  return (m.array() * 0.0).sum() == 0.0;
}

[[nodiscard]] inline double dmax(double a, double b) noexcept { return a > b ? a : b; }  // no libm call
[[nodiscard]] inline double dmin(double a, double b) noexcept { return a < b ? a : b; }

/// Holds `var` at its bound `side` (-1 lower, +1 upper): x_var on the bound, var appended to the working set.
template <typename State>
inline void add_to_w(State& s, int var, std::int8_t side) noexcept {
  const auto uv = to_index(var);
  s.x.coeffRef(var) = side > 0 ? s.hi.coeff(var) : s.lo.coeff(var);
  s.bound_side[uv] = side;
  s.in_working_set[uv] = true;
  s.working_set[to_index(s.working_size++)] = var;
}

template <typename State>
inline void remove_from_w(State& s, int var) noexcept {
  int k = 0;
  for (int j = 0; j < s.working_size; ++j) {
    const int v = s.working_set[to_index(j)];
    if (v != var) {
      s.working_set[to_index(k++)] = v;
    } else {
      // the range-space factor's rows and the held QR's columns before the removed one stay valid
      if (j < s.vtv_factor_rows) s.vtv_factor_rows = j;
      if (j < s.held_qr_cols) s.held_qr_cols = j;
    }
  }
  s.working_size = k;
  s.in_working_set[to_index(var)] = false;
  s.bound_side[to_index(var)] = 0;
}

// Cholesky on the solver's fixed-size Eigen buffers: views of wbl::linalg's routines (column-major data() and the
// compile-time outer stride), in its sequential summation order.
template <typename G>
[[nodiscard]] constexpr int leading_dimension() noexcept {
  static_assert(!G::IsRowMajor, "wbl::linalg works on column-major storage");
  return static_cast<int>(G::OuterStrideAtCompileTime);
}

/// In-place Cholesky of the leading n x n block of g (lower). False if a pivot is <= rel * (largest diagonal) or
/// <= abs_floor: then the caller takes the rank-revealing QR path (the normal equations square the condition number).
template <typename G>
[[nodiscard]] inline bool cholesky(G& g, int n, double rel, double abs_floor = 0.0) noexcept {
  double dm = 0.0;
  for (int i = 0; i < n; ++i) dm = dmax(dm, g.coeff(i, i));
  const double floor = dmax(rel * dm, abs_floor);
  if (!(dm > abs_floor)) return false;
  return linalg::cholesky_lower<linalg::SumOrder::kSequential>(g.data(), n, leading_dimension<G>(),
                                                               linalg::PivotFloor{floor, 0.0});
}

/// c <- L^-1 c in place (forward substitution with the lower factor in g).
template <typename G, typename V>
inline void cholesky_forward(const G& g, int n, V& c) noexcept {
  linalg::forward_subst<linalg::SumOrder::kSequential>(g.data(), n, leading_dimension<G>(), c.data());
}

/// c <- L'^-1 c in place (back substitution with the lower factor in g).
template <typename G, typename V>
inline void cholesky_backward(const G& g, int n, V& c) noexcept {
  linalg::backward_subst_t<linalg::SumOrder::kSequential>(g.data(), n, leading_dimension<G>(), c.data());
}

/// Solves (L L') y = c in place.
template <typename G, typename V>
inline void cholesky_solve(const G& g, int n, V& c) noexcept {
  cholesky_forward(g, n, c);
  cholesky_backward(g, n, c);
}

/// g <- lower Cholesky factor of At'At (r x r). True iff At (M x r) has full column rank with cond(At) <~ 1e5 (pivot
/// floor 1e-10 of the largest diagonal, as in compute_step's normal equations).
template <int M, typename State, typename G>
[[nodiscard]] inline bool factor_task_gram(const State& s, G& g) noexcept {
  for (int j = 0; j < s.basis_dim; ++j)
    for (int i = j; i < s.basis_dim; ++i)
      g.coeffRef(i, j) = s.task_in_basis.col(i).template head<M>().dot(s.task_in_basis.col(j).template head<M>());
  return cholesky(g, s.basis_dim, 1e-10);
}

/// At = A Z (M x r) for the level; a == nullptr: identity level (At = Z).
template <int M, typename State>
inline void project_task(State& s, const Eigen::Matrix<double, M, State::kN>* a) noexcept {
  constexpr int kN = State::kN;
  if (s.basis_is_selection) {
    for (int j = 0; j < s.basis_dim; ++j) {
      const int var = s.selected_var[to_index(j)];
      auto col = s.task_in_basis.col(j).template head<M>();
      if (a != nullptr) {
        col = a->col(var);
      } else {
        col.setZero();
        col.coeffRef(var) = 1.0;
      }
    }
    for (int j = s.basis_dim; j < kN; ++j)
      s.task_in_basis.col(j).setZero();  // the fixed-size products below rely on it
    return;
  }
  for (int j = 0; j < s.basis_dim; ++j) {
    auto col = s.task_in_basis.col(j).template head<M>();
    if (a == nullptr) {
      if constexpr (M == kN) col = s.basis.col(j);
      continue;
    }
    // A z_j as a sum of A's columns: fixed-length axpys (vectorised), no GEMV call
    col = a->col(0) * s.basis.coeff(0, j);
    for (int k = 1; k < kN; ++k) col += a->col(k) * s.basis.coeff(k, j);
  }
}

/// resid = A x - b (a == nullptr: x - b). Fixed-size Eigen expressions: vectorised, no temporaries.
template <int M, typename State>
inline void update_residual(State& s, const Eigen::Matrix<double, M, State::kN>* a,
                            const Eigen::Matrix<double, M, 1>& b) noexcept {
  if (a != nullptr) {
    Eigen::Matrix<double, M, 1> acc = a->col(0) * s.x.coeff(0) - b;  // column axpys in registers: no GEMV call
    for (int k = 1; k < State::kN; ++k) acc += a->col(k) * s.x.coeff(k);
    s.residual.template head<M>() = acc;
  } else if constexpr (M == State::kN) {
    s.residual.template head<M>() = s.x - b;
  }
}

/// Rows of A Z with |a_i Z| <= 1e-10 |a_i| are set to zero: they are rounding noise of a task row that is constant
/// on Z, and the relative rank tests (each row against its own norm in Z) would take them for independent rows.
/// With inequality rows this is the normal case, not an accident: a hand row -n' J_tcp lies in the CLIK level's row
/// space, so once it is locked the CLIK rows along n are constant on Z; and a hand row is blind to the last joint
/// up to rounding in the Jacobian. Applied only in the inequality-row level and after a row was locked
/// (s.clean_task_rows): the box-only solver never gets here.
template <int M, typename State>
inline void zero_negligible_task_rows(State& s, const Eigen::Matrix<double, M, State::kN>* a) noexcept {
  const int rows = s.row_task_rows >= 0 ? s.row_task_rows : M;  // the row level's rows after its packed ones are 0
  for (int i = 0; i < rows; ++i) {
    double sq = 0.0;
    for (int j = 0; j < s.basis_dim; ++j) sq += s.task_in_basis.coeff(i, j) * s.task_in_basis.coeff(i, j);
    const double full = a == nullptr ? 1.0 : a->row(i).squaredNorm();
    if (sq <= 1e-20 * full)
      for (int j = 0; j < s.basis_dim; ++j) s.task_in_basis.coeffRef(i, j) = 0.0;
  }
}

/// Held bounds whose row of Z is rounding noise (|Z_i| <= 1e-10; Z is orthonormal, so 1 is a full row) do not
/// constrain the face: x_i does not move on Z. They leave W (the ratio test's clamp keeps x_i on its bound). The
/// relaxed and locked rows make this case: a hand row's entry for a joint its point is blind to is rounding noise of
/// the Jacobian, and Z null(C Z) couples that joint to the others by noise / signal. Only under s.clean_task_rows.
template <typename State>
inline void drop_bounds_constant_on_z(State& s) noexcept {
  int k = 0;
  for (int c = 0; c < s.working_size; ++c) {
    const int id = s.working_set[to_index(c)];
    double sq = 0.0;
    if (id < State::kN)
      for (int j = 0; j < s.basis_dim; ++j) sq += s.basis.coeff(id, j) * s.basis.coeff(id, j);
    if (id < State::kN && sq <= 1e-20) {
      s.in_working_set[to_index(id)] = false;
      s.bound_side[to_index(id)] = 0;
      continue;
    }
    s.working_set[to_index(k++)] = id;
  }
  if (k < s.working_size) {  // the range-space factor's and the held QR's column order changed
    s.vtv_factor_rows = 0;
    s.held_qr_cols = 0;
  }
  s.working_size = k;
}

/// Free coordinates P = null(Y_W) for the current working set (drops W rows that are dependent in Z: the accepted
/// ones already hold those variables).
template <typename State>
inline void build_directions(State& s) noexcept {
  constexpr int kN = State::kN;
  if (s.basis_is_selection) {
    s.face_dim = 0;
    for (int j = 0; j < s.basis_dim; ++j)
      if (!s.in_working_set[to_index(s.selected_var[to_index(j)])]) s.face_u_index[to_index(s.face_dim++)] = j;
    return;
  }
  const int w = s.working_size;
  const int factored = s.held_qr_cols;  // columns of W already in held_qr (same Z, all accepted)
  for (int c = factored; c < w; ++c) {
    const int var = s.working_set[to_index(c)];
    if (var < kN) {
      for (int i = 0; i < s.basis_dim; ++i) s.held_qr.m.coeffRef(i, c) = s.basis.coeff(var, i);
    } else {
      auto col = s.held_qr.m.col(c);
      row_in_basis(s, var - kN, col);
    }
  }
  s.held_qr.factor_select(s.basis_dim, w, 1e-9, factored);
  if (s.held_qr.rank < w) {
    std::array<int, kN> keep{};
    for (int k = 0; k < s.held_qr.rank; ++k) keep[to_index(k)] = s.working_set[to_index(s.held_qr.perm[to_index(k)])];
    for (int c = 0; c < w; ++c) {
      const int var = s.working_set[to_index(c)];
      bool kept = false;
      for (int k = 0; k < s.held_qr.rank; ++k) kept = kept || keep[to_index(k)] == var;
      if (!kept) {
        s.in_working_set[to_index(var)] = false;
        s.bound_side[to_index(var)] = 0;
      }
    }
    for (int k = 0; k < s.held_qr.rank; ++k) {
      s.working_set[to_index(k)] = keep[to_index(k)];
      s.held_qr.perm[to_index(k)] = k;  // W is now the factor's columns in order
    }
    s.working_size = s.held_qr.rank;
  }
  s.held_qr_cols = s.working_size;
  const int wr = s.held_qr.rank;
  s.face_dim = s.basis_dim - wr;
  if (wr == 0) return;  // nothing held: P = I (p == r), and compute_step skips both products with it
  for (int j = 0; j < s.face_dim; ++j) {
    for (int i = 0; i < s.basis_dim; ++i) s.face_basis.coeffRef(i, j) = i == wr + j ? 1.0 : 0.0;
    auto col = s.face_basis.col(j);
    s.held_qr.apply_q(col);
  }
}

/// The least-squares stage's QR and M-vector scratch: the level buffers (kMaxRows long, their padding enters the
/// reflections) unless the level is longer (the inequality-row level).
template <int M, typename State>
[[nodiscard]] inline auto& ls_stage_qr(State& s) noexcept {
  if constexpr (M <= State::kMaxRows) {
    return s.ls_qr;
  } else {
    return s.row_ls_qr;
  }
}
template <int M, typename State>
[[nodiscard]] inline auto& ls_stage_scratch(State& s) noexcept {
  if constexpr (M <= State::kMaxRows) {
    return s.task_scratch;
  } else {
    return s.row_task_scratch;
  }
}

/// The inequality-row level's step when its k packed task rows (s.row_task_rows, the violated rows) are fewer than
/// the face's p directions: the minimum-norm solution s = -B' (B B')^-1 resid from the k x k normal matrix of those
/// rows (the padded M x M one is singular, and p x p B'B has rank <= k). False if B B' fails its pivot floor
/// (dependent violated rows): the caller then takes the pivoted QR path.
template <int M, typename State>
[[nodiscard]] inline bool packed_rows_wide_step(State& s, int p, double chol_rel, double gram_floor) noexcept {
  auto& scratch = ls_stage_scratch<M>(s);
  const int k = s.row_task_rows;
  if (k == 0) {  // no violated row: the level's objective is zero on the face
    for (int j = 0; j < p; ++j) s.face_step.coeffRef(j) = 0.0;
    return true;
  }
  for (int j = 0; j < k; ++j)
    for (int i = j; i < k; ++i) {
      double v = 0.0;
      for (int l = 0; l < p; ++l) v += s.task_in_face.coeff(i, l) * s.task_in_face.coeff(j, l);
      s.gram.coeffRef(i, j) = v;
    }
  if (!cholesky(s.gram, k, chol_rel, gram_floor)) return false;
  for (int i = 0; i < k; ++i) scratch.coeffRef(i) = -s.residual.coeff(i);
  cholesky_solve(s.gram, k, scratch);
  for (int j = 0; j < p; ++j) {
    double v = 0.0;
    for (int i = 0; i < k; ++i) v += s.task_in_face.coeff(i, j) * scratch.coeff(i);
    s.face_step.coeffRef(j) = v;
  }
  return true;
}

/// Minimum-norm least-squares step: s = argmin ||B s + resid||, B = At P; then du = P s, step = Z du.
template <int M, typename State>
inline void compute_step(State& s, double rank_tol) noexcept {
  auto& task_scratch = ls_stage_scratch<M>(s);
  auto& ls_qr = ls_stage_qr<M>(s);
  const int p = s.face_dim;
  s.step.setZero();
  if (p == 0) return;
  // With rows locked, B = A Z P can be pure rounding noise (the task is constant on the face) while the relative
  // rank tests below would invert it: a floor relative to A Z's largest row (zero without rows: bit-identical).
  double gram_floor = 0.0;
  if (s.clean_task_rows) {
    double sq = 0.0;
    for (int i = 0; i < M; ++i) sq = dmax(sq, s.task_in_basis.row(i).head(s.basis_dim).squaredNorm());
    gram_floor = 1e-20 * sq;
  }
  // B = At P (M x p)
  if (s.basis_is_selection) {
    for (int j = 0; j < p; ++j) {
      s.task_in_face.col(j).template head<M>() = s.task_in_basis.col(s.face_u_index[to_index(j)]).template head<M>();
    }
  } else if (p == s.basis_dim) {  // P = I
    for (int j = 0; j < p; ++j) s.task_in_face.col(j).template head<M>() = s.task_in_basis.col(j).template head<M>();
  } else {
    for (int j = 0; j < p; ++j) {
      auto col = s.task_in_face.col(j).template head<M>();
      col = s.task_in_basis.col(0).template head<M>() * s.face_basis.coeff(0, j);
      for (int k = 1; k < s.basis_dim; ++k) col += s.task_in_basis.col(k).template head<M>() * s.face_basis.coeff(k, j);
    }
  }
  // Normal equations with Cholesky (fast path); rank-deficient or badly conditioned -> pivoted QR (exact path).
  constexpr double kCholRel = 1e-10;  // pivot floor relative to the largest diagonal, i.e. cond(B) <~ 1e5
  bool done = false;
  if (s.row_task_rows >= 0 && p > s.row_task_rows) {
    done = packed_rows_wide_step<M>(s, p, kCholRel, gram_floor);
  } else if (p <= M) {
    for (int j = 0; j < p; ++j)
      for (int i = j; i < p; ++i)
        s.gram.coeffRef(i, j) = s.task_in_face.col(i).template head<M>().dot(s.task_in_face.col(j).template head<M>());
    if (cholesky(s.gram, p, kCholRel, gram_floor)) {
      for (int j = 0; j < p; ++j)
        s.face_step.coeffRef(j) = -s.task_in_face.col(j).template head<M>().dot(s.residual.template head<M>());
      cholesky_solve(s.gram, p, s.face_step);
      done = true;
    }
  } else {
    if (s.basis_is_selection) {
      // B B' = At At' - sum over held columns (At At' is formed once per level): cheaper when few bounds are held.
      auto g = s.gram.template topLeftCorner<M, M>();
      g = s.gram_unlocked.template topLeftCorner<M, M>();
      for (int c = 0; c < s.working_size; ++c) {
        const auto held = s.task_in_basis.col(s.u_index_of[to_index(s.working_set[to_index(c)])]).template head<M>();
        g.noalias() -= held.lazyProduct(held.transpose());  // full M x M rank-1 update: vectorised, no call
      }
    } else {
      for (int j = 0; j < M; ++j)
        for (int i = j; i < M; ++i) {
          double v = 0.0;
          for (int k = 0; k < p; ++k) v += s.task_in_face.coeff(i, k) * s.task_in_face.coeff(j, k);
          s.gram.coeffRef(i, j) = v;
        }
    }
    if (cholesky(s.gram, M, kCholRel, gram_floor)) {
      for (int i = 0; i < M; ++i) task_scratch.coeffRef(i) = -s.residual.coeff(i);
      cholesky_solve(s.gram, M, task_scratch);
      for (int j = 0; j < p; ++j)
        s.face_step.coeffRef(j) = s.task_in_face.col(j).template head<M>().dot(task_scratch.template head<M>());
      done = true;
    }
  }
  if (!done) {
    // B' Pi = Q R (pivoted, rank rho); B = Pi R' Q'; with t = Q' s: R' t = -Pi' resid, minimum norm t(rho:p) = 0.
    for (int i = 0; i < M; ++i)
      for (int j = 0; j < p; ++j) s.task_qr.m.coeffRef(j, i) = s.task_in_face.coeff(i, j);
    // The row level's rows after its packed ones are zero columns of B': never pivots, left zero by the
    // reflections, so factoring only the packed ones gives the same factor.
    const int qr_cols = s.row_task_rows >= 0 ? s.row_task_rows : M;
    s.task_qr.factor_pivoted(p, qr_cols, rank_tol, std::sqrt(gram_floor));
    for (int j = qr_cols; j < M; ++j) s.task_qr.perm[to_index(j)] = j;
    const int rho = s.task_qr.rank;
    if (rho == 0) return;
    for (int j = 0; j < M; ++j) task_scratch.coeffRef(j) = -s.residual.coeff(s.task_qr.perm[to_index(j)]);
    if (rho == M) {
      s.task_qr.solve_rt(task_scratch, rho);
    } else {
      for (int i = 0; i < rho; ++i)
        for (int j = 0; j < M; ++j) ls_qr.m.coeffRef(j, i) = j >= i ? s.task_qr.m.coeff(i, j) : 0.0;
      ls_qr.factor_select(qr_cols, rho, 0.0);  // rows from qr_cols on are zero
      ls_qr.apply_qt(task_scratch);
      ls_qr.solve_r(task_scratch, ls_qr.rank);
    }
    for (int j = 0; j < p; ++j) s.face_step.coeffRef(j) = j < rho ? task_scratch.coeff(j) : 0.0;
    s.task_qr.apply_q(s.face_step);
  }
  // step = Z P s
  if (s.basis_is_selection) {
    for (int j = 0; j < p; ++j)
      s.step.coeffRef(s.selected_var[to_index(s.face_u_index[to_index(j)])]) = s.face_step.coeff(j);
    return;
  }
  if (p == s.basis_dim) {  // P = I
    s.u_step = s.face_step;
  } else {
    for (int k = 0; k < s.basis_dim; ++k) {
      double v = 0.0;
      for (int j = 0; j < p; ++j) v += s.face_basis.coeff(k, j) * s.face_step.coeff(j);
      s.u_step.coeffRef(k) = v;
    }
  }
  for (int k = 0; k < s.basis_dim; ++k) s.step.noalias() += s.basis.col(k) * s.u_step.coeff(k);
}

/// Multipliers of the working set (sign-corrected: >= 0 means the bound is right to hold) from g_u = At' resid.
/// Needs build_directions (held_qr) for the current W and an exact resid.
template <int M, typename State>
inline void compute_multipliers(State& s) noexcept {
  if (s.working_size == 0) return;
  for (int j = 0; j < s.basis_dim; ++j)
    s.u_step.coeffRef(j) = s.task_in_basis.col(j).template head<M>().dot(s.residual.template head<M>());
  if (s.basis_is_selection) {
    for (int c = 0; c < s.working_size; ++c) {
      const auto var = to_index(s.working_set[to_index(c)]);
      s.multiplier[var] = -static_cast<double>(s.bound_side[var]) * s.u_step.coeff(s.u_index_of[var]);
    }
    return;
  }
  // Y_W' mu = g_u  ->  mu = R^-1 (Q' g_u)(0:w)
  s.held_qr.apply_qt(s.u_step);
  s.held_qr.solve_r(s.u_step, s.working_size);
  for (int c = 0; c < s.working_size; ++c) {
    const auto var = to_index(s.working_set[to_index(c)]);
    s.multiplier[var] = -static_cast<double>(s.bound_side[var]) * s.u_step.coeff(c);
  }
}

/// Range-space step: d = argmin ||At d + resid|| subject to Y_W d = 0 (Y_W: the rows of Z of the held variables)
/// from the KKT system H d + g + Y_W' mu = 0, g = At' resid:
///   V = L^-1 Y_W',  y = L^-1 g,  (V'V) mu = -V'y,  d = -L'^-1 (y + V mu);  step = Z d.
/// mu are the multipliers of W at the face optimum x + step (s.multiplier, sign-corrected as compute_multipliers does),
/// so a full step needs no second gradient. False when V'V fails its pivot floor (Y_W's rows numerically dependent):
/// the caller then takes the nullspace path for this iteration, which drops the dependent rows.
template <int M, typename State>
[[nodiscard]] inline bool range_space_step(State& s) noexcept {
  const int r = s.basis_dim;
  const int w = s.working_size;
  for (int j = 0; j < r; ++j)
    s.range_rhs.coeffRef(j) = s.task_in_basis.col(j).template head<M>().dot(s.residual.template head<M>());
  cholesky_forward(s.hessian_factor, r, s.range_rhs);  // y = L^-1 g
  if (w > 0) {
    if (w > r) return false;  // more held rows than freedom: some are dependent
    // New rows of W (appended since the last step): V column v = L^-1 (row `var` of Z)' and the next row of the
    // Cholesky factor of V'V. A row whose part orthogonal to the earlier ones is below 1e-5 of its norm is dependent.
    for (int c = s.vtv_factor_rows; c < w; ++c) {
      const int var = s.working_set[to_index(c)];
      const auto uvar = to_index(var);
      if (!s.v_by_var_valid[uvar]) {
        auto v = s.v_by_var.col(var);
        if (s.basis_is_selection) {
          v.setZero();
          v.coeffRef(s.u_index_of[uvar]) = 1.0;
        } else if (var < State::kN) {
          v = s.basis.row(var).transpose();
        } else {
          row_in_basis(s, var - State::kN, v);
        }
        cholesky_forward(s.hessian_factor, r, v);
        s.v_by_var_valid[uvar] = true;
      }
      double dd = 0.0;
      for (int k = 0; k < r; ++k) dd += s.v_by_var.coeff(k, var) * s.v_by_var.coeff(k, var);
      const double diag0 = dd;
      for (int j = 0; j < c; ++j) {
        const int vj = s.working_set[to_index(j)];
        double v = 0.0;
        for (int k = 0; k < r; ++k) v += s.v_by_var.coeff(k, var) * s.v_by_var.coeff(k, vj);
        for (int k = 0; k < j; ++k) v -= s.vtv_factor.coeff(c, k) * s.vtv_factor.coeff(j, k);
        v /= s.vtv_factor.coeff(j, j);
        s.vtv_factor.coeffRef(c, j) = v;
        dd -= v * v;
      }
      if (!(dd > 1e-10 * diag0)) return false;
      s.vtv_factor.coeffRef(c, c) = std::sqrt(dd);
      s.vtv_factor_rows = c + 1;
    }
    // (V'V) mu = -V'y
    for (int c = 0; c < w; ++c) {
      const int var = s.working_set[to_index(c)];
      double t = 0.0;
      for (int k = 0; k < r; ++k) t -= s.v_by_var.coeff(k, var) * s.range_rhs.coeff(k);
      s.held_multipliers.coeffRef(c) = t;
    }
    cholesky_solve(s.vtv_factor, w, s.held_multipliers);
    for (int c = 0; c < w; ++c) {
      const auto var = to_index(s.working_set[to_index(c)]);
      s.multiplier[var] = static_cast<double>(s.bound_side[var]) * s.held_multipliers.coeff(c);
    }
    // y + V mu
    for (int c = 0; c < w; ++c) {
      const int var = s.working_set[to_index(c)];
      const double m = s.held_multipliers.coeff(c);
      for (int i = 0; i < r; ++i) s.range_rhs.coeffRef(i) += s.v_by_var.coeff(i, var) * m;
    }
  }
  s.u_step = s.range_rhs;
  cholesky_backward(s.hessian_factor, r, s.u_step);  // du = L'^-1 (y + V mu); the step is -Z du
  s.step.setZero();
  if (s.basis_is_selection) {
    for (int j = 0; j < r; ++j) s.step.coeffRef(s.selected_var[to_index(j)]) = -s.u_step.coeff(j);
    return true;
  }
  for (int k = 0; k < r; ++k) s.step.noalias() -= s.basis.col(k) * s.u_step.coeff(k);
  return true;
}

/// Z <- Z * basis, basis = columns [c0, c0 + n) of the leading r x r block of Q of `qr` (Q applied to unit vectors).
template <typename State, typename Qr>
inline void shrink_z(State& s, const Qr& qr, int c0, int n) noexcept {
  constexpr int kN = State::kN;
  using Vec = Eigen::Matrix<double, kN, 1>;
  s.held_qr_cols = 0;  // a new Z
  if (s.basis_is_selection) {
    // Z_new = S basis: the basis columns scattered to the selected rows (in place when nothing is locked: S = I)
    const bool identity = s.basis_dim == kN;
    if (!identity) s.basis.setZero();
    for (int j = 0; j < n; ++j) {
      Vec v = Vec::Zero();
      v.coeffRef(c0 + j) = 1.0;
      qr.apply_q(v);
      if (identity) {
        s.basis.col(j) = v;
      } else {
        for (int k = 0; k < s.basis_dim; ++k) s.basis.coeffRef(s.selected_var[to_index(k)], j) = v.coeff(k);
      }
    }
    s.basis_is_selection = false;
  } else {
    // Z_new = Z basis as column axpys (fixed-length columns), built aside: Z is read while it is replaced
    Eigen::Matrix<double, kN, kN> zn;
    for (int j = 0; j < n; ++j) {
      Vec v = Vec::Zero();
      v.coeffRef(c0 + j) = 1.0;
      qr.apply_q(v);
      Vec col = s.basis.col(0) * v.coeff(0);
      for (int k = 1; k < s.basis_dim; ++k) col += s.basis.col(k) * v.coeff(k);
      zn.col(j) = col;
    }
    for (int j = 0; j < n; ++j) s.basis.col(j) = zn.col(j);
  }
  s.basis_dim = n;
}

/// Scale of the level gradient A'(A x - b), for the relative multiplier thresholds (finite input, checked by
/// solve(): the vectorised max of |.| is exact whatever its order).
template <int M, typename State>
[[nodiscard]] inline double gradient_scale(const State& s, const Eigen::Matrix<double, M, State::kN>* a,
                                           const Eigen::Matrix<double, M, 1>& b) noexcept {
  constexpr int kN = State::kN;
  const double amax = a == nullptr ? 1.0 : a->cwiseAbs().maxCoeff();
  const double bmax = b.cwiseAbs().maxCoeff();
  const double xmax = s.x.cwiseAbs().maxCoeff();
  return static_cast<double>(M) * amax * (bmax + static_cast<double>(kN) * amax * xmax) + 1e-300;
}

/// Level setup: A Z, the residual, (selection mode, wide levels) A Z (A Z)' over all unlocked columns, and the
/// range-space factor L L' = H = (AZ)'(AZ), once for the whole level (W changes only the small w x w system).
template <int M, typename State>
inline void assemble_level(State& s, const Eigen::Matrix<double, M, State::kN>* a,
                           const Eigen::Matrix<double, M, 1>& b) noexcept {
  if (s.basis_is_selection)
    for (int j = 0; j < s.basis_dim; ++j) s.u_index_of[to_index(s.selected_var[to_index(j)])] = j;
  project_task<M>(s, a);
  if (s.clean_task_rows) zero_negligible_task_rows<M>(s, a);
  update_residual<M>(s, a, b);
  if (s.basis_is_selection && s.basis_dim > M) {
    s.gram_unlocked.template topLeftCorner<M, M>().noalias() = s.task_in_basis.template topRows<M>().lazyProduct(
        s.task_in_basis.template topRows<M>().transpose());  // columns >= r are zero
  }
  // (The row level's A Z has rank <= its packed rows: full column rank needs at least r of them.)
  const int nonzero_rows = s.row_task_rows >= 0 ? s.row_task_rows : M;
  s.range_space = s.basis_dim <= nonzero_rows && factor_task_gram<M>(s, s.hessian_factor);
  s.vtv_factor_rows = 0;
  s.v_by_var_valid.fill(false);
}

/// The equality-constrained least-squares step of the current face (W held): the range-space step when it applies
/// (true: it also gave the multipliers of W), else the nullspace step (false).
template <int M, typename State>
[[nodiscard]] inline bool face_least_squares_step(State& s, double rank_tol) noexcept {
  if (s.clean_task_rows && !s.basis_is_selection) drop_bounds_constant_on_z(s);
  if (s.range_space && range_space_step<M>(s)) return true;
  s.vtv_factor_rows = 0;  // build_directions may drop rows of W
  build_directions(s);
  compute_step<M>(s, rank_tol);
  return false;
}

/// Cold start, first step: if the full step leaves the box in many coordinates (a saturated level), clamp it into
/// the box and hold every clamped variable at its bound instead of meeting those bounds one ratio test at a time.
/// The iterate stays feasible and W consistent, so this is the same primal active-set method from a better start;
/// a wrong guess is released by its multiplier. True if it moved x (the residual is then stale).
template <typename State>
[[nodiscard]] inline bool seed_working_set_from_step(State& s) noexcept {
  constexpr int kN = State::kN;
  int leaving = 0;
  for (int i = 0; i < kN; ++i) {
    const auto ui = to_index(i);
    if (s.locked[ui] || s.in_working_set[ui]) continue;
    const double v = s.x.coeff(i) + s.step.coeff(i);
    leaving += (v > s.hi.coeff(i) || v < s.lo.coeff(i)) ? 1 : 0;
  }
  if (leaving < 2) return false;
  if (s.row_count > 0) {
    Eigen::Matrix<double, kN, 1> seeded = s.x;
    for (int i = 0; i < kN; ++i) {
      const auto ui = to_index(i);
      if (s.locked[ui] || s.in_working_set[ui]) continue;
      seeded.coeffRef(i) = dmin(dmax(s.x.coeff(i) + s.step.coeff(i), s.lo.coeff(i)), s.hi.coeff(i));
    }
    if (!rows_allow_seed(s, seeded)) return false;
  }
  for (int i = 0; i < kN; ++i) {
    const auto ui = to_index(i);
    if (s.locked[ui] || s.in_working_set[ui]) continue;
    const double v = s.x.coeff(i) + s.step.coeff(i);
    if (v >= s.hi.coeff(i) || v <= s.lo.coeff(i)) {
      add_to_w(s, i, v >= s.hi.coeff(i) ? std::int8_t{1} : std::int8_t{-1});
    } else {
      s.x.coeffRef(i) = v;
    }
  }
  return true;
}

/// Ratio test against the bounds and rows that are not held, then x <- x + alpha step. True if a bound or row blocked
/// the step (alpha < 1): it is then held (added to W).
template <typename State>
[[nodiscard]] inline bool move_to_first_blocking_bound(State& s) noexcept {
  constexpr int kN = State::kN;
  // (With locked rows, a bound that does not move on Z up to rounding is no constraint: drop_bounds_constant_on_z.)
  const double thr = (s.clean_task_rows ? 2e-10 : 1e-12) * s.step.cwiseAbs().maxCoeff();
  double alpha = 1.0;
  int block = -1;
  std::int8_t block_side = 0;
  for (int i = 0; i < kN; ++i) {
    const auto ui = to_index(i);
    if (s.locked[ui] || s.in_working_set[ui]) continue;
    const double di = s.step.coeff(i);
    if (di > thr) {
      const double room = s.hi.coeff(i) - s.x.coeff(i);
      if (room < alpha * di) {
        alpha = dmax(0.0, room / di);
        block = i;
        block_side = 1;
      }
    } else if (di < -thr) {
      const double room = s.lo.coeff(i) - s.x.coeff(i);
      if (room > alpha * di) {
        alpha = dmax(0.0, room / di);
        block = i;
        block_side = -1;
      }
    }
  }
  if (s.row_count > 0) ratio_test_rows(s, alpha, block);
  for (int i = 0; i < kN; ++i) {
    const auto ui = to_index(i);
    if (s.locked[ui] || s.in_working_set[ui]) continue;  // held variables stay exactly on their bound
    const double v = s.x.coeff(i) + alpha * s.step.coeff(i);
    s.x.coeffRef(i) = dmin(dmax(v, s.lo.coeff(i)), s.hi.coeff(i));
  }
  if (block < 0) return false;
  if (block >= kN) {
    hold_blocking_row(s, block - kN);
  } else {
    add_to_w(s, block, block_side);
  }
  return true;
}

/// KKT check at the optimum of the current face: the held variable with the most negative multiplier below
/// `release_below` (< 0), or -1 if there is none (the level is optimal).
template <typename State>
[[nodiscard]] inline int bound_to_release(const State& s, double release_below) noexcept {
  int worst = -1;
  double wl = release_below;
  for (int c = 0; c < s.working_size; ++c) {
    const int var = s.working_set[to_index(c)];
    const double l = s.multiplier[to_index(var)];
    if (l < wl) {
      wl = l;
      worst = var;
    }
  }
  return worst;
}

/// Primal active-set iterations of one level until its KKT conditions hold. False if Settings::max_iterations ran
/// out first (s.limit_hit).
template <int M, typename State>
[[nodiscard]] inline bool active_set_loop(State& s, const Settings& cfg, const Eigen::Matrix<double, M, State::kN>* a,
                                          const Eigen::Matrix<double, M, 1>& b, double gscale,
                                          bool seed_working_set) noexcept {
  for (;;) {
    if (s.iterations >= cfg.max_iterations) {
      s.limit_hit = true;
      return false;
    }
    ++s.iterations;
    const bool range_step = face_least_squares_step<M>(s, cfg.rank_tolerance);
    if (seed_working_set) {
      seed_working_set = false;
      if (seed_working_set_from_step(s)) {
        update_residual<M>(s, a, b);
        continue;
      }
    }
    const bool blocked = move_to_first_blocking_bound(s);
    update_residual<M>(s, a, b);
    if (blocked) continue;
    // At the optimum of the current face: check the multipliers (the range-space step already gave them).
    if (!range_step) compute_multipliers<M>(s);
    const int worst = bound_to_release(s, -cfg.dual_tolerance * gscale);
    if (worst < 0) return true;
    remove_from_w(s, worst);
  }
}

/// Locks the strongly active bounds (multiplier > lock_above): lower levels must not move them (that would raise
/// this level's objective). They leave W; the rest of W is the next level's start. Returns how many, in `newly`.
template <typename State>
[[nodiscard]] inline int lock_strongly_active_bounds(State& s, double lock_above, int level,
                                                     std::array<int, State::kIds>& newly) noexcept {
  int nl = 0;
  for (int c = 0; c < s.working_size; ++c) {
    const int var = s.working_set[to_index(c)];
    if (s.multiplier[to_index(var)] > lock_above) newly[to_index(nl++)] = var;
  }
  for (int k = 0; k < nl; ++k) {
    const int var = newly[to_index(k)];
    const std::int8_t sd = s.bound_side[to_index(var)];
    remove_from_w(s, var);
    s.bound_side[to_index(var)] = sd;
    s.locked[to_index(var)] = true;
    if (var < State::kN) {
      s.locked_at[to_index(var)] = static_cast<std::int8_t>(level);
    } else {
      s.clean_task_rows = true;
    }
  }
  return nl;
}

/// Z <- Z null([Y_L; A Z]) for the lower levels, Y_L the rows of the `nl` variables just locked (`newly`).
template <int M, typename State>
inline void shrink_basis_for_lower_levels(State& s, const Settings& cfg, const Eigen::Matrix<double, M, State::kN>& a,
                                          const std::array<int, State::kIds>& newly, int nl) noexcept {
  s.held_qr_cols = 0;  // held_qr is reused below for Y_L', and Z changes
  // A Z with full column rank leaves no freedom for any lower level, whatever is locked: prove it before paying
  // for a basis shrink (the usual end of the last task level).
  if (s.range_space || (s.basis_dim <= M && factor_task_gram<M>(s, s.gram))) {
    s.basis_dim = 0;
    return;
  }
  if (nl > 0) {
    if (s.basis_is_selection && s.row_count > 0) {
      for (int c = 0; c < nl; ++c)
        if (newly[to_index(c)] >= State::kN) leave_selection_mode(s);  // a locked row is no column selection
    }
    if (s.basis_is_selection) {
      int k = 0;
      for (int j = 0; j < s.basis_dim; ++j) {
        const int var = s.selected_var[to_index(j)];
        if (s.locked[to_index(var)]) continue;
        for (int i = 0; i < M; ++i) s.task_in_basis.coeffRef(i, k) = s.task_in_basis.coeff(i, j);
        s.selected_var[to_index(k++)] = var;
      }
      s.basis_dim = k;
    } else {
      for (int c = 0; c < nl; ++c) {
        const int id = newly[to_index(c)];
        if (id < State::kN) {
          for (int i = 0; i < s.basis_dim; ++i) s.held_qr.m.coeffRef(i, c) = s.basis.coeff(id, i);
        } else {
          auto col = s.held_qr.m.col(c);
          row_in_basis(s, id - State::kN, col);
        }
      }
      s.held_qr.factor_select(s.basis_dim, nl, 1e-9);
      shrink_z(s, s.held_qr, s.held_qr.rank, s.basis_dim - s.held_qr.rank);
      project_task<M>(s, &a);
    }
  }
  if (s.clean_task_rows) zero_negligible_task_rows<M>(s, &a);
  if (s.basis_dim == 0) return;
  if (nl > 0 && s.basis_dim <= M && factor_task_gram<M>(s, s.gram)) {
    s.basis_dim = 0;
    return;
  }
  // Z <- Z null(A Z): QR of (A Z)' (r x M) keeping the independent task rows (in order; a row whose part
  // orthogonal to the previous ones is below rank_tolerance of its norm is dependent); Q's trailing columns span
  // the nullspace.
  for (int i = 0; i < M; ++i)
    for (int j = 0; j < s.basis_dim; ++j) s.task_qr.m.coeffRef(j, i) = s.task_in_basis.coeff(i, j);
  s.task_qr.factor_select(s.basis_dim, M, std::sqrt(cfg.rank_tolerance));
  const int rho = s.task_qr.rank;
  if (rho == 0) return;
  if (rho >= s.basis_dim) {
    s.basis_dim = 0;
    return;
  }
  shrink_z(s, s.task_qr, rho, s.basis_dim - rho);
}

/// Level end: lock the strongly active bounds and shrink Z to what the lower levels may still use (the tie-break
/// level, a == nullptr, leaves no freedom).
template <int M, typename State>
inline void commit_level(State& s, const Settings& cfg, const Eigen::Matrix<double, M, State::kN>* a, int level,
                         double gscale) noexcept {
  std::array<int, State::kIds> newly{};
  const int nl = lock_strongly_active_bounds(s, cfg.lock_tolerance * gscale, level, newly);
  if (a == nullptr) {
    s.basis_dim = 0;
    return;
  }
  shrink_basis_for_lower_levels<M>(s, cfg, *a, newly, nl);
}

/// Solves one level. `a == nullptr` is the identity (tie-break) level with target b. update_z: lock and shrink Z.
template <int M, typename State>
inline void run_level(State& s, const Settings& cfg, const Eigen::Matrix<double, M, State::kN>* a,
                      const Eigen::Matrix<double, M, 1>& b, int level, bool update_z, bool seed_working_set) noexcept {
  const double gscale = gradient_scale<M>(s, a, b);
  assemble_level<M>(s, a, b);
  if (!active_set_loop<M>(s, cfg, a, b, gscale, seed_working_set)) return;  // iteration limit: no commit
  if (update_z) commit_level<M>(s, cfg, a, level, gscale);
}

template <int M, int N>
[[nodiscard]] inline double objective(const Eigen::Matrix<double, M, N>& a, const Eigen::Matrix<double, M, 1>& b,
                                      const Eigen::Matrix<double, N, 1>& x) noexcept {
  Eigen::Matrix<double, M, 1> acc = a.col(0) * x.coeff(0) - b;
  for (int k = 1; k < N; ++k) acc += a.col(k) * x.coeff(k);
  return acc.squaredNorm();
}

/// Pass start for the first `row_count` inequality rows: bounds d, nothing held, locked or violated.
template <typename State, typename P>
inline void reset_rows(State& s, const P& p, int row_count) noexcept {
  s.row_count = row_count;
  s.row_c = &p.c;
  s.clean_task_rows = false;
  for (int i = 0; i < s.row_count; ++i) {
    const auto id = to_index(State::kN + i);
    s.row_abs_sum.coeffRef(i) = p.c.row(i).cwiseAbs().sum();
    s.row_bound.coeffRef(i) = p.d.coeff(i);
    s.row_violated[to_index(i)] = false;
    s.locked[id] = false;
    s.in_working_set[id] = false;
    s.bound_side[id] = 0;
    s.multiplier[id] = 0.0;
  }
}

/// The next solve's warm start (and the row-aware pass's start): the side of every bound held or locked at x.
template <typename State>
inline void remember_working_set(State& s) noexcept {
  for (int i = 0; i < State::kN; ++i) {
    const auto ui = to_index(i);
    const bool held = !s.fixed[ui] && (s.in_working_set[ui] || s.locked[ui]);
    s.prev_side[ui] = held ? s.bound_side[ui] : static_cast<std::int8_t>(0);
  }
}

/// Rounding floor of c_i x - d_i at x for the box-only answer's row check (relative to the terms of c_i x - d_i;
/// a hundredth of the row level's violation_floor, well inside the callers' 1e-9 row tolerance).
template <typename State, typename P>
[[nodiscard]] inline double row_met_floor(const State& s, const P& p, int row) noexcept {
  return 1e-12 * (p.c.row(row).cwiseAbs().dot(s.x.cwiseAbs().transpose()) + std::fabs(p.d.coeff(row)));
}

/// True iff x meets every row c_i x <= d_i (within row_met_floor).
template <typename State, typename P>
[[nodiscard]] inline bool box_answer_meets_rows(const State& s, const P& p) noexcept {
  for (int i = 0; i < p.row_count; ++i)
    if (p.c.row(i).dot(s.x.transpose()) - p.d.coeff(i) > row_met_floor(s, p, i)) return false;
  return true;
}

/// At the box-only answer (every row met): the rows met with equality count as held (RowState::kActive), as a
/// row held at that point by the row-aware pass would (its multiplier is zero there).
template <typename State, typename P>
inline void hold_rows_met_with_equality(State& s, const P& p) noexcept {
  for (int i = 0; i < s.row_count; ++i) {
    if (p.d.coeff(i) - p.c.row(i).dot(s.x.transpose()) > row_met_floor(s, p, i)) continue;
    const auto id = to_index(State::kN + i);
    s.in_working_set[id] = true;
    s.bound_side[id] = 1;
  }
}

/// Result fields of the rows at x (kInactive beyond row_count).
template <typename State, typename P, typename R>
inline void write_row_result(const State& s, const P& p, R& out) noexcept {
  out.row.fill(RowState::kInactive);
  out.row_violation = 0.0;
  out.active_rows = 0;
  for (int i = 0; i < s.row_count; ++i) {
    const auto id = to_index(State::kN + i);
    RowState st = RowState::kInactive;
    if (s.row_violated[to_index(i)] && s.locked[id]) {
      st = RowState::kRelaxed;
    } else if (s.in_working_set[id] || s.locked[id]) {
      st = RowState::kActive;
    }
    out.row[to_index(i)] = st;
    out.active_rows += st != RowState::kInactive ? 1 : 0;
    const double v = p.c.row(i).dot(s.x.transpose()) - p.d.coeff(i);
    out.row_violation += v > 0.0 ? v * v : 0.0;
    out.flags.rows_infeasible = out.flags.rows_infeasible || st == RowState::kRelaxed;
  }
}

}  // namespace detail
}  // namespace wbl::hqp

#include "wbl/hqp/detail/row_level.hpp"  // the inequality-row level, built from the level pieces above

namespace wbl::hqp {

template <int N, int... Rows>
Status Solver<N, Rows...>::configure(const Settings& cfg) noexcept {
  const auto tol_ok = [](double t) { return std::isfinite(t) && t > 0.0 && t <= 1e-3; };
  if (cfg.max_iterations < 1 || cfg.max_iterations > 1000 || !tol_ok(cfg.rank_tolerance) ||
      !tol_ok(cfg.dual_tolerance) || !tol_ok(cfg.lock_tolerance)) {
    return Status::kInvalidConfig;
  }
  settings_ = cfg;
  return Status::kOk;
}

/// One pass of the hierarchy over the first `row_count` of the problem's rows (0: the box-only solver): the box
/// (repaired), the start (warm: s.prev_x and s.prev_side; cold: the box midpoint), the inequality-row level, the task
/// levels and the tie-break. Its iterations add to s.iterations. Returns the freedom left after the task levels.
template <int N, int... Rows>
int Solver<N, Rows...>::run_pass(const ProblemType& p, bool warm, int row_count, bool& box_repaired) noexcept {
  auto& s = state_;
  constexpr auto kIdx = std::make_index_sequence<sizeof...(Rows)>{};
  s.limit_hit = false;
  s.working_size = 0;
  s.held_qr_cols = 0;
  s.basis_is_selection = true;
  s.basis_dim = 0;
  for (int i = 0; i < N; ++i) {
    const auto ui = to_index(i);
    double lo = p.lo.coeff(i);
    double hi = p.hi.coeff(i);
    if (lo > hi) {  // inconsistent box: the midpoint violates both bounds least (minimax), flagged
      const double mid = 0.5 * (lo + hi);
      lo = mid;
      hi = mid;
      box_repaired = true;
    }
    s.lo.coeffRef(i) = lo;
    s.hi.coeffRef(i) = hi;
    s.fixed[ui] = lo == hi;
    s.locked[ui] = s.fixed[ui];
    s.locked_at[ui] = -1;
    s.in_working_set[ui] = false;
    s.bound_side[ui] = 0;
    s.multiplier[ui] = 0.0;
    if (s.fixed[ui]) {
      s.x.coeffRef(i) = lo;
      continue;
    }
    s.selected_var[to_index(s.basis_dim++)] = i;
    if (warm) {
      const std::int8_t ps = s.prev_side[ui];
      if (ps != 0) {
        detail::add_to_w(s, i, ps);
      } else {
        s.x.coeffRef(i) = detail::dmin(detail::dmax(s.prev_x.coeff(i), lo), hi);
      }
    } else {
      s.x.coeffRef(i) = 0.5 * (lo + hi);
    }
  }
  detail::reset_rows(s, p, row_count);
  if (s.row_count > 0 && s.basis_dim > 0) detail::run_row_level(s, settings_);

  // clang-format 14 splits an immediately invoked template lambda (llvm-project#68913)
  // clang-format off
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    ((s.limit_hit || s.basis_dim == 0
          ? void()
          : detail::run_level<ProblemType::kRows[K]>(
                s, settings_, &std::get<K>(p.levels).a, std::get<K>(p.levels).b, static_cast<int>(K),
                static_cast<int>(K) + 1 < kLevels || settings_.tie_break, K == 0 && !warm)),
     ...);
  }(kIdx);
  // clang-format on
  const int free_dim = s.basis_dim;
  if (settings_.tie_break && !s.limit_hit && s.basis_dim > 0) {
    detail::run_level<N>(s, settings_, static_cast<const Eigen::Matrix<double, N, N>*>(nullptr), p.x_tie, kLevels,
                         false, false);
  }

  return free_dim;
}

template <int N, int... Rows>
Status Solver<N, Rows...>::solve(const ProblemType& p, ResultType& out) noexcept {
  auto& s = state_;
  constexpr auto kIdx = std::make_index_sequence<sizeof...(Rows)>{};

  bool finite = detail::all_finite(p.lo) && detail::all_finite(p.hi) && detail::all_finite(p.x_tie);
  const bool rows_valid = p.row_count >= 0 && p.row_count <= ProblemType::kMaxRows;
  if (rows_valid && p.row_count > 0) {
    finite = finite && detail::all_finite(p.c.topRows(p.row_count)) && detail::all_finite(p.d.head(p.row_count));
  }
  finite = finite && rows_valid;
  // clang-format 14 splits an immediately invoked template lambda (llvm-project#68913)
  // clang-format off
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    ((finite = finite && detail::all_finite(std::get<K>(p.levels).a) && detail::all_finite(std::get<K>(p.levels).b)),
     ...);
  }(kIdx);
  // clang-format on
  out.flags = Flags{};
  if (!finite) {
    out.x.setZero();
    out.outcome = Outcome::kInvalidInput;
    out.flags.invalid_input = true;
    out.iterations = 0;
    out.screening_iterations = 0;
    out.objective.fill(0.0);
    out.bound.fill(BoundState::kFree);
    out.locked_at.fill(-1);
    out.active_bounds = 0;
    out.free_dim = 0;
    out.row.fill(RowState::kInactive);
    out.row_violation = 0.0;
    out.active_rows = 0;
    s.row_count = 0;
    s.warm_valid = false;
    s.prev_rows_held = false;
    return Status::kInvalidArgument;
  }

  s.iterations = 0;
  out.screening_iterations = 0;
  const bool warm = settings_.warm_start && s.warm_valid;
  out.flags.warm_started = warm;
  // Along a trajectory (warm start) whose previous answer held rows, the box-only answer almost surely violates one
  // now: go straight to the row-aware pass (the same answer, without the screening).
  const bool screen = p.row_count > 0 && !(warm && s.prev_rows_held);
  int free_dim = run_pass(p, warm, screen ? 0 : p.row_count, out.flags.box_repaired);
  if (screen) {
    // The rows are the top priority: if the box-only hierarchy's answer meets every row, it lies in the rows'
    // optimal set (zero violation) and is optimal for every level over that smaller feasible set, so it is the
    // answer with the rows too. Only a violated row (or a box-only pass that ran out of iterations) pays for the
    // row-aware pass, which starts again from the same start with its own Settings::max_iterations: the box-only
    // pass was a screening whose iterate it discards (Result::screening_iterations).
    if (s.limit_hit || !detail::box_answer_meets_rows(s, p)) {
      out.screening_iterations = s.iterations;
      s.iterations = 0;
      out.flags.box_repaired = false;
      free_dim = run_pass(p, warm, p.row_count, out.flags.box_repaired);
    } else {
      detail::reset_rows(s, p, p.row_count);
      detail::hold_rows_met_with_equality(s, p);
    }
  }

  out.x = s.x;
  out.iterations = s.iterations;
  out.outcome = s.limit_hit ? Outcome::kIterationLimit : Outcome::kOptimal;
  out.flags.iteration_limit = s.limit_hit;
  out.free_dim = free_dim;
  out.active_bounds = 0;
  for (int i = 0; i < N; ++i) {
    const auto ui = to_index(i);
    BoundState b = BoundState::kFree;
    if (s.fixed[ui]) {
      b = BoundState::kFixed;
    } else if (s.in_working_set[ui] || s.locked[ui]) {
      b = s.bound_side[ui] > 0 ? BoundState::kUpper : BoundState::kLower;
    }
    out.bound[ui] = b;
    out.locked_at[ui] = s.fixed[ui] ? static_cast<std::int8_t>(-1) : s.locked_at[ui];
    out.active_bounds += b != BoundState::kFree ? 1 : 0;
  }
  detail::remember_working_set(s);
  // clang-format 14 splits an immediately invoked template lambda (llvm-project#68913)
  // clang-format off
  [&]<std::size_t... K>(std::index_sequence<K...>) {
    ((out.objective[K] = detail::objective(std::get<K>(p.levels).a, std::get<K>(p.levels).b, s.x)), ...);
    ((out.flags.level_unreachable =
          out.flags.level_unreachable ||
          std::sqrt(out.objective[K]) > 1e-9 * (1.0 + std::get<K>(p.levels).b.template lpNorm<Eigen::Infinity>())),
     ...);
  }(kIdx);
  // clang-format on
  detail::write_row_result(s, p, out);
  s.prev_rows_held = out.active_rows > 0;
  s.row_c = nullptr;
  s.prev_x = s.x;
  s.warm_valid = true;
  return Status::kOk;
}

}  // namespace wbl::hqp
