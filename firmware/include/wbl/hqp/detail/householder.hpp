#pragma once
/// @file householder.hpp
/// Small fixed-capacity Householder QR: R on and above the diagonal of `m`, the reflector vectors in `u` (full length,
/// zero-padded), one tau per reflector. Hand-written because Eigen's rank-revealing decompositions reference malloc;
/// the sizes here are at most 10 x 16, so plain loops are as fast as anything blocked.
#include <array>
#include <cmath>

#include <Eigen/Core>

#include "wbl/index.hpp"

namespace wbl::hqp::detail {

template <int MaxR, int MaxC>
struct HouseholderQr {
  /// Input columns on entry; R on and above the diagonal on exit (below it: stale, not used). Entries outside the
  /// rows x cols in use are stale but always finite (zero from construction, then earlier factors): the padded
  /// products below multiply them by exact zeros.
  Eigen::Matrix<double, MaxR, MaxC> m = Eigen::Matrix<double, MaxR, MaxC>::Zero();
  /// Reflector k as a full-length vector: zero above row k and from `rows` on, u(k, k) = 1, so every reflection is
  /// one fixed-size (unrolled, vectorised) dot and axpy.
  Eigen::Matrix<double, MaxR, MaxC> u = Eigen::Matrix<double, MaxR, MaxC>::Zero();
  std::array<double, MaxC> tau{};
  std::array<int, MaxC> perm{};  ///< factor column k holds input column perm[k]
  int rows = 0;
  int cols = 0;
  int rank = 0;  ///< number of reflectors (= accepted/independent columns)

  /// Builds reflector k from m(k:rows, k) into u(:, k) and tau[k]; R(k, k) goes to m(k, k). Returns |R(k,k)|.
  double make_reflector(int k) noexcept {
    double sq = 0.0;
    for (int i = k + 1; i < rows; ++i) sq += m.coeff(i, k) * m.coeff(i, k);
    const double alpha = m.coeff(k, k);
    if (sq == 0.0) {  // already triangular in this column: identity reflector
      tau[to_index(k)] = 0.0;
      return std::fabs(alpha);
    }
    const double norm = std::sqrt(alpha * alpha + sq);
    const double beta = alpha >= 0.0 ? -norm : norm;
    tau[to_index(k)] = (beta - alpha) / beta;
    const double inv = 1.0 / (alpha - beta);
    auto uk = u.col(k);
    uk.setZero();
    uk.coeffRef(k) = 1.0;
    for (int i = k + 1; i < rows; ++i) uk.coeffRef(i) = m.coeff(i, k) * inv;
    m.coeffRef(k, k) = beta;
    return norm;
  }

  /// Applies reflector k to column c of m (only rows k..rows-1 change: u is zero elsewhere).
  void reflect_column(int k, int c) noexcept {
    auto col = m.col(c);
    reflect(k, col);
  }

  /// Rank-revealing QR with column pivoting (largest remaining column norm first). Stops when the largest remaining
  /// norm is <= rel_tol * (largest initial norm) or <= abs_tol; rank = reflectors built. Columns beyond rank are not
  /// triangular.
  void factor_pivoted(int r, int c, double rel_tol, double abs_tol = 0.0) noexcept {
    rows = r;
    cols = c;
    rank = 0;
    std::array<double, MaxC> norms{};
    for (int j = 0; j < c; ++j) {
      perm[to_index(j)] = j;
      double s = 0.0;
      for (int i = 0; i < r; ++i) s += m.coeff(i, j) * m.coeff(i, j);
      norms[to_index(j)] = s;
    }
    double first = 0.0;
    const int kmax = r < c ? r : c;
    for (int k = 0; k < kmax; ++k) {
      int best = k;
      double bn = -1.0;
      for (int j = k; j < c; ++j) {
        // Recomputed norms (not downdated): exact and cheap at these sizes.
        double s = 0.0;
        for (int i = k; i < r; ++i) s += m.coeff(i, j) * m.coeff(i, j);
        norms[to_index(j)] = s;
        if (s > bn) {
          bn = s;
          best = j;
        }
      }
      const double nrm = std::sqrt(bn);
      if (k == 0) first = nrm;
      if (nrm <= rel_tol * first || nrm <= abs_tol || nrm == 0.0) break;
      if (best != k) {
        for (int i = 0; i < r; ++i) {
          const double t = m.coeff(i, k);
          m.coeffRef(i, k) = m.coeff(i, best);
          m.coeffRef(i, best) = t;
        }
        const int tp = perm[to_index(k)];
        perm[to_index(k)] = perm[to_index(best)];
        perm[to_index(best)] = tp;
      }
      make_reflector(k);
      for (int j = k + 1; j < c; ++j) reflect_column(k, j);
      rank = k + 1;
    }
  }

