#pragma once
/// @file dense.hpp
/// Raw-loop dense kernels on caller-owned column-major buffers (leading dimension ld) for the KMP's large
/// systems. Why not Eigen: the sizes are run-time (reference count) inside fixed std::array storage, and Eigen's
/// dynamic-size products/decompositions may allocate blocking workspace (and reference malloc, which the firmware
/// symbol gate forbids). Everything here is O(1) memory, noexcept, and vectorises as plain loops.
namespace wbl::kmp::detail {

/// y[0..n) += a * x[0..n)
void axpy(double* y, double a, const double* x, int n) noexcept;
/// y0 += a0 * x, y1 += a1 * x (one read of x for two targets)
void axpy2(double* y0, double a0, double* y1, double a1, const double* x, int n) noexcept;
/// sum x[i] y[i] in eight lanes (wbl::linalg::blocked_dot)
[[nodiscard]] double dot(const double* x, const double* y, int n) noexcept;

// The Cholesky routines below are the firmware's shared ones (wbl/linalg/cholesky.hpp, SumOrder::kBlocked),
// compiled in dense.cpp beside the kernels above.

/// In-place lower Cholesky A = L L^T (only the lower triangle is read and written). Returns false if a pivot is
/// not finite or not above rel_tol times its diagonal entry before elimination (rel_tol = 0: plain positivity;
/// > 0 also rejects numerically singular matrices); the buffer is then partially overwritten.
[[nodiscard]] bool cholesky_lower(double* a, int n, int ld, double rel_tol = 0.0) noexcept;
/// x <- L^-1 x (forward substitution with the lower factor).
void forward_subst(const double* l, int n, int ld, double* x) noexcept;
/// x <- L^-T x (back substitution with the transposed lower factor).
void backward_subst_t(const double* l, int n, int ld, double* x) noexcept;
/// Lower triangle L <- L^-1 in place (strict upper triangle untouched). O(n^3 / 3).
void invert_lower(double* a, int n, int ld) noexcept;
/// y[j] = sum_{i >= j} L[i, j] x[i]  (y = L^T x for a lower L; y must not alias x). x[i] = 0 for i < x_first
/// (those entries are not read).
void lower_t_matvec(const double* l, int n, int ld, const double* x, double* y, int x_first = 0) noexcept;

}  // namespace wbl::kmp::detail
