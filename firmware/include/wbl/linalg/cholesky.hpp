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
/// One algorithm (left-looking, column by column: column j of L = (A[j:, j] - sum_k L[j:, k] L[j, k]) / L[j, j]),
/// with the summation order a compile-time choice, since the two orders round differently:
///  * SumOrder::kSequential subtracts the update terms one at a time in column order k = 0, 1, ...: the fewest
///    instructions for systems of a few rows (the HQP's, at most kDof), and the rounding the HQP's results (and the
///    shipped scenario logs) were recorded with;
///  * SumOrder::kBlocked applies four earlier columns per sweep in the factorisation (each target element loaded and
///    stored once per four updates) and sums the back substitution's dot products in eight lanes (blocked_dot):
///    for the KMP's systems of hundreds of rows.
/// The forward substitution is the same in both (every element is updated in column order).
#include <cmath>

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

/// In-place lower Cholesky of the leading n x n block. Returns false at the first pivot that `floor` rejects (the
/// buffer is then partially overwritten).
template <SumOrder kOrder>
[[nodiscard]] inline bool cholesky_lower(double* a, int n, int ld, PivotFloor floor) noexcept {
  for (int j = 0; j < n; ++j) {
    double* __restrict t = a + static_cast<long>(j) * ld + j;  // column j from the diagonal down
    const double diag0 = t[0];
    const int len = n - j;
    int k = 0;
    if constexpr (kOrder == SumOrder::kBlocked) {
      for (; k + 4 <= j; k += 4) {
        const double* c0 = a + static_cast<long>(k) * ld + j;
        const double* c1 = c0 + ld;
        const double* c2 = c1 + ld;
        const double* c3 = c2 + ld;
        const double f0 = c0[0], f1 = c1[0], f2 = c2[0], f3 = c3[0];
        for (int i = 0; i < len; ++i) t[i] -= (f0 * c0[i] + f1 * c1[i]) + (f2 * c2[i] + f3 * c3[i]);
      }
    }
    for (; k < j; ++k) {
      const double* ck = a + static_cast<long>(k) * ld + j;
      const double f = -ck[0];
      for (int i = 0; i < len; ++i) t[i] += f * ck[i];  // t - l_jk l_ik, exactly (negation is exact)
    }
    const double d = t[0];
    if (!(d > 0.0) || !(d > floor.min_pivot) || !(d > floor.relative_to_diagonal * diag0) || !std::isfinite(d)) {
      return false;
    }
    const double ljj = std::sqrt(d);
    t[0] = ljj;
    const double inv = 1.0 / ljj;
    for (int i = 1; i < len; ++i) t[i] *= inv;
  }
  return true;
}

/// x <- L^-1 x (forward substitution with the lower factor), column-oriented: x[j] /= L[j, j], then
/// x[j+1:] -= x[j] L[j+1:, j]. Each x[i] is reduced in column order, as a row-oriented loop would.
inline void forward_subst(const double* l, int n, int ld, double* x) noexcept {
  for (int j = 0; j < n; ++j) {
    const double* cj = l + static_cast<long>(j) * ld;
    x[j] /= cj[j];
    const double f = -x[j];
    for (int i = j + 1; i < n; ++i) x[i] += f * cj[i];
  }
}

/// x <- L^-T x (back substitution with the transposed lower factor): x[j] = (x[j] - L[j+1:, j] . x[j+1:]) / L[j, j],
/// the dot product subtracted term by term (kSequential) or as one blocked_dot (kBlocked).
template <SumOrder kOrder>
inline void backward_subst_t(const double* l, int n, int ld, double* x) noexcept {
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = l + static_cast<long>(j) * ld;
    if constexpr (kOrder == SumOrder::kBlocked) {
      x[j] = (x[j] - blocked_dot(cj + j + 1, x + j + 1, n - j - 1)) / cj[j];
    } else {
      double v = x[j];
      for (int k = j + 1; k < n; ++k) v -= cj[k] * x[k];
      x[j] = v / cj[j];
    }
  }
}

}  // namespace wbl::linalg
