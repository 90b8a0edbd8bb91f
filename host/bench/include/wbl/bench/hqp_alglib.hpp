#pragma once
/// @file hqp_alglib.hpp
/// The paper's solver (§3.2.2): ALGLIB QP-BLEIC, two sequential QPs: level 0 on the box, then level 1 on the box with
/// the linear equality A_0 x = A_0 x0* (x0* = ALGLIB's level-0 answer). Benchmark and test code only (GPL ALGLIB,
/// Debian libalglib-dev; target wbl::alglib, absent when ALGLIB is not installed). The minqpstate objects and arrays
/// are created once and reused (no allocation per solve after warm-up).
#include <libalglib/optimization.h>

#include <Eigen/Core>

namespace wbl::hqp::testing {

template <int N, int M0, int M1>
class AlglibHqp {
 public:
  /// epsx = 0: ALGLIB's automatic stopping rule (the paper's setting).
  explicit AlglibHqp(double epsx = 0.0) {
    alglib::minqpcreate(N, s0_);
    alglib::minqpcreate(N, s1_);
    alglib::minqpsetalgobleic(s0_, 0.0, 0.0, epsx, 0);
    alglib::minqpsetalgobleic(s1_, 0.0, 0.0, epsx, 0);
    h_.setlength(N, N);
    c_.setlength(N, 1);
    lo_.setlength(N);
    hi_.setlength(N);
    x_.setlength(N);
    lc_.setlength(M0, N + 1);
    ct_.setlength(M0);
    for (int i = 0; i < M0; ++i) ct_[i] = 0;
    c1_.setlength(N);
  }

  struct Out {
    Eigen::Matrix<double, N, 1> x0, x1;  ///< level-0 answer, final answer
    int term0 = 0, term1 = 0;            ///< ALGLIB termination types (> 0 success)
  };

  template <typename P>
  void solve(const P& p, Out& out) {
    const auto& l0 = p.template level<0>();
    const auto& l1 = p.template level<1>();
    for (int i = 0; i < N; ++i) {
      lo_[i] = p.lo(i);
      hi_[i] = p.hi(i);
    }
    // level 0: 0.5 x' (A'A) x - (A'b)' x
    set_objective(l0.a, l0.b);
    alglib::minqpsetquadraticterm(s0_, h_, true);
    alglib::minqpsetlinearterm(s0_, c1_);
    alglib::minqpsetbc(s0_, lo_, hi_);
    alglib::minqpoptimize(s0_);
    alglib::minqpresults(s0_, x_, rep_);
    out.term0 = static_cast<int>(rep_.terminationtype);
    for (int i = 0; i < N; ++i) out.x0(i) = x_[i];
    // level 1 with A_0 x = A_0 x0*
    const Eigen::Matrix<double, M0, 1> r0 = l0.a * out.x0;
    for (int i = 0; i < M0; ++i) {
      for (int j = 0; j < N; ++j) lc_(i, j) = l0.a(i, j);
      lc_(i, N) = r0(i);
    }
    set_objective(l1.a, l1.b);
    alglib::minqpsetquadraticterm(s1_, h_, true);
    alglib::minqpsetlinearterm(s1_, c1_);
    alglib::minqpsetbc(s1_, lo_, hi_);
    alglib::minqpsetlc(s1_, lc_, ct_, M0);
    alglib::minqpoptimize(s1_);
    alglib::minqpresults(s1_, x_, rep_);
    out.term1 = static_cast<int>(rep_.terminationtype);
    for (int i = 0; i < N; ++i) out.x1(i) = x_[i];
  }

 private:
  template <int M>
  void set_objective(const Eigen::Matrix<double, M, N>& a, const Eigen::Matrix<double, M, 1>& b) {
    const Eigen::Matrix<double, N, N> h = a.transpose() * a;
    const Eigen::Matrix<double, N, 1> g = -(a.transpose() * b);
    for (int i = 0; i < N; ++i) {
      for (int j = 0; j < N; ++j) h_(i, j) = h(i, j);
      c1_[i] = g(i);
    }
  }

  alglib::minqpstate s0_, s1_;
  alglib::minqpreport rep_;
  alglib::real_2d_array h_, c_, lc_;
  alglib::real_1d_array lo_, hi_, x_, c1_;
  alglib::integer_1d_array ct_;
};

}  // namespace wbl::hqp::testing