  /// Left-looking QR that keeps input columns in order and skips every column whose component orthogonal to the
  /// accepted ones is <= rel_tol * its own norm (linearly dependent). Accepted columns are compacted to the front;
  /// perm lists their input indices; rank = accepted count. `start` > 0 continues an earlier factor of the same r
  /// rows whose first `start` columns were all accepted (perm[k] = k there): being left-looking, those columns'
  /// reflectors and R are what a factor from scratch would compute, bit for bit.
  void factor_select(int r, int c, double rel_tol, int start = 0) noexcept {
    rows = r;
    cols = c;
    rank = start;
    for (int j = start; j < c; ++j) {
      if (rank >= r) break;
      double n0 = 0.0;
      for (int i = 0; i < r; ++i) n0 += m.coeff(i, j) * m.coeff(i, j);
      if (rank != j) {
        for (int i = 0; i < r; ++i) m.coeffRef(i, rank) = m.coeff(i, j);
      }
      for (int k = 0; k < rank; ++k) reflect_column(k, rank);
      double s = 0.0;
      for (int i = rank; i < r; ++i) s += m.coeff(i, rank) * m.coeff(i, rank);
      if (n0 == 0.0 || s <= rel_tol * rel_tol * n0) continue;  // dependent: rejected
      perm[to_index(rank)] = j;
      make_reflector(rank);
      ++rank;
    }
    cols = rank;
  }

  /// v <- Q' v (v has `rows` entries).
  template <typename V>
  void apply_qt(V& v) const noexcept {
    for (int k = 0; k < rank; ++k) reflect(k, v);
  }

  /// v <- Q v.
  template <typename V>
  void apply_q(V& v) const noexcept {
    for (int k = rank - 1; k >= 0; --k) reflect(k, v);
  }

  /// v <- H_k v with the k-th stored reflector H_k = I - tau_k u_k u_k'.
  template <typename V>
  void reflect(int k, V& v) const noexcept {
    const double t = tau[to_index(k)];
    if (t == 0.0) return;
    static_assert(V::RowsAtCompileTime == MaxR, "reflect() works on full-length (MaxR) vectors");
    const auto uk = u.col(k);
    const double w = t * uk.dot(v);
    v -= w * uk;
  }

  /// Solves R(0:n,0:n) y = c in place (upper triangular back substitution).
  template <typename V>
  void solve_r(V& c, int n) const noexcept {
    for (int i = n - 1; i >= 0; --i) {
      double s = c.coeff(i);
      for (int j = i + 1; j < n; ++j) s -= m.coeff(i, j) * c.coeff(j);
      c.coeffRef(i) = s / m.coeff(i, i);
    }
  }

  /// Solves R(0:n,0:n)' y = c in place (forward substitution).
  template <typename V>
  void solve_rt(V& c, int n) const noexcept {
    for (int i = 0; i < n; ++i) {
      double s = c.coeff(i);
      for (int j = 0; j < i; ++j) s -= m.coeff(j, i) * c.coeff(j);
      c.coeffRef(i) = s / m.coeff(i, i);
    }
  }
};

}  // namespace wbl::hqp::detail
