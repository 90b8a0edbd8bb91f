// GMM (EM) and GMR on synthetic data with known answers.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "wbl/learning/gmm.hpp"
#include "wbl/learning/gmr.hpp"

namespace {

using namespace wbl::learning;
constexpr std::uint64_t kGmmSeed = 424242;

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

/// Samples of N(mu, S) with S = L L^T.
template <int D>
std::vector<Vec<D>> sample_gaussian(std::mt19937_64& rng, const Vec<D>& mu, const Eigen::Matrix<double, D, D>& s,
                                    int n) {
  std::normal_distribution<double> nd(0.0, 1.0);
  const Eigen::Matrix<double, D, D> l = s.llt().matrixL();
  std::vector<Vec<D>> out;
  for (int i = 0; i < n; ++i) {
    Vec<D> z;
    for (int d = 0; d < D; ++d) z(d) = nd(rng);
    out.push_back(mu + l * z);
  }
  return out;
}

TEST(Gmr, SingleGaussianGmrMeanIsTheLeastSquaresRegression) {
  std::printf("seed %llu\n", static_cast<unsigned long long>(kGmmSeed));
  std::mt19937_64 rng(kGmmSeed);
  Vec<3> mu(1.0, -2.0, 0.5);
  Eigen::Matrix3d a;
  a << 1.0, 0.0, 0.0, 0.6, 0.8, 0.0, -0.3, 0.2, 0.5;
  const auto data = sample_gaussian<3>(rng, mu, a * a.transpose(), 4000);
  EmOptions<3> opt;
  opt.variance_floor.setConstant(1e-14);  // (almost) plain maximum likelihood
  Gmm<3> g = init_time_based<3>(data, 1, opt.variance_floor);
  fit_em<3>(data, g, opt);
  // Oracle: ordinary least squares y = B [1; x] on the same samples (dynamic Eigen).
  Eigen::MatrixXd x(static_cast<Eigen::Index>(data.size()), 2), y(static_cast<Eigen::Index>(data.size()), 2);
  for (std::size_t i = 0; i < data.size(); ++i) {
    x(static_cast<Eigen::Index>(i), 0) = 1.0;
    x(static_cast<Eigen::Index>(i), 1) = data[i](0);
    y.row(static_cast<Eigen::Index>(i)) = data[i].tail<2>().transpose();
  }
  const Eigen::MatrixXd beta = (x.transpose() * x).ldlt().solve(x.transpose() * y);
  const Gmr<1, 2> gmr(g, 0.0);
  for (double t : {-3.0, 0.0, 1.0, 2.5, 7.0}) {
    Vec<2> m;
    Eigen::Matrix2d c;
    gmr.predict(Vec<1>(t), m, c);
    const Eigen::Vector2d ols = beta.row(0).transpose() + t * beta.row(1).transpose();
    EXPECT_NEAR(m(0), ols(0), 1e-9) << "t " << t;
    EXPECT_NEAR(m(1), ols(1), 1e-9) << "t " << t;
    // Conditional covariance of a single Gaussian does not depend on x.
    const Eigen::Matrix3d s = g.covs[0];
    const Eigen::Matrix2d sc = s.bottomRightCorner<2, 2>() - s.bottomLeftCorner<2, 1>() * s.topRightCorner<1, 2>() / s(0, 0);
    EXPECT_LT((c - sc).norm(), 1e-12);
  }
}

TEST(Gmr, CovarianceFollowsTheLawOfTotalCovariance) {
  // Hand-made 3-component GMM on [x; y1; y2]. Oracle 1: mixture moments E[yy^T] - E[y]E[y]^T with directly
  // exponentiated weights and explicit inverses (dynamic Eigen). Oracle 2: Monte Carlo from the conditional mixture.
  Gmm<3> g;
  std::mt19937_64 rng(kGmmSeed + 1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 3; ++k) {
    g.weights.push_back(0.2 + 0.3 * k);
    g.means.emplace_back(k * 1.0, u(rng), 2.0 * u(rng));
    Eigen::Matrix3d a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = 0.5 * u(rng);
    g.covs.push_back(a * a.transpose() + 0.1 * Eigen::Matrix3d::Identity());
  }
  double wsum = 0.0;
  for (double w : g.weights) wsum += w;
  for (double& w : g.weights) w /= wsum;
  const Gmr<1, 2> gmr(g, 0.0);
  for (double x : {-0.5, 0.7, 1.3, 2.2}) {
    Eigen::VectorXd h(3);
    std::vector<Eigen::VectorXd> mk;
    std::vector<Eigen::MatrixXd> sk;
    for (int k = 0; k < 3; ++k) {
      const Eigen::MatrixXd s = g.covs[static_cast<std::size_t>(k)];
      const Eigen::VectorXd m = g.means[static_cast<std::size_t>(k)];
      const double sxx = s(0, 0);
      h(k) = g.weights[static_cast<std::size_t>(k)] * std::exp(-0.5 * (x - m(0)) * (x - m(0)) / sxx) /
             std::sqrt(2.0 * M_PI * sxx);
      mk.push_back(m.tail(2) + s.block(1, 0, 2, 1) * (1.0 / sxx) * (x - m(0)));
      sk.push_back(s.block(1, 1, 2, 2) - s.block(1, 0, 2, 1) * (1.0 / sxx) * s.block(0, 1, 1, 2));
    }
    h /= h.sum();
    Eigen::VectorXd ey = Eigen::VectorXd::Zero(2);
    Eigen::MatrixXd eyy = Eigen::MatrixXd::Zero(2, 2);
    for (int k = 0; k < 3; ++k) {
      ey += h(k) * mk[static_cast<std::size_t>(k)];
      eyy += h(k) * (sk[static_cast<std::size_t>(k)] + mk[static_cast<std::size_t>(k)] * mk[static_cast<std::size_t>(k)].transpose());
    }
    const Eigen::MatrixXd cov_oracle = eyy - ey * ey.transpose();
    Vec<2> m;
    Eigen::Matrix2d c;
    gmr.predict(Vec<1>(x), m, c);
    EXPECT_LT((m - ey).norm(), 1e-12);
    EXPECT_LT((c - cov_oracle).norm(), 1e-12);
    EXPECT_EQ(c(0, 1), c(1, 0));  // exactly symmetric
    // Monte Carlo (200k draws): agreement within sampling error.
    std::discrete_distribution<int> pick({h(0), h(1), h(2)});
    std::normal_distribution<double> nd(0.0, 1.0);
    Eigen::Vector2d s1 = Eigen::Vector2d::Zero();
    Eigen::Matrix2d s2 = Eigen::Matrix2d::Zero();
    const int n = 200000;
    for (int i = 0; i < n; ++i) {
      const int k = pick(rng);
      const Eigen::Matrix2d l = Eigen::Matrix2d(sk[static_cast<std::size_t>(k)]).llt().matrixL();
      const Eigen::Vector2d y = Eigen::Vector2d(mk[static_cast<std::size_t>(k)]) + l * Eigen::Vector2d(nd(rng), nd(rng));
      s1 += y;
      s2 += y * y.transpose();
    }
    const Eigen::Vector2d mc_mean = s1 / n;
    const Eigen::Matrix2d mc_cov = s2 / n - mc_mean * mc_mean.transpose();
    EXPECT_LT((mc_mean - m).norm(), 0.02);
    EXPECT_LT((mc_cov - c).norm(), 0.03 * c.norm() + 0.01);
  }
}

TEST(Gmr, WeightsStayFiniteFarFromEveryComponent) {
  Gmm<2> g;
  g.weights = {0.5, 0.5};
  g.means = {Vec<2>(0.0, 1.0), Vec<2>(1.0, 3.0)};
  g.covs = {Eigen::Matrix2d::Identity() * 1e-4, Eigen::Matrix2d::Identity() * 1e-4};
  const Gmr<1, 1> gmr(g, 1e-10);
  Vec<1> m;
  Eigen::Matrix<double, 1, 1> c;
  gmr.predict(Vec<1>(50.0), m, c);  // exp(-0.5 * 49^2 / 1e-4) underflows: the log domain picks component 2
  EXPECT_TRUE(std::isfinite(m(0)));
  EXPECT_NEAR(m(0), 3.0, 1e-9);
  EXPECT_TRUE(std::isfinite(c(0, 0)));
  gmr.predict(Vec<1>(-50.0), m, c);
  EXPECT_NEAR(m(0), 1.0, 1e-9);
}

/// Time-indexed data: 3 segments of a piecewise-linear path plus noise.
std::vector<Vec<3>> segmented_data(std::mt19937_64& rng) {
  std::normal_distribution<double> nd(0.0, 0.02);
  std::vector<Vec<3>> d;
  for (int rep = 0; rep < 4; ++rep) {
    for (int i = 0; i <= 300; ++i) {
      const double t = i * 0.01;
      const double y = t < 1.0 ? t : (t < 2.0 ? 1.0 : 1.0 - 2.0 * (t - 2.0));
      d.emplace_back(t, y + nd(rng), std::sin(t) + nd(rng));
    }
  }
  return d;
}

TEST(Gmm, EmPenalisedLogLikelihoodNeverDecreases) {
  std::mt19937_64 rng(kGmmSeed + 2);
  const auto data = segmented_data(rng);
  for (int k : {1, 3, 6}) {
    EmOptions<3> opt;
    opt.variance_floor << 1e-4, 1e-6, 1e-6;
    opt.tolerance = 1e-9;
    opt.max_iterations = 200;
    Gmm<3> g = init_time_based<3>(data, k, opt.variance_floor);
    const EmReport rep = fit_em<3>(data, g, opt);
    ASSERT_GE(rep.log_likelihood.size(), 6u);
    for (std::size_t i = 1; i < rep.log_likelihood.size(); ++i) {
      EXPECT_GE(rep.log_likelihood[i], rep.log_likelihood[i - 1] - 1e-12) << "K " << k << " iteration " << i;
    }
    EXPECT_NEAR(penalised_log_likelihood<3>(data, g, opt.variance_floor), rep.log_likelihood.back(), 1e-3);
  }
}

TEST(Gmm, TimeBasedInitialisationSplitsTheTimeRangeIntoEqualBins) {
  std::mt19937_64 rng(kGmmSeed + 3);
  const auto data = segmented_data(rng);
  const Gmm<3> g = init_time_based<3>(data, 3, Vec<3>::Constant(1e-6));
  ASSERT_EQ(g.size(), 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(g.means[static_cast<std::size_t>(k)](0), 0.5 + k, 0.02);  // bin centres of [0, 3] s
    EXPECT_NEAR(g.weights[static_cast<std::size_t>(k)], 1.0 / 3.0, 0.01);
  }
}

TEST(Gmm, EmRecoversAWellSeparatedMixture) {
  std::mt19937_64 rng(kGmmSeed + 4);
  auto a = sample_gaussian<2>(rng, Vec<2>(0.0, 0.0), Eigen::Matrix2d::Identity() * 0.01, 3000);
  const auto b = sample_gaussian<2>(rng, Vec<2>(5.0, 2.0), Eigen::Matrix2d::Identity() * 0.04, 1000);
  a.insert(a.end(), b.begin(), b.end());
  EmOptions<2> opt;
  opt.variance_floor.setConstant(1e-8);
  Gmm<2> g = init_time_based<2>(a, 2, opt.variance_floor);
  const EmReport rep = fit_em<2>(a, g, opt);
  EXPECT_TRUE(rep.converged);
  EXPECT_NEAR(g.weights[0], 0.75, 0.01);
  EXPECT_LT((g.means[0] - Vec<2>(0.0, 0.0)).norm(), 0.02);
  EXPECT_LT((g.means[1] - Vec<2>(5.0, 2.0)).norm(), 0.03);
  EXPECT_NEAR(g.covs[1](1, 1), 0.04, 0.005);
}

TEST(Gmm, VarianceFloorKeepsADegenerateComponentPositiveDefinite) {
  // All samples share one output value: without the floor the covariance is singular.
  std::vector<Vec<2>> d;
  for (int i = 0; i < 100; ++i) d.emplace_back(i * 0.01, 0.3);
  EmOptions<2> opt;
  opt.variance_floor << 1e-4, 1e-6;
  Gmm<2> g = init_time_based<2>(d, 2, opt.variance_floor);
  fit_em<2>(d, g, opt);
  for (const auto& c : g.covs) {
    EXPECT_EQ(Eigen::LLT<Eigen::Matrix2d>(c).info(), Eigen::Success);
    EXPECT_NEAR(c(1, 1), 1e-6, 2e-7);  // ~the floor: (n/K) r / N_k with N_k ~ n/K
  }
}

}  // namespace
