#pragma once
/// @file hqp_alglib_rows.hpp
/// Test oracle: the HQP with inequality rows as ALGLIB QP-BLEIC sequential QPs (the paper's solver, as in
/// wbl/bench/hqp_alglib.hpp, plus the rows' level):
///   rows:    min 1/2 ||w||^2 over (x, w) s.t. C x - w <= d, lo <= x <= hi, w >= 0   -> w*   (N + kMaxRows variables;
///            the w of unused rows are fixed at 0)
///   level 0: min ||A_0 x - b_0||^2 s.t. box, C x <= d + w*                          -> x0*
///   level 1: min ||A_1 x - b_1||^2 s.t. box, C x <= d + w*, A_0 x = A_0 x0*
/// GPL ALGLIB, test only; the states are created once and reused.
#include <libalglib/optimization.h>

#include <Eigen/Core>

namespace wbl::hqp::testing {

template <int N, int M0, int M1, int K>
class AlglibHqpRows {
 public:
  AlglibHqpRows() {
    alglib::minqpcreate(N + K, sr_);
    alglib::minqpcreate(N, s0_);
    alglib::minqpcreate(N, s1_);
    for (auto* s : {&sr_, &s0_, &s1_}) alglib::minqpsetalgobleic(*s, 0.0, 0.0, 0.0, 0);
  }

  struct Out {
    Eigen::Matrix<double, N, 1> xr, x0, x1;  ///< rows-level, level-0 and final answers
    Eigen::Matrix<double, K, 1> w;           ///< optimal violations w*
    int term_r = 0, term0 = 0, term1 = 0;    ///< ALGLIB termination types (> 0 success)
  };

  template <typename P>
  void solve(const P& p, Out& out) {
    const int m = p.row_count;
    // --- rows level ---
    {
      alglib::real_2d_array h, lc;
      alglib::real_1d_array g, lo, hi, x;
      alglib::integer_1d_array ct;
      h.setlength(N + K, N + K);
      g.setlength(N + K);
      lo.setlength(N + K);
      hi.setlength(N + K);
      for (int i = 0; i < N + K; ++i) {
        for (int j = 0; j < N + K; ++j) h(i, j) = (i == j && i >= N) ? 1.0 : 0.0;
        g[i] = 0.0;
        lo[i] = i < N ? p.lo(i) : 0.0;
        hi[i] = i < N ? p.hi(i) : (i - N < m ? alglib::fp_posinf : 0.0);
      }
      const int k = m > 0 ? m : 1;
      lc.setlength(k, N + K + 1);
      ct.setlength(k);
      for (int r = 0; r < k; ++r) {
        for (int j = 0; j < N + K + 1; ++j) lc(r, j) = 0.0;
        ct[r] = -1;
        if (r >= m) continue;  // no rows: 0 <= 0
        for (int j = 0; j < N; ++j) lc(r, j) = p.c(r, j);
        lc(r, N + r) = -1.0;
        lc(r, N + K) = p.d(r);
      }
      alglib::minqpsetquadraticterm(sr_, h, true);
      alglib::minqpsetlinearterm(sr_, g);
      alglib::minqpsetbc(sr_, lo, hi);
      alglib::minqpsetlc(sr_, lc, ct, k);
      alglib::minqpoptimize(sr_);
      alglib::minqpresults(sr_, x, rep_);
      out.term_r = static_cast<int>(rep_.terminationtype);
      for (int i = 0; i < N; ++i) out.xr(i) = x[i];
      for (int i = 0; i < K; ++i) out.w(i) = i < m ? x[N + i] : 0.0;
    }
    // --- task levels, rows relaxed by w* ---
    solve_level(s0_, p, p.template level<0>().a, p.template level<0>().b, out.w, false, out.x0, out.x0, out.term0);
    solve_level(s1_, p, p.template level<1>().a, p.template level<1>().b, out.w, true, out.x0, out.x1, out.term1);
  }

 private:
  template <typename P, int M>
  void solve_level(alglib::minqpstate& st, const P& p, const Eigen::Matrix<double, M, N>& a,
                   const Eigen::Matrix<double, M, 1>& b, const Eigen::Matrix<double, K, 1>& w, bool with_level0,
                   const Eigen::Matrix<double, N, 1>& x0, Eigen::Matrix<double, N, 1>& x_out, int& term) {
    const int m = p.row_count;
    const Eigen::Matrix<double, N, N> hm = a.transpose() * a;
    const Eigen::Matrix<double, N, 1> gm = -(a.transpose() * b);
    alglib::real_2d_array h, lc;
    alglib::real_1d_array g, lo, hi, x;
    alglib::integer_1d_array ct;
    h.setlength(N, N);
    g.setlength(N);
    lo.setlength(N);
    hi.setlength(N);
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) h(i, j) = hm(i, j);
      g[i] = gm(i);
      lo[i] = p.lo(i);
      hi[i] = p.hi(i);
    }
    const int k0 = with_level0 ? M0 : 0;
    const int k = m + k0 > 0 ? m + k0 : 1;
    lc.setlength(k, N + 1);
    ct.setlength(k);
    for (int r = 0; r < k; ++r) {
      for (int j = 0; j < N + 1; ++j) lc(r, j) = 0.0;
      ct[r] = -1;
    }
    for (int r = 0; r < m; ++r) {
      for (int j = 0; j < N; ++j) lc(r, j) = p.c(r, j);
      lc(r, N) = p.d(r) + w(r);
    }
    if (with_level0) {
      const auto& a0 = p.template level<0>().a;
      const Eigen::Matrix<double, M0, 1> r0 = a0 * x0;
      for (int r = 0; r < M0; ++r) {
        for (int j = 0; j < N; ++j) lc(m + r, j) = a0(r, j);
        lc(m + r, N) = r0(r);
        ct[m + r] = 0;
      }
    }
    alglib::minqpsetquadraticterm(st, h, true);
    alglib::minqpsetlinearterm(st, g);
    alglib::minqpsetbc(st, lo, hi);
    alglib::minqpsetlc(st, lc, ct, k);
    alglib::minqpoptimize(st);
    alglib::minqpresults(st, x, rep_);
    term = static_cast<int>(rep_.terminationtype);
    for (int i = 0; i < N; ++i) x_out(i) = x[i];
  }

  alglib::minqpstate sr_, s0_, s1_;
  alglib::minqpreport rep_;
};

}  // namespace wbl::hqp::testing
