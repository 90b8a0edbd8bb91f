// The KKT oracle's definitions (hqp_kkt.hpp documents them).
#include "hqp_kkt.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace wbl::hqp::testing {

/// Lawson-Hanson: min ||C l - d|| s.t. l >= 0. Returns the residual vector's inf-norm; l out.
double nnls(const Eigen::MatrixXd& c, const Eigen::VectorXd& d, Eigen::VectorXd& l) {
  const int n = static_cast<int>(c.cols());
  l = Eigen::VectorXd::Zero(n);
  if (n == 0) return d.lpNorm<Eigen::Infinity>();
  std::vector<bool> in_p(static_cast<std::size_t>(n), false);
  const double tol = 1e-14 * (1.0 + c.norm() * d.norm());
  for (int outer = 0; outer < 3 * n + 3; ++outer) {
    const Eigen::VectorXd w = c.transpose() * (d - c * l);
    int j = -1;
    double best = tol;
    for (int i = 0; i < n; ++i)
      if (!in_p[static_cast<std::size_t>(i)] && w(i) > best) {
        best = w(i);
        j = i;
      }
    if (j < 0) break;
    in_p[static_cast<std::size_t>(j)] = true;
    for (int inner = 0; inner < 3 * n + 3; ++inner) {
      std::vector<int> idx;
      for (int i = 0; i < n; ++i)
        if (in_p[static_cast<std::size_t>(i)]) idx.push_back(i);
      Eigen::MatrixXd cp(c.rows(), static_cast<Eigen::Index>(idx.size()));
      for (std::size_t k = 0; k < idx.size(); ++k) cp.col(static_cast<Eigen::Index>(k)) = c.col(idx[k]);
      const Eigen::VectorXd sp = cp.completeOrthogonalDecomposition().solve(d);
      Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
      for (std::size_t k = 0; k < idx.size(); ++k) s(idx[k]) = sp(static_cast<Eigen::Index>(k));
      bool pos = true;
      for (int i : idx) pos = pos && s(i) > 0.0;
      if (pos) {
        l = s;
        break;
      }
      double alpha = 1.0;
      int blocking = -1;
      for (int i : idx)
        if (s(i) <= 0.0 && l(i) / (l(i) - s(i)) <= alpha) {
          alpha = l(i) / (l(i) - s(i));
          blocking = i;
        }
      l += alpha * (s - l);
      // The blocking index leaves P at exactly zero: rounding in the interpolation can leave it at a tiny positive
      // value (seen: 3e-241), which keeps it in P forever and stalls the method far from the NNLS optimum.
      if (blocking >= 0) l(blocking) = 0.0;
      for (int i : idx)
        if (l(i) <= 1e-300) {
          in_p[static_cast<std::size_t>(i)] = false;
          l(i) = 0.0;
        }
    }
  }
  return (d - c * l).lpNorm<Eigen::Infinity>();
}

