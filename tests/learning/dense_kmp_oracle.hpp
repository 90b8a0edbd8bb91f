#pragma once
/// @file dense_kmp_oracle.hpp
/// Test oracle: a dense, textbook KMP mean (paper eq. 3) with an optional affine prior, written with dynamic Eigen
/// (allowed in test oracles only) and independent of the firmware implementation. Kernel k(a,b) =
/// exp(-||a-b||^2 / (2 l^2)); for time input with `pairs` > 0 the output layout is [p (pairs), v (pairs), plain]
/// with the analytic derivative kernel (Huang et al., IJRR 2019).
#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace wbl::test {

class DenseKmpOracle {
 public:
  /// inputs: N x I, mu: N x O, sigma: N blocks of O x O (row n*O .. n*O+O-1 of an (N*O) x O matrix).
  /// prior_offset (O), prior_gain (O x I): f0(s) = offset + gain s.
  DenseKmpOracle(const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& mu, const Eigen::MatrixXd& sigma, double l,
                 double lambda, int pairs, const Eigen::VectorXd& prior_offset, const Eigen::MatrixXd& prior_gain)
      : s_(inputs), l_(l), pairs_(pairs), off_(prior_offset), gain_(prior_gain) {
    const int n = static_cast<int>(inputs.rows()), o = static_cast<int>(mu.cols());
    o_ = o;
    Eigen::MatrixXd a(n * o, n * o);
    Eigen::VectorXd y(n * o);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) a.block(i * o, j * o, o, o) = kext(s_.row(i).transpose(), s_.row(j).transpose());
      a.block(i * o, i * o, o, o) += lambda * sigma.block(i * o, 0, o, o);
      y.segment(i * o, o) = mu.row(i).transpose() - prior(s_.row(i).transpose());
    }
    Eigen::LLT<Eigen::MatrixXd> llt(a);
    if (llt.info() != Eigen::Success) throw std::runtime_error("oracle: K + lambda Sigma not PD");
    alpha_ = llt.solve(y);
  }

  [[nodiscard]] Eigen::VectorXd mean(const Eigen::VectorXd& s) const {
    Eigen::VectorXd m = prior(s);
    for (int i = 0; i < s_.rows(); ++i) m += kext(s, s_.row(i).transpose()) * alpha_.segment(i * o_, o_);
    return m;
  }

  [[nodiscard]] Eigen::MatrixXd kext(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
    const double d2 = (a - b).squaredNorm(), il2 = 1.0 / (l_ * l_);
    const double k = std::exp(-0.5 * d2 * il2);
    Eigen::MatrixXd blk = Eigen::MatrixXd::Zero(o_, o_);
    if (pairs_ == 0) {
      blk.diagonal().setConstant(k);
      return blk;
    }
    const double d = a(0) - b(0);
    const double kb = k * d * il2, ka = -k * d * il2, kab = k * (il2 - d * d * il2 * il2);
    for (int p = 0; p < pairs_; ++p) {
      blk(p, p) = k;
      blk(p, p + pairs_) = kb;
      blk(p + pairs_, p) = ka;
      blk(p + pairs_, p + pairs_) = kab;
    }
    for (int r = 2 * pairs_; r < o_; ++r) blk(r, r) = k;
    return blk;
  }

 private:
  [[nodiscard]] Eigen::VectorXd prior(const Eigen::VectorXd& s) const { return off_ + gain_ * s; }
  Eigen::MatrixXd s_;
  double l_;
  int pairs_;
  int o_ = 0;
  Eigen::VectorXd off_;
  Eigen::MatrixXd gain_;
  Eigen::VectorXd alpha_;
};

}  // namespace wbl::test
