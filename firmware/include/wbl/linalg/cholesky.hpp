#pragma once
/// @file cholesky.hpp
/// The firmware's Cholesky factorisation A = L L^T and its two triangular solves, on a caller-owned column-major
/// buffer (pointer + leading dimension ld; only the lower triangle is read and written). The HQP uses it on its
/// small fixed-size Eigen matrices (data() and the compile-time outer stride), the KMP on its large run-time sized
/// systems inside fixed storage (kmp/detail/dense.hpp says why those avoid Eigen's decompositions).
///
/// Header-only so that the HQP's calls inline with a constant ld. O(1) memory, no heap, noexcept, no libm call but
/// sqrt.
///
/// One algorithm (column j of L = (A[j:, j] - sum_k L[j:, k] L[j, k]) / L[j, j], the update terms subtracted in
/// column order k = 0, 1, ...), with the summation order and the loop layout a compile-time choice, since the two
/// orders round differently and suit different sizes:
///  * SumOrder::kSequential computes each entry of L as its own dot product, row by row, the terms subtracted one at
///    a time from one accumulator (which stays in a register): the fewest instructions for systems of a few rows
///    (the HQP's, at most kDof), and the rounding the HQP's results (and the shipped scenario logs) were recorded
///    with;
///  * SumOrder::kBlocked eliminates column by column and applies four earlier columns per sweep in the factorisation
///    (each target element loaded and stored once per four updates, contiguous in memory) and sums the back
///    substitution's dot products in eight lanes (blocked_dot): for the KMP's systems of hundreds of rows.
/// The forward substitution rounds the same in both (every element is reduced term by term in column order); only
/// its loop layout follows the order: row-oriented for kSequential, column-oriented for kBlocked.
#include <cmath>
#include <limits>

namespace wbl::linalg {

enum class SumOrder { kSequential, kBlocked };

/// Pivot acceptance: the pivot d of column j (its diagonal entry after elimination) is accepted iff d is finite,
/// d > 0, d > min_pivot and d > relative_to_diagonal * (column j's diagonal entry before elimination).
struct PivotFloor {
  double min_pivot = 0.0;             ///< absolute floor (the HQP: a fraction of the largest diagonal entry)
  double relative_to_diagonal = 0.0;  ///< floor relative to the pivot's own diagonal entry (the KMP's Schur system)
};

/// sum x[i] y[i] in eight partial sums (two 4-lane vectors) combined in a fixed order, then the tail: breaks the add
/// latency chain and vectorises without -ffast-math; the result does not depend on the instruction set.
[[nodiscard]] inline double blocked_dot(const double* __restrict x, const double* __restrict y, int n) noexcept {
  typedef double V4 __attribute__((vector_size(32)));
  V4 s0 = {0.0, 0.0, 0.0, 0.0};
  V4 s1 = s0;
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    V4 x0, x1, y0, y1;
    __builtin_memcpy(&x0, x + i, sizeof(V4));
    __builtin_memcpy(&x1, x + i + 4, sizeof(V4));
    __builtin_memcpy(&y0, y + i, sizeof(V4));
    __builtin_memcpy(&y1, y + i + 4, sizeof(V4));
    s0 += x0 * y0;
    s1 += x1 * y1;
  }
  double tail = 0.0;
  for (; i < n; ++i) tail += x[i] * y[i];
  const V4 s = s0 + s1;
  return ((s[0] + s[1]) + (s[2] + s[3])) + tail;
}

/// The pivot test of PivotFloor with its two absolute conditions (d > 0, d > min_pivot) as one, d > lower for
/// lower = max(0, min_pivot) (NaN when min_pivot is NaN, which rejects every pivot as d > NaN does), and finiteness
/// as d < +inf (d > lower already rejects NaN and -inf).
[[nodiscard]] inline double absolute_pivot_floor(PivotFloor floor) noexcept {
  return 0.0 > floor.min_pivot ? 0.0 : floor.min_pivot;
}
[[nodiscard]] inline bool pivot_accepted(double d, double diag0, double lower, double relative) noexcept {
  return d > lower && d < std::numeric_limits<double>::infinity() && d > relative * diag0;
}