/// Orthonormal basis of null(M) (M may have zero rows) by SVD with a relative rank threshold.
Eigen::MatrixXd null_basis(const Eigen::MatrixXd& m, int n, double rel) {
  if (m.rows() == 0) return Eigen::MatrixXd::Identity(n, n);
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv(i) > rel * std::max(1.0, sv(0))) ++rank;
  return svd.matrixV().rightCols(n - rank);
}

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
                    const Eigen::VectorXd& d_rows, const Eigen::VectorXd& x, double lock_rel, double row_rel) {
  const int n = static_cast<int>(x.size());
  const int m = static_cast<int>(c_rows.rows());
  KktReport rep;
  Eigen::VectorXd lo = lo_in, hi = hi_in;
  for (int i = 0; i < n; ++i)
    if (lo(i) > hi(i)) lo(i) = hi(i) = 0.5 * (lo(i) + hi(i));  // the solver's documented repair
  std::vector<int> side(static_cast<std::size_t>(n), 0);  // -1 lower, +1 upper, 2 fixed
  for (int i = 0; i < n; ++i) {
    rep.primal = std::max({rep.primal, lo(i) - x(i), x(i) - hi(i)});
    const double tb = 1e-9 * (hi(i) - lo(i)) + 1e-12 * (1.0 + std::fabs(x(i)));
    if (hi(i) - lo(i) <= 0.0) side[static_cast<std::size_t>(i)] = 2;
    else if (x(i) - lo(i) <= tb) side[static_cast<std::size_t>(i)] = -1;
    else if (hi(i) - x(i) <= tb) side[static_cast<std::size_t>(i)] = 1;
  }
  // Rows: 1 violated (the rows level's task), 0 met with equality (sign-constrained below), -1 met strictly.
  std::vector<int> row_state(static_cast<std::size_t>(m), -1);
  std::vector<bool> row_locked(static_cast<std::size_t>(m), false);
  std::vector<std::pair<Eigen::MatrixXd, Eigen::VectorXd>> levels;
  if (m > 0) {
    std::vector<int> viol;
    for (int i = 0; i < m; ++i) {
      const double r = c_rows.row(i).dot(x) - d_rows(i);
      const double tol = row_rel * (std::fabs(d_rows(i)) + c_rows.row(i).cwiseAbs().dot(x.cwiseAbs())) + 1e-14;
      int& st = row_state[static_cast<std::size_t>(i)];
      st = r > tol ? 1 : (r >= -tol ? 0 : -1);
      if (st == 1) viol.push_back(i);
    }
    Eigen::MatrixXd av(static_cast<Eigen::Index>(viol.size()), n);
    Eigen::VectorXd bv(static_cast<Eigen::Index>(viol.size()));
    for (std::size_t k = 0; k < viol.size(); ++k) {
      av.row(static_cast<Eigen::Index>(k)) = c_rows.row(viol[k]);
      bv(static_cast<Eigen::Index>(k)) = d_rows(viol[k]);
    }
    if (viol.empty()) {  // a zero level: the check is trivially met, the rows stay inequalities
      av = Eigen::MatrixXd::Zero(1, n);
      bv = Eigen::VectorXd::Zero(1);
    }
    levels.emplace_back(av, bv);
  }
  const int first_task = m > 0 ? 1 : 0;
  for (const auto& l : levels_in) levels.push_back(l);
  std::vector<bool> locked(static_cast<std::size_t>(n), false);
  for (int i = 0; i < n; ++i) locked[static_cast<std::size_t>(i)] = side[static_cast<std::size_t>(i)] == 2;
  Eigen::MatrixXd eq(0, n);
  for (std::size_t li = 0; li < levels.size(); ++li) {
    const auto& [a, b] = levels[li];
    KktLevel lv;
    // constraint rows: earlier tasks + locked unit rows + locked inequality rows
    int nl = 0;
    for (int i = 0; i < n; ++i) nl += locked[static_cast<std::size_t>(i)] ? 1 : 0;
    for (int i = 0; i < m; ++i) nl += row_locked[static_cast<std::size_t>(i)] ? 1 : 0;
    Eigen::MatrixXd mm(eq.rows() + nl, n);
    mm.topRows(eq.rows()) = eq;
    int r = static_cast<int>(eq.rows());
    for (int i = 0; i < n; ++i)
      if (locked[static_cast<std::size_t>(i)]) mm.row(r++) = Eigen::RowVectorXd::Unit(n, i);
    for (int i = 0; i < m; ++i)
      if (row_locked[static_cast<std::size_t>(i)]) mm.row(r++) = c_rows.row(i);
    const Eigen::MatrixXd z = null_basis(mm, n);
    const Eigen::VectorXd g = a.transpose() * (a * x - b);
    const double scale = a.norm() * (b.norm() + a.norm() * x.norm()) + 1e-300;
    // sign-constrained constraints: (x-space normal, sign), sign +1 at a lower bound, -1 at an upper bound / a row
    std::vector<std::pair<Eigen::VectorXd, int>> w;  // (normal, bound var or -1 - row)
    std::vector<int> w_id;
    for (int i = 0; i < n; ++i) {
      const int sd = side[static_cast<std::size_t>(i)];
      if (!locked[static_cast<std::size_t>(i)] && (sd == -1 || sd == 1)) {
        w.emplace_back((sd == -1 ? 1.0 : -1.0) * Eigen::VectorXd::Unit(n, i), i);
      }
    }
    if (static_cast<int>(li) >= first_task) {
      for (int i = 0; i < m; ++i)
        if (row_state[static_cast<std::size_t>(i)] == 0 && !row_locked[static_cast<std::size_t>(i)])
          w.emplace_back(-c_rows.row(i).transpose(), -1 - i);
    }
    lv.at_bound = static_cast<int>(w.size());
    Eigen::MatrixXd cm(z.cols(), static_cast<Eigen::Index>(w.size()));
    for (std::size_t k = 0; k < w.size(); ++k) cm.col(static_cast<Eigen::Index>(k)) = z.transpose() * w[k].first;
    const Eigen::VectorXd dd = z.transpose() * g;
    Eigen::VectorXd lam;
    lv.stationarity = nnls(cm, dd, lam) / scale;
    for (std::size_t k = 0; k < w.size(); ++k)
      if (lam(static_cast<Eigen::Index>(k)) > lock_rel * scale) {
        const int id = w[k].second;
        if (id >= 0) locked[static_cast<std::size_t>(id)] = true;
        else row_locked[static_cast<std::size_t>(-1 - id)] = true;
        ++lv.locked;
      }
    Eigen::MatrixXd eq2(eq.rows() + a.rows(), n);
    eq2 << eq, a;
    eq = eq2;
    rep.levels.push_back(lv);
  }
  return rep;
}

/// Lexicographic KKT check of the box-only problem. `levels` = (A_k, b_k) in priority order.
KktReport check_kkt(const std::vector<std::pair<Eigen::MatrixXd, Eigen::VectorXd>>& levels,
                    const Eigen::VectorXd& lo_in, const Eigen::VectorXd& hi_in, const Eigen::VectorXd& x,
                    double lock_rel) {
  return check_kkt(levels, lo_in, hi_in, Eigen::MatrixXd(0, x.size()), Eigen::VectorXd(0), x, lock_rel);
}

}  // namespace wbl::hqp::testing
