#pragma once
/// @file hqp_kkt.hpp
/// Test oracle (dynamic Eigen, SVD nullspaces, Lawson-Hanson NNLS): lexicographic KKT residuals of a candidate
/// solution x, computed from x and the problem alone (no solver internals), so it can grade our solver and ALGLIB
/// alike. Compiled once (hqp_kkt.cpp, the wbl_hqp_kkt test library): its dynamic-size Eigen decompositions are
/// the costly part of every test unit that grades with it.
///
/// Inequality rows C x <= d (optional) add their own level first: see the row-aware check_kkt below.
/// Level k is checked on S(k-1) = {box, A_j x' = A_j x (j < k), bounds locked by earlier levels fixed}:
///   Z = null([A_0..A_{k-1}; E_locked]),   Z' g_k = Z' sum_{i at a bound, not locked} s_i lambda_i e_i,  lambda >= 0
/// with g_k = A_k'(A_k x - b_k). The stationarity residual is the NNLS residual (zero iff KKT holds), relative to
/// |A_k|_F (|b_k| + |A_k|_F |x|). Bounds with lambda_i > lock_rel * scale are locked for the next level.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace wbl::hqp::testing {

struct KktLevel {
  double stationarity = 0.0;  ///< relative NNLS residual (inf-norm)
  int at_bound = 0;           ///< sign-constrained bounds at this level
  int locked = 0;             ///< bounds this level locks for the next
};

struct KktReport {
  double primal = 0.0;  ///< max box violation [units of x]
  std::vector<KktLevel> levels;
  [[nodiscard]] double worst() const {
    double w = 0.0;
    for (const auto& l : levels) w = std::max(w, l.stationarity);
    return w;
  }
};

/// Lawson-Hanson: min ||C l - d|| s.t. l >= 0. Returns the residual vector's inf-norm; l out.
double nnls(const Eigen::MatrixXd& c, const Eigen::VectorXd& d, Eigen::VectorXd& l);

/// Orthonormal basis of null(M) (M may have zero rows) by SVD with a relative rank threshold.
Eigen::MatrixXd null_basis(const Eigen::MatrixXd& m, int n, double rel = 1e-10);

/// Lexicographic KKT check with inequality rows C x <= d above the levels (C may have zero rows: the box-only check).
/// `levels` = (A_k, b_k) in priority order (append (I, x_tie) to check the tie-break).
///
/// Rows: the first reported level is the rows' own, min ||max(0, C x - d)||^2 over the box: its task is the rows
/// violated at x (c_i x - d_i > row_tol_i) and only the bounds are sign-constrained (a met row costs nothing to first
/// order). The violated rows then join the equality rows of every lower level (they keep their minimal violation),
/// and a met row at c_i x = d_i (within row_tol_i) is sign-constrained at every lower level like a bound (column
/// -Z' c_i'), locked when its multiplier exceeds lock_rel * scale. With zero rows no level is added.
KktReport check_kkt(const std::vector<std::pair<Eigen::MatrixXd, Eigen::VectorXd>>& levels_in,
                    const Eigen::VectorXd& lo_in, const Eigen::VectorXd& hi_in, const Eigen::MatrixXd& c_rows,
                    const Eigen::VectorXd& d_rows, const Eigen::VectorXd& x, double lock_rel = 1e-7,
                    double row_rel = 1e-8);

/// Lexicographic KKT check of the box-only problem. `levels` = (A_k, b_k) in priority order.
KktReport check_kkt(const std::vector<std::pair<Eigen::MatrixXd, Eigen::VectorXd>>& levels,
                    const Eigen::VectorXd& lo_in, const Eigen::VectorXd& hi_in, const Eigen::VectorXd& x,
                    double lock_rel = 1e-7);

/// Convenience for a two-level Problem (optionally with the tie-break level).
template <typename P>
KktReport check_kkt(const P& p, const Eigen::VectorXd& x, bool with_tie_break, double lock_rel = 1e-7) {
  std::vector<std::pair<Eigen::MatrixXd, Eigen::VectorXd>> lv;
  lv.emplace_back(p.template level<0>().a, p.template level<0>().b);
  if constexpr (P::kLevels > 1) lv.emplace_back(p.template level<1>().a, p.template level<1>().b);
  if (with_tie_break) lv.emplace_back(Eigen::MatrixXd::Identity(P::kVars, P::kVars), p.x_tie);
  const Eigen::MatrixXd c = p.c.topRows(p.row_count);
  const Eigen::VectorXd d = p.d.head(p.row_count);
  return check_kkt(lv, p.lo, p.hi, c, d, x, lock_rel);
}

}  // namespace wbl::hqp::testing
