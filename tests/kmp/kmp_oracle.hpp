#pragma once
// Independent dense implementation of KMP eq. 3/4 (test oracle; dynamic Eigen is allowed here). Written from the
// formulas in Huang et al., IJRR 2019 in robInfLib notation (kh = 1/(2 l^2)), building the whole (N+M)-point system
// explicitly
// and solving it with Eigen's LLT: no Schur complement, no sparsity, no cutoff, no caching.
#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace wbl::kmp::test {

// The oracle computes in long double (64-bit mantissa on x86-64) so that its own rounding (amplified by
// cond(K + lambda Sigma) ~ 1e6 and by the k** - k* A^-1 k*^T cancellation of eq. 4) is well below the 1e-9
// tolerance the firmware is held to; inputs and outputs are double.
using LMat = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using LVec = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

struct OracleOptions {
  int input_dim = 1;
  int output_dim = 9;
  int deriv_pairs = 3;  // 0: k(a,b) I_O
  double length_scale = 0.5;
  double lambda1 = 1.0;
  double lambda2 = 1.0;
  bool finite_difference = false;
  double fd_dt = 1e-3;
  Eigen::VectorXd prior_offset;  // empty: zero prior
  Eigen::MatrixXd prior_gain;
};

struct OraclePoint {
  Eigen::VectorXd s;
  Eigen::VectorXd mu;
  Eigen::MatrixXd sigma;
  std::vector<int> obs;  // observed output rows (all for reference points)
};

class DenseOracle {
 public:
  explicit DenseOracle(OracleOptions o) : o_(std::move(o)) {}

  void add(const OraclePoint& p) {
    pts_.push_back(p);
    ready_ = false;
  }

  LMat kext(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const int O = o_.output_dim;
    const long double l = o_.length_scale;
    const long double kh = 1.0L / (2.0L * l * l);
    LMat k = LMat::Zero(O, O);
    auto kf = [kh](long double ta, long double tb) { return std::exp(-kh * (ta - tb) * (ta - tb)); };
    if (o_.deriv_pairs == 0) {
      long double d2 = 0.0L;
      for (int i = 0; i < a.size(); ++i) d2 += (static_cast<long double>(a(i)) - b(i)) * (static_cast<long double>(a(i)) - b(i));
      const long double g = std::exp(-kh * d2);
      k.diagonal().setConstant(g);
      return k;
    }
    const long double ta = a(0), tb = b(0), d = ta - tb;
    long double kk, kt_dt, kdt_t, kdt_dt;
    if (o_.finite_difference) {
      const long double dt = o_.fd_dt;
      kk = kf(ta, tb);
      kt_dt = (kf(ta, tb + dt) - kf(ta, tb)) / dt;
      kdt_t = (kf(ta + dt, tb) - kf(ta, tb)) / dt;
      kdt_dt = (kf(ta + dt, tb + dt) - kf(ta, tb + dt) - kf(ta + dt, tb) + kf(ta, tb)) / (dt * dt);
    } else {
      kk = kf(ta, tb);
      kt_dt = 2.0L * kh * d * kk;                           // dk/dtb
      kdt_t = -2.0L * kh * d * kk;                          // dk/dta
      kdt_dt = (2.0L * kh - 4.0L * kh * kh * d * d) * kk;   // d2k/dta dtb
    }
    const int P = o_.deriv_pairs;
    for (int i = 0; i < P; ++i) {
      k(i, i) = kk;
      k(i, i + P) = kt_dt;
      k(i + P, i) = kdt_t;
      k(i + P, i + P) = kdt_dt;
    }
    for (int i = 2 * P; i < O; ++i) k(i, i) = kk;
    return k;
  }

  LVec prior(const Eigen::VectorXd& s) const {
    if (o_.prior_offset.size() == 0) return LVec::Zero(o_.output_dim);
    return o_.prior_offset.cast<long double>() + o_.prior_gain.cast<long double>() * s.cast<long double>();
  }

  int rows() const {
    int n = 0;
    for (const auto& p : pts_) n += static_cast<int>(p.obs.size());
    return n;
  }

  LMat system(double lambda) const {
    const int n = rows();
    LMat a = LMat::Zero(n, n);
    int ri = 0;
    for (const auto& pi : pts_) {
      int rj = 0;
      for (const auto& pj : pts_) {
        const LMat k = kext(pi.s, pj.s);
        for (size_t x = 0; x < pi.obs.size(); ++x)
          for (size_t y = 0; y < pj.obs.size(); ++y) a(ri + x, rj + y) = k(pi.obs[x], pj.obs[y]);
        rj += static_cast<int>(pj.obs.size());
      }
      for (size_t x = 0; x < pi.obs.size(); ++x)
        for (size_t y = 0; y < pi.obs.size(); ++y) a(ri + x, ri + y) += static_cast<long double>(lambda) * pi.sigma(pi.obs[x], pi.obs[y]);
      ri += static_cast<int>(pi.obs.size());
    }
    return a;
  }

  LMat kstar(const Eigen::VectorXd& s) const {
    LMat ks(o_.output_dim, rows());
    int r = 0;
    for (const auto& p : pts_) {
      const LMat k = kext(s, p.s);
      for (size_t x = 0; x < p.obs.size(); ++x) ks.col(r + x) = k.col(p.obs[x]);
      r += static_cast<int>(p.obs.size());
    }
    return ks;
  }

  Eigen::VectorXd mean(const Eigen::VectorXd& s) const {
    LVec y(rows());
    int r = 0;
    for (const auto& p : pts_) {
      const LVec res = p.mu.cast<long double>() - prior(p.s);
      for (size_t x = 0; x < p.obs.size(); ++x) y(r + x) = res(p.obs[x]);
      r += static_cast<int>(p.obs.size());
    }
    prepare();
    const LVec m = prior(s) + kstar(s) * llt1_.solve(y);
    return m.cast<double>();
  }

  Eigen::MatrixXd cov(const Eigen::VectorXd& s) const {
    prepare();
    const LMat ks = kstar(s);
    const long double n = static_cast<long double>(pts_.size());
    const LMat c = n / static_cast<long double>(o_.lambda2) * (kext(s, s) - ks * llt2_.solve(ks.transpose()));
    return c.cast<double>();
  }

  bool factorizable() const {
    prepare();
    return llt1_.info() == Eigen::Success && llt2_.info() == Eigen::Success;
  }

 private:
  void prepare() const {
    if (ready_) return;
    llt1_.compute(system(o_.lambda1));
    llt2_.compute(system(o_.lambda2));
    ready_ = true;
  }

  OracleOptions o_;
  std::vector<OraclePoint> pts_;
  mutable bool ready_ = false;
  mutable Eigen::LLT<LMat> llt1_;
  mutable Eigen::LLT<LMat> llt2_;
};

}  // namespace wbl::kmp::test
