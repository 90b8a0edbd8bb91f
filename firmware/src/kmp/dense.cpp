#include "wbl/kmp/detail/dense.hpp"

#include "wbl/linalg/cholesky.hpp"

namespace wbl::kmp::detail {

// The hot kernels of the via-point update (perf: ~90% of an insertion: axpy, axpy2, dot, and the Cholesky below). On
// x86-64 ELF they are compiled twice (AVX2 and baseline SSE2) and picked at load time (ifunc); both clones compute
// bit-identical results: the loops are element-wise (axpy) or use a fixed 8-lane partial-sum order (dot), and FMA
// contraction is off.
#if defined(__x86_64__) && defined(__ELF__) && (defined(__GNUC__) || defined(__clang__))
#define WBL_KMP_HOT __attribute__((target_clones("avx2", "default")))
#else
#define WBL_KMP_HOT
#endif

WBL_KMP_HOT void axpy(double* __restrict y, double a, const double* __restrict x, int n) noexcept {
  for (int i = 0; i < n; ++i) y[i] += a * x[i];
}

WBL_KMP_HOT void axpy2(double* __restrict y0, double a0, double* __restrict y1, double a1, const double* __restrict x,
                       int n) noexcept {
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    y0[i] += a0 * xi;
    y1[i] += a1 * xi;
  }
}

WBL_KMP_HOT double dot(const double* __restrict x, const double* __restrict y, int n) noexcept {
  return linalg::blocked_dot(x, y, n);
}

// The Cholesky routines are the firmware's shared ones (wbl/linalg/cholesky.hpp) in their blocked summation order,
// instantiated here so that they are compiled into the same AVX2/baseline clones as the kernels above.
WBL_KMP_HOT bool cholesky_lower(double* a, int n, int ld, double rel_tol) noexcept {
  return linalg::cholesky_lower<linalg::SumOrder::kBlocked>(a, n, ld, linalg::PivotFloor{0.0, rel_tol});
}

WBL_KMP_HOT void forward_subst(const double* l, int n, int ld, double* x) noexcept {
  linalg::forward_subst<linalg::SumOrder::kBlocked>(l, n, ld, x);
}

WBL_KMP_HOT void backward_subst_t(const double* l, int n, int ld, double* x) noexcept {
  linalg::backward_subst_t<linalg::SumOrder::kBlocked>(l, n, ld, x);
}

void invert_lower(double* a, int n, int ld) noexcept {
  auto at = [a, ld](int i, int j) -> double& { return a[static_cast<long>(j) * ld + i]; };
  // LAPACK trti2 order: columns right to left, each x = -(1/l_jj) T x with T the already inverted trailing block,
  // as a column-oriented in-place triangular matrix-vector product.
  for (int j = n - 1; j >= 0; --j) {
    const double ajj = 1.0 / at(j, j);
    at(j, j) = ajj;
    double* x = &at(0, j);
    for (int k = n - 1; k > j; --k) {
      const double t = x[k];
      if (t != 0.0) axpy(x + k + 1, t, &at(k + 1, k), n - k - 1);
      x[k] = t * at(k, k);
    }
    for (int i = j + 1; i < n; ++i) x[i] *= -ajj;
  }
}

void lower_t_matvec(const double* l, int n, int ld, const double* x, double* y, int x_first) noexcept {
  for (int j = 0; j < n; ++j) {
    const double* cj = l + static_cast<long>(j) * ld;
    const int i0 = j > x_first ? j : x_first;
    y[j] = i0 < n ? dot(cj + i0, x + i0, n - i0) : 0.0;
  }
}

}  // namespace wbl::kmp::detail