/// In-place lower Cholesky of the leading n x n block. Returns false at the first pivot that `floor` rejects (the
/// buffer is then partially overwritten).
template <SumOrder Order>
[[nodiscard]] inline bool cholesky_lower(double* a, int n, int ld, PivotFloor floor) noexcept {
  const double lower = absolute_pivot_floor(floor);
  const double relative = floor.relative_to_diagonal;
  for (int j = 0; j < n; ++j) {
    double* __restrict t = a + static_cast<long>(j) * ld + j;  // column j from the diagonal down
    const double diag0 = t[0];
    const int len = n - j;
    if constexpr (Order == SumOrder::kSequential) {
      // Row j of L (left of the diagonal) is rj[k ld], k < j; entry (j + i, j) is the dot product of rows j + i and
      // j, its terms l_ik l_jk subtracted one at a time in one accumulator, then scaled by 1 / l_jj.
      const double* rj = a + j;
      double d = diag0;
      for (int k = 0; k < j; ++k) d -= rj[static_cast<long>(k) * ld] * rj[static_cast<long>(k) * ld];
      if (!pivot_accepted(d, diag0, lower, relative)) return false;
      const double ljj = std::sqrt(d);
      t[0] = ljj;
      const double inv = 1.0 / ljj;
      for (int i = 1; i < len; ++i) {
        const double* ri = rj + i;
        double v = t[i];
        for (int k = 0; k < j; ++k) v -= ri[static_cast<long>(k) * ld] * rj[static_cast<long>(k) * ld];
        t[i] = v * inv;
      }
    } else {
      int k = 0;
      for (; k + 4 <= j; k += 4) {
        const double* c0 = a + static_cast<long>(k) * ld + j;
        const double* c1 = c0 + ld;
        const double* c2 = c1 + ld;
        const double* c3 = c2 + ld;
        const double f0 = c0[0], f1 = c1[0], f2 = c2[0], f3 = c3[0];
        for (int i = 0; i < len; ++i) t[i] -= (f0 * c0[i] + f1 * c1[i]) + (f2 * c2[i] + f3 * c3[i]);
      }
      for (; k < j; ++k) {
        const double* ck = a + static_cast<long>(k) * ld + j;
        const double f = -ck[0];
        for (int i = 0; i < len; ++i) t[i] += f * ck[i];  // t - l_jk l_ik, exactly (negation is exact)
      }
      const double d = t[0];
      if (!pivot_accepted(d, diag0, lower, relative)) return false;
      const double ljj = std::sqrt(d);
      t[0] = ljj;
      const double inv = 1.0 / ljj;
      for (int i = 1; i < len; ++i) t[i] *= inv;
    }
  }
  return true;
}

/// x <- L^-1 x (forward substitution with the lower factor): x[i] = (x[i] - sum_{k<i} L[i, k] x[k]) / L[i, i], the
/// terms subtracted in column order k = 0, 1, ... in both layouts (so both round the same): row-oriented, one
/// register accumulator per x[i] (kSequential, few rows), or column-oriented, x[j] /= L[j, j] then
/// x[j+1:] -= x[j] L[j+1:, j] on contiguous columns (kBlocked, many rows).
template <SumOrder Order>
inline void forward_subst(const double* l, int n, int ld, double* x) noexcept {
  if constexpr (Order == SumOrder::kSequential) {
    for (int i = 0; i < n; ++i) {
      const double* ri = l + i;  // row i: L[i, k] = ri[k ld]
      double v = x[i];
      for (int k = 0; k < i; ++k) v -= ri[static_cast<long>(k) * ld] * x[k];
      x[i] = v / ri[static_cast<long>(i) * ld];
    }
  } else {
    for (int j = 0; j < n; ++j) {
      const double* cj = l + static_cast<long>(j) * ld;
      x[j] /= cj[j];
      const double f = -x[j];
      for (int i = j + 1; i < n; ++i) x[i] += f * cj[i];  // x[i] - x[j] L[i, j], exactly (negation is exact)
    }
  }
}

/// x <- L^-T x (back substitution with the transposed lower factor): x[j] = (x[j] - L[j+1:, j] . x[j+1:]) / L[j, j],
/// the dot product subtracted term by term (kSequential) or as one blocked_dot (kBlocked).
template <SumOrder Order>
inline void backward_subst_t(const double* l, int n, int ld, double* x) noexcept {
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = l + static_cast<long>(j) * ld;
    if constexpr (Order == SumOrder::kBlocked) {
      x[j] = (x[j] - blocked_dot(cj + j + 1, x + j + 1, n - j - 1)) / cj[j];
    } else {
      double v = x[j];
      for (int k = j + 1; k < n; ++k) v -= cj[k] * x[k];
      x[j] = v / cj[j];
    }
  }
}

}  // namespace wbl::linalg
