// The out-of-demonstration measure against a dense eq. 4 written out with dynamic Eigen (test oracle), its range
// and far-field limit, and the shipped M-KMP at the paper's targets.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>

#include "alloc_guard.hpp"
#include "wbl/world/demonstration_novelty.hpp"

namespace {

using wbl::MkmpInput;
using wbl::Status;
using wbl::Vec3;
namespace kmp = wbl::kmp;
namespace world = wbl::world;

constexpr std::uint64_t kNoveltySeed = 0x5EED'0B57'0300ULL;

// A synthetic M-KMP: EE positions along a demonstrated approach to a table, base 0.8 m behind the EE.
struct Synthetic {
  std::unique_ptr<kmp::Mkmp> model = std::make_unique<kmp::Mkmp>();
  std::unique_ptr<kmp::MkmpReference> ref = std::make_unique<kmp::MkmpReference>();
  kmp::KmpConfig config{};
};

Synthetic make_synthetic(int n, double sigma) {
  Synthetic s;
  s.config.hyper.length_scale = 0.3;
  s.config.hyper.lambda1 = 1.0;
  s.config.hyper.lambda2 = 2.0;
  s.ref->count = n;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    auto& p = s.ref->points[static_cast<std::size_t>(i)];
    p.s = MkmpInput(1.0 + 2.7 * t, 0.2 + 0.3 * t * t, 1.0 - 0.1 * t);
    p.mu = wbl::MkmpOutput(p.s.x() - 0.8, p.s.y(), 0.3 * t);
    p.sigma = sigma * wbl::Mat3::Identity();
    p.sigma(0, 1) = p.sigma(1, 0) = 0.3 * sigma;
  }
  EXPECT_EQ(s.model->init(s.config, *s.ref), Status::kOk);
  return s;
}

// Dense eq. 4 on the base-position block, normalised by N / lambda2 * 2.
double oracle_novelty(const Synthetic& s, const Vec3& q) {
  const int n = s.ref->count, o = 3;
  const double l = s.config.hyper.length_scale, lambda2 = s.config.hyper.lambda2;
  const auto k = [&](const Vec3& a, const Vec3& b) { return std::exp(-(a - b).squaredNorm() / (2 * l * l)); };
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n * o, n * o), ks = Eigen::MatrixXd::Zero(o, n * o);
  for (int i = 0; i < n; ++i) {
    const auto& pi = s.ref->points[static_cast<std::size_t>(i)];
    for (int j = 0; j < n; ++j) {
      a.block(i * o, j * o, o, o) = k(pi.s, s.ref->points[static_cast<std::size_t>(j)].s) * Eigen::Matrix3d::Identity();
    }
    a.block(i * o, i * o, o, o) += lambda2 * pi.sigma;
    ks.block(0, i * o, o, o) = k(q, pi.s) * Eigen::Matrix3d::Identity();
  }
  const Eigen::MatrixXd d = (n / lambda2) * (Eigen::MatrixXd::Identity(o, o) - ks * a.ldlt().solve(ks.transpose()));
  return (d(0, 0) + d(1, 1)) / (2.0 * n / lambda2);
}

TEST(DemonstrationNovelty, MatchesDenseEquationFourAndSpansZeroToOne) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kNoveltySeed));
  const Synthetic s = make_synthetic(40, 1e-4);
  std::mt19937_64 rng(kNoveltySeed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double max_err = 0.0, lo = 1.0, hi = 0.0;
  for (int k = 0; k < 300; ++k) {
    const Vec3 q(2.35 + 2.5 * u(rng), 0.35 + 1.5 * u(rng), 0.95 + 0.6 * u(rng));
    double nv = -1.0;
    ASSERT_EQ(world::demonstration_novelty(*s.model, q, nv), Status::kOk);
    max_err = std::max(max_err, std::fabs(nv - oracle_novelty(s, q)));
    lo = std::min(lo, nv);
    hi = std::max(hi, nv);
  }
  std::printf("300 targets: novelty in [%.4f, %.4f], max |error| vs dense eq. 4: %.2e\n", lo, hi, max_err);
  EXPECT_LT(max_err, 1e-9);
  // On a demonstration point: close to 0; 10 length scales away: 1.
  double on = 1.0, far = 0.0;
  ASSERT_EQ(world::demonstration_novelty(*s.model, s.ref->points[20].s, on), Status::kOk);
  ASSERT_EQ(world::demonstration_novelty(*s.model, s.ref->points[20].s + Vec3(0, 3.0, 0), far), Status::kOk);
  std::printf("on a demonstration point %.2e, 3 m away %.12f\n", on, far);
  EXPECT_LT(on, 1e-3);
  EXPECT_NEAR(far, 1.0, 1e-12);
}

TEST(DemonstrationNovelty, GrowsAlongARayLeavingTheDemonstrations) {
  const Synthetic s = make_synthetic(30, 1e-4);
  const Vec3 start = s.ref->points[15].s;
  double last = -1.0;
  for (int k = 0; k <= 40; ++k) {
    double nv = 0.0;
    ASSERT_EQ(world::demonstration_novelty(*s.model, start + Vec3(0, 0.05 * k, 0), nv), Status::kOk);
    EXPECT_GT(nv, last - 1e-12) << "step " << k;
    last = nv;
  }
  EXPECT_GT(last, 0.999);
}

TEST(DemonstrationNovelty, ErrorsAndNoAllocation) {
  const auto uninit = std::make_unique<kmp::Mkmp>();
  double nv = 42.0;
  EXPECT_EQ(world::demonstration_novelty(*uninit, MkmpInput(1, 2, 3), nv), Status::kNotInitialized);
  const Synthetic s = make_synthetic(20, 1e-3);
  EXPECT_EQ(world::demonstration_novelty(*s.model, MkmpInput(1, NAN, 3), nv), Status::kInvalidArgument);
  EXPECT_EQ(nv, 42.0);
  double sum = 0.0;
  wbl::test::AllocGuard guard;
  for (int k = 0; k < 100; ++k) {
    if (world::demonstration_novelty(*s.model, MkmpInput(1.0 + 0.03 * k, 0.4, 1.0), nv) == Status::kOk) sum += nv;
  }
  guard.disarm();
  EXPECT_GT(sum, 0.0);
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

}  // namespace
