// Kmp: predictions against the dense oracle, via-point semantics, failure paths, allocation-freedom.
#include "wbl/kmp/kmp.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "kmp_oracle.hpp"
#include "synthetic.hpp"

namespace {

using namespace wbl::kmp;
using namespace wbl::kmp::test;

#if defined(WBL_TEST_EMULATED)
// Under qemu-aarch64 the oracle's long double is software IEEE quad, emulated: at n = 360 each dense-oracle test took
// 30-43 s there. 16 points (n = 144) keep every check the same at ~1/15 of the work; native runs keep 40.
constexpr int kN = 16;
#else
constexpr int kN = 40;  // reference points of the test T-KMP (n = 360 rows)
#endif
using TestTkmp = Kmp<1, 9, kN, 6, 3>;
using TestMkmp = Kmp<3, 3, 30, 2, 0>;
constexpr double kTend = 10.0;  // [s]
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

OracleOptions time_options(const KmpConfig& c) {
  OracleOptions o;
  o.input_dim = 1;
  o.output_dim = 9;
  o.deriv_pairs = 3;
  o.length_scale = c.hyper.length_scale;
  o.lambda1 = c.hyper.lambda1;
  o.lambda2 = c.hyper.lambda2;
  o.finite_difference = c.derivative_kernel == DerivativeKernel::kFiniteDifference;
  o.fd_dt = c.fd_dt;
  return o;
}

KmpConfig default_config() {
  KmpConfig c;
  c.hyper.length_scale = 0.6;
  return c;
}

OraclePoint to_oracle(const TestTkmp::Via& v, double dont_care = 1e3) {
  OraclePoint p;
  p.s = v.s;
  p.mu = v.mu;
  p.sigma = v.sigma;
  for (int r = 0; r < 9; ++r)
    if (((v.observed >> r) & 1u) && v.sigma(r, r) < dont_care) p.obs.push_back(r);
  return p;
}

/// A via-point displaced from the reference, with a small full covariance.
TestTkmp::Via make_via(double t, std::mt19937_64& rng, double var = 1e-6) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  TestTkmp::Via v;
  v.s(0) = t;
  v.mu = time_truth(t);
  for (int r = 0; r < 9; ++r) v.mu(r) += u(rng);
  Eigen::Matrix<double, 9, 1> sd = Eigen::Matrix<double, 9, 1>::Constant(std::sqrt(var));
  v.sigma = random_cov<9>(rng, sd);
  return v;
}

struct Snapshot {
  std::vector<double> values;
};

/// Bit pattern of means and covariances on a time grid (for "model unchanged" checks).
Snapshot snapshot(const TestTkmp& k) {
  Snapshot s;
  for (int i = 0; i <= 25; ++i) {
    TestTkmp::Input t;
    t(0) = kTend * i / 25.0;
    TestTkmp::Output m;
    TestTkmp::OutputCov c;
    EXPECT_EQ(k.predict(t, m, c), wbl::Status::kOk);
    s.values.insert(s.values.end(), m.data(), m.data() + 9);
    s.values.insert(s.values.end(), c.data(), c.data() + 81);
  }
  s.values.push_back(k.via_count());
  return s;
}

bool bit_identical(const Snapshot& a, const Snapshot& b) {
  return a.values.size() == b.values.size() &&
         std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0;
}

class KmpTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::printf("seed %llu\n", static_cast<unsigned long long>(kSeed));
    ref_ = std::make_unique<TestTkmp::Reference>();
    make_time_reference(*ref_, kN, kTend);
    kmp_ = std::make_unique<TestTkmp>();
    cfg_ = default_config();
    ASSERT_EQ(kmp_->init(cfg_, *ref_), wbl::Status::kOk);
  }

  void expect_matches(const DenseOracle& o, double tol = 1e-9, bool with_cov = true) {
    for (int i = 0; i <= 40; ++i) {
      TestTkmp::Input t;
      t(0) = kTend * i / 40.0 + (i % 3) * 0.01;
      t(0) = std::min(t(0), kTend);
      TestTkmp::Output m;
      TestTkmp::OutputCov c;
      ASSERT_EQ(kmp_->predict(t, m, c), wbl::Status::kOk);
      const Eigen::VectorXd om = o.mean(t);
      EXPECT_LE(rel_err(m, om), tol) << "mean at t=" << t(0);
      if (with_cov) {
        const Eigen::MatrixXd oc = o.cov(t);
        EXPECT_LE(rel_err(c, oc), tol) << "cov at t=" << t(0);
      }
    }
  }

  std::unique_ptr<TestTkmp::Reference> ref_;
  std::unique_ptr<TestTkmp> kmp_;
  KmpConfig cfg_;
};

TEST_F(KmpTest, MeanAndCovarianceMatchDenseOracleWithoutViaPoints) {
  expect_matches(oracle_of(*ref_, time_options(cfg_)));
}

TEST_F(KmpTest, NonUniformTimeGridMatchesDenseOracle) {
  // The uniform-grid exp recurrence is off here: every kernel value comes from its own exp.
  std::mt19937_64 rng(kSeed + 12);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (int i = 1; i + 1 < kN; ++i) ref_->points[static_cast<size_t>(i)].s(0) += jitter(rng);
  ASSERT_EQ(kmp_->init(cfg_, *ref_), wbl::Status::kOk);
  std::mt19937_64 vr(kSeed + 13);
  DenseOracle o = oracle_of(*ref_, time_options(cfg_));
  TestTkmp::Via v = make_via(3.7, vr);
  v.observed = 0b111000111u;
  ASSERT_EQ(kmp_->insert_via(v), wbl::Status::kOk);
  o.add(to_oracle(v));
  expect_matches(o);
}

TEST_F(KmpTest, MeanAndCovarianceMatchDenseOracleWithViaPointsIncludingPartialOnes) {
  std::mt19937_64 rng(kSeed);
  DenseOracle o = oracle_of(*ref_, time_options(cfg_));
  TestTkmp::Via full = make_via(2.13, rng);
  TestTkmp::Via partial = make_via(5.02, rng);
  partial.observed = 0b111000111u;  // position + base; velocity don't care (mask)
  TestTkmp::Via huge = make_via(7.7, rng);
  for (int r = 3; r < 6; ++r) huge.sigma(r, r) = 1e6;  // the paper's "don't care" convention
  for (const auto* v : {&full, &partial, &huge}) {
    ASSERT_EQ(kmp_->insert_via(*v), wbl::Status::kOk);
    o.add(to_oracle(*v));
  }
  EXPECT_EQ(kmp_->via_count(), 3);
  expect_matches(o);
}

TEST_F(KmpTest, SeparateCovarianceRegulariserMatchesOracle) {
  cfg_.hyper.lambda1 = 0.7;
  cfg_.hyper.lambda2 = 60.0;  // robInfLib's lamdac
  ASSERT_EQ(kmp_->init(cfg_, *ref_), wbl::Status::kOk);
  EXPECT_TRUE(kmp_->separate_covariance_system());
  std::mt19937_64 rng(kSeed + 7);
  DenseOracle o = oracle_of(*ref_, time_options(cfg_));
  TestTkmp::Via v = make_via(4.4, rng);
  v.observed = 0b111000111u;
  ASSERT_EQ(kmp_->insert_via(v), wbl::Status::kOk);
  o.add(to_oracle(v));
  expect_matches(o);
}

TEST_F(KmpTest, FiniteDifferenceKernelMatchesOracleAndAnalyticKernelClosely) {
  cfg_.derivative_kernel = DerivativeKernel::kFiniteDifference;
  auto fd = std::make_unique<TestTkmp>();
  ASSERT_EQ(fd->init(cfg_, *ref_), wbl::Status::kOk);
  std::swap(fd, kmp_);
  // Mean to 1e-9; covariance to 5e-6 (measured 1.3e-6): the FD d2k/dta dtb = (2g(d) - g(d-dt) - g(d+dt))/dt^2
  // carries ~eps/dt^2 = 2e-10 relative rounding in double (the oracle evaluates it in long double), and eq. 4's
  // k** - k* A^-1 k*^T cancellation (~1e-4) amplifies it. The analytic kernel (default) has no such term: 1e-9.
  {
    const DenseOracle o = oracle_of(*ref_, time_options(cfg_));
    expect_matches(o, 1e-9, false);
    expect_matches(o, 5e-6, true);
  }
  // Same reference, analytic vs FD derivative kernel: velocities agree to ~dt-order (Huang et al., IJRR 2019: 6e-3 /
  // 12).
  for (double t : {1.0, 4.2, 8.9}) {
    TestTkmp::Input s;
    s(0) = t;
    TestTkmp::Output a, f;
    ASSERT_EQ(fd->predict_mean(s, a), wbl::Status::kOk);  // fd now holds the analytic model
    ASSERT_EQ(kmp_->predict_mean(s, f), wbl::Status::kOk);
    EXPECT_LE((a - f).cwiseAbs().maxCoeff(), 5e-3) << t;
  }
}

TEST_F(KmpTest, HugeVarianceRowsAreDroppedExactlyLikeAMask) {
  std::mt19937_64 rng(kSeed + 1);
  TestTkmp::Via a = make_via(3.3, rng);
  TestTkmp::Via b = a;
  a.observed = 0b111000111u;
  for (int r = 3; r < 6; ++r) b.sigma(r, r) = 1e6;
  ASSERT_EQ(kmp_->insert_via(a), wbl::Status::kOk);
  const Snapshot sa = snapshot(*kmp_);
  kmp_->clear_vias();
  ASSERT_EQ(kmp_->insert_via(b), wbl::Status::kOk);
  EXPECT_TRUE(bit_identical(sa, snapshot(*kmp_)));
}

TEST_F(KmpTest, ViaPointWithTinyVarianceIsPassedWithin1mmAndDontCareVelocityStaysFree) {
  TestTkmp::Via v;
  v.s(0) = 6.02;  // off the reference grid
  TestTkmp::Input s = v.s;
  TestTkmp::Output learned;
  ASSERT_EQ(kmp_->predict_mean(s, learned), wbl::Status::kOk);
  v.mu = learned;
  v.mu.head<3>() += Eigen::Vector3d(0.2, -0.15, 0.1);      // EE moved [m]
  v.mu.tail<3>() += Eigen::Vector3d(0.3, 0.2, 0.1);        // base moved [m, m, rad]
  v.sigma = Eigen::Matrix<double, 9, 9>::Identity() * 1e-10;
  v.observed = 0b111000111u;  // velocity: don't care
  ASSERT_EQ(kmp_->insert_via(v), wbl::Status::kOk);
  TestTkmp::Output m;
  ASSERT_EQ(kmp_->predict_mean(s, m), wbl::Status::kOk);
  EXPECT_LE((m.head<3>() - v.mu.head<3>()).norm(), 1e-3);
  EXPECT_LE((m.tail<3>() - v.mu.tail<3>()).norm(), 1e-3);
  std::printf("via miss: EE %.3g m, base %.3g\n", (m.head<3>() - v.mu.head<3>()).norm(),
              (m.tail<3>() - v.mu.tail<3>()).norm());
  // The free velocity is whatever the kernel makes of the new shape: not zero, not the learned velocity,
  // and not any value we could have pinned -- pinning it to either changes it to that value.
  const Eigen::Vector3d free_v = m.segment<3>(3);
  EXPECT_GT((free_v - learned.segment<3>(3)).norm(), 0.05);
  EXPECT_GT(free_v.norm(), 0.05);
  for (const Eigen::Vector3d& pinned : {Eigen::Vector3d::Zero().eval(), learned.segment<3>(3).eval()}) {
    TestTkmp::Via p = v;
    p.observed = kAllObserved;
    p.mu.segment<3>(3) = pinned;
    ASSERT_EQ(kmp_->insert_via(p), wbl::Status::kOk);  // replaces (same input)
    EXPECT_EQ(kmp_->via_count(), 1);
    TestTkmp::Output mp;
    ASSERT_EQ(kmp_->predict_mean(s, mp), wbl::Status::kOk);
    EXPECT_LE((mp.segment<3>(3) - pinned).norm(), 1e-3);
    EXPECT_GT((mp.segment<3>(3) - free_v).norm(), 0.05);
  }
}

TEST_F(KmpTest, InsertAtSameInputReplacesAndMatchesOracleOfTheNewPointOnly) {
  std::mt19937_64 rng(kSeed + 2);
  const TestTkmp::Via a = make_via(4.0, rng);
  TestTkmp::Via b = make_via(4.0 + 0.5 * cfg_.via_replace_tolerance, rng);
  b.observed = 0b000111111u;  // base don't care
  ViaId ia = kNoVia, ib = kNoVia;
  ASSERT_EQ(kmp_->insert_via(a, &ia), wbl::Status::kOk);
  ASSERT_EQ(kmp_->insert_via(b, &ib), wbl::Status::kOk);
  EXPECT_EQ(kmp_->via_count(), 1);
  EXPECT_NE(ia, ib);
  EXPECT_EQ(kmp_->find_via(b.s), ib);
  TestTkmp::Via out;
  EXPECT_EQ(kmp_->get_via(ia, out), wbl::Status::kNotFound);  // stale handle
  ASSERT_EQ(kmp_->get_via(ib, out), wbl::Status::kOk);
  EXPECT_EQ(out.mu, b.mu);
  DenseOracle o = oracle_of(*ref_, time_options(cfg_));
  o.add(to_oracle(b));
  expect_matches(o);
}

TEST_F(KmpTest, ReplaceAndRemoveByHandleMatchOracleOfTheRemainingSet) {
  std::mt19937_64 rng(kSeed + 3);
  const TestTkmp::Via a = make_via(1.5, rng), b = make_via(5.5, rng), c = make_via(8.25, rng);
  ViaId ia, ib, ic, ib2;
  ASSERT_EQ(kmp_->insert_via(a, &ia), wbl::Status::kOk);
  ASSERT_EQ(kmp_->insert_via(b, &ib), wbl::Status::kOk);
  ASSERT_EQ(kmp_->insert_via(c, &ic), wbl::Status::kOk);
  const TestTkmp::Via b2 = make_via(6.1, rng);  // the "object moved": same via, new time and value
  ASSERT_EQ(kmp_->replace_via(ib, b2, &ib2), wbl::Status::kOk);
  ASSERT_EQ(kmp_->remove_via(ia), wbl::Status::kOk);
  EXPECT_EQ(kmp_->remove_via(ia), wbl::Status::kNotFound);
  EXPECT_EQ(kmp_->via_count(), 2);
  DenseOracle o = oracle_of(*ref_, time_options(cfg_));
  o.add(to_oracle(c));
  o.add(to_oracle(b2));
  expect_matches(o);
  ASSERT_EQ(kmp_->remove_via_at(c.s), wbl::Status::kOk);
  EXPECT_EQ(kmp_->via_count(), 1);
  EXPECT_EQ(kmp_->via_id(0), ib2);
}

TEST_F(KmpTest, RemoveAllRestoresTheLearnedMeanExactly) {
  const Snapshot learned = snapshot(*kmp_);
  std::mt19937_64 rng(kSeed + 4);
  for (double t : {1.0, 3.0, 7.0}) ASSERT_EQ(kmp_->insert_via(make_via(t, rng)), wbl::Status::kOk);
  EXPECT_FALSE(bit_identical(learned, snapshot(*kmp_)));
  kmp_->clear_vias();
  EXPECT_TRUE(bit_identical(learned, snapshot(*kmp_)));
  // Removing them one by one also ends at the learned reference bit for bit.
  ViaId ids[2];
  ASSERT_EQ(kmp_->insert_via(make_via(2.0, rng), &ids[0]), wbl::Status::kOk);
  ASSERT_EQ(kmp_->insert_via(make_via(9.0, rng), &ids[1]), wbl::Status::kOk);
  ASSERT_EQ(kmp_->remove_via(ids[1]), wbl::Status::kOk);
  ASSERT_EQ(kmp_->remove_via(ids[0]), wbl::Status::kOk);
  EXPECT_TRUE(bit_identical(learned, snapshot(*kmp_)));
}

TEST_F(KmpTest, FullBufferReturnsCapacityExceededAndLeavesModelBitIdentical) {
  std::mt19937_64 rng(kSeed + 5);
  for (int i = 0; i < TestTkmp::kViaCapacity; ++i)
    ASSERT_EQ(kmp_->insert_via(make_via(0.5 + 1.4 * i, rng)), wbl::Status::kOk);
  const Snapshot full = snapshot(*kmp_);
  EXPECT_EQ(kmp_->insert_via(make_via(9.9, rng)), wbl::Status::kCapacityExceeded);
  EXPECT_TRUE(bit_identical(full, snapshot(*kmp_)));
  // Replacing in a full buffer is fine.
  EXPECT_EQ(kmp_->insert_via(make_via(0.5, rng)), wbl::Status::kOk);
  EXPECT_EQ(kmp_->via_count(), TestTkmp::kViaCapacity);
}

TEST_F(KmpTest, BadViaPointsReturnStatusAndLeaveModelBitIdentical) {
  std::mt19937_64 rng(kSeed + 6);
  ASSERT_EQ(kmp_->insert_via(make_via(3.0, rng)), wbl::Status::kOk);
  const Snapshot before = snapshot(*kmp_);
  struct Case {
    const char* name;
    TestTkmp::Via v;
    wbl::Status expect;
  };
  std::vector<Case> cases;
  auto good = [&] { return make_via(5.0, rng); };
  {
    Case c{"NaN input", good(), wbl::Status::kInvalidArgument};
    c.v.s(0) = kNaN;
    cases.push_back(c);
  }
  {
    Case c{"NaN mean", good(), wbl::Status::kInvalidArgument};
    c.v.mu(4) = kNaN;
    cases.push_back(c);
  }
  {
    Case c{"Inf in a don't-care sigma row", good(), wbl::Status::kInvalidArgument};
    c.v.sigma(3, 3) = kInf;
    cases.push_back(c);
  }
  {
    Case c{"non-PD sigma", good(), wbl::Status::kNotPositiveDefinite};
    c.v.sigma(0, 0) = -1e-6;
    cases.push_back(c);
  }
  {
    Case c{"asymmetric sigma", good(), wbl::Status::kInvalidArgument};
    c.v.sigma(0, 1) += 1e-3;
    cases.push_back(c);
  }
  {
    Case c{"via before t_1", good(), wbl::Status::kOutOfDomain};
    c.v.s(0) = -0.01;
    cases.push_back(c);
  }
  {
    Case c{"via after t_N", good(), wbl::Status::kOutOfDomain};
    c.v.s(0) = kTend + 0.01;
    cases.push_back(c);
  }
  {
    Case c{"no observed row", good(), wbl::Status::kInvalidArgument};
    c.v.observed = 0;
    cases.push_back(c);
  }
  for (const Case& c : cases) {
    EXPECT_EQ(kmp_->insert_via(c.v), c.expect) << c.name;
    EXPECT_TRUE(bit_identical(before, snapshot(*kmp_))) << c.name;
  }
  EXPECT_EQ(kmp_->remove_via(kNoVia), wbl::Status::kNotFound);
  EXPECT_EQ(kmp_->remove_via(0xDEAD0001u), wbl::Status::kNotFound);
  TestTkmp::Input s;
  s(0) = 9.0;
  EXPECT_EQ(kmp_->remove_via_at(s), wbl::Status::kNotFound);
  EXPECT_TRUE(bit_identical(before, snapshot(*kmp_)));
}

TEST_F(KmpTest, AtomicUpdateWithOneBadEditChangesNothing) {
  std::mt19937_64 rng(kSeed + 8);
  ViaId keep;
  ASSERT_EQ(kmp_->insert_via(make_via(2.0, rng), &keep), wbl::Status::kOk);
  const Snapshot before = snapshot(*kmp_);
  TestTkmp::Edit e[2];
  e[0].kind = ViaEditKind::kRemove;
  e[0].target = keep;
  e[1].via = make_via(4.0, rng);
  e[1].via.sigma(2, 2) = -1.0;
  EXPECT_EQ(kmp_->apply(e, 2), wbl::Status::kNotPositiveDefinite);
  EXPECT_TRUE(bit_identical(before, snapshot(*kmp_)));
  e[1].via = make_via(4.0, rng);
  e[0].target = keep + 256;  // stale
  EXPECT_EQ(kmp_->apply(e, 2), wbl::Status::kNotFound);
  EXPECT_TRUE(bit_identical(before, snapshot(*kmp_)));
  EXPECT_EQ(kmp_->apply(e, 0), wbl::Status::kInvalidArgument);
  EXPECT_EQ(kmp_->apply(e, wbl::kKmpMaxViaEditsPerUpdate + 1), wbl::Status::kInvalidArgument);
  EXPECT_TRUE(bit_identical(before, snapshot(*kmp_)));
}

TEST_F(KmpTest, ConflictingViaPointsGiveNotPositiveDefiniteAndChangeNothing) {
  // Two pinned via-points 1 ns apart (tolerance 0: no replacement) with different values: S is numerically singular.
  cfg_.via_replace_tolerance = 0.0;
  ASSERT_EQ(kmp_->init(cfg_, *ref_), wbl::Status::kOk);
  std::mt19937_64 rng(kSeed + 9);
  TestTkmp::Via a = make_via(5.0, rng);
  a.sigma = Eigen::Matrix<double, 9, 9>::Identity() * 1e-300;
  ASSERT_EQ(kmp_->insert_via(a), wbl::Status::kOk);
  const Snapshot before = snapshot(*kmp_);
  TestTkmp::Via b = a;
  b.s(0) += 1e-9;
  b.mu(0) += 0.1;
  EXPECT_EQ(kmp_->insert_via(b), wbl::Status::kNotPositiveDefinite);
  EXPECT_TRUE(bit_identical(before, snapshot(*kmp_)));
}

TEST_F(KmpTest, InitRejectsBadModelsAndLeavesThePreviousModelUnchanged) {
  const Snapshot before = snapshot(*kmp_);
  auto bad = std::make_unique<TestTkmp::Reference>(*ref_);
  bad->count = 0;
  EXPECT_EQ(kmp_->init(cfg_, *bad), wbl::Status::kSizeMismatch);
  bad->count = kN + 1;
  EXPECT_EQ(kmp_->init(cfg_, *bad), wbl::Status::kSizeMismatch);
  *bad = *ref_;
  bad->points[7].mu(2) = kNaN;
  EXPECT_EQ(kmp_->init(cfg_, *bad), wbl::Status::kInvalidArgument);
  *bad = *ref_;
  bad->points[7].sigma(8, 8) = kInf;
  EXPECT_EQ(kmp_->init(cfg_, *bad), wbl::Status::kInvalidArgument);
  *bad = *ref_;
  bad->points[8].s = bad->points[7].s;  // time not strictly increasing
  EXPECT_EQ(kmp_->init(cfg_, *bad), wbl::Status::kInvalidArgument);
  *bad = *ref_;
  bad->points[3].sigma(4, 4) = -1.0;
  EXPECT_EQ(kmp_->init(cfg_, *bad), wbl::Status::kNotPositiveDefinite);
  for (double l : {0.0, -1.0, kNaN, kInf}) {
    KmpConfig c = cfg_;
    c.hyper.length_scale = l;
    EXPECT_EQ(kmp_->init(c, *ref_), wbl::Status::kInvalidConfig) << l;
    c = cfg_;
    c.hyper.lambda1 = l;
    EXPECT_EQ(kmp_->init(c, *ref_), wbl::Status::kInvalidConfig) << l;
    c = cfg_;
    c.hyper.lambda2 = l;
    EXPECT_EQ(kmp_->init(c, *ref_), wbl::Status::kInvalidConfig) << l;
  }
  KmpConfig c = cfg_;
  c.derivative_kernel = DerivativeKernel::kFiniteDifference;
  c.fd_dt = 2.0;  // larger than the length scale
  EXPECT_EQ(kmp_->init(c, *ref_), wbl::Status::kInvalidConfig);
  EXPECT_TRUE(bit_identical(before, snapshot(*kmp_)));
}

TEST(Kmp, CallsBeforeInitReturnNotInitialized) {
  auto k = std::make_unique<TestTkmp>();
  TestTkmp::Input s = TestTkmp::Input::Zero();
  TestTkmp::Output m;
  EXPECT_EQ(k->predict_mean(s, m), wbl::Status::kNotInitialized);
  EXPECT_EQ(k->insert_via(TestTkmp::Via{}), wbl::Status::kNotInitialized);
  EXPECT_FALSE(k->initialized());
}

TEST_F(KmpTest, QueriesOutsideTheSpanAreClampedAndFlagged) {
  TestTkmp::Input s, e;
  s(0) = -3.0;
  e(0) = 0.0;
  TestTkmp::Output m, me;
  QueryInfo info;
  ASSERT_EQ(kmp_->predict_mean(s, m, &info), wbl::Status::kOk);
  EXPECT_TRUE(info.clamped);
  EXPECT_TRUE(info.outside_span);
  ASSERT_EQ(kmp_->predict_mean(e, me, &info), wbl::Status::kOk);
  EXPECT_FALSE(info.clamped);
  EXPECT_EQ(m, me);
  s(0) = kNaN;
  EXPECT_EQ(kmp_->predict_mean(s, m), wbl::Status::kInvalidArgument);
}

TEST_F(KmpTest, RandomEditSequencesMatchTheOracle) {
  std::mt19937_64 rng(kSeed + 10);
  std::uniform_real_distribution<double> ut(0.0, kTend);
  std::uniform_int_distribution<int> op(0, 3);
  struct Active {
    ViaId id;
    TestTkmp::Via v;
  };
  std::vector<Active> active;
  for (int step = 0; step < 12; ++step) {
    const int o = active.empty() ? 0 : op(rng);
    if (o <= 1 && static_cast<int>(active.size()) < TestTkmp::kViaCapacity) {
      TestTkmp::Via v = make_via(ut(rng), rng, 1e-5);
      if (o == 1) v.observed = 0b111000111u;
      ViaId id;
      ASSERT_EQ(kmp_->insert_via(v, &id), wbl::Status::kOk);
      active.push_back({id, v});
    } else if (o == 2 && !active.empty()) {
      const size_t k = rng() % active.size();
      TestTkmp::Via v = make_via(ut(rng), rng, 1e-5);
      ViaId id;
      ASSERT_EQ(kmp_->replace_via(active[k].id, v, &id), wbl::Status::kOk);
      active[k] = {id, v};
    } else if (!active.empty()) {
      const size_t k = rng() % active.size();
      ASSERT_EQ(kmp_->remove_via(active[k].id), wbl::Status::kOk);
      active.erase(active.begin() + static_cast<long>(k));
    }
    ASSERT_EQ(kmp_->via_count(), static_cast<int>(active.size()));
    if (step % 3 == 2) {
      DenseOracle o2 = oracle_of(*ref_, time_options(cfg_));
      for (const auto& a : active) o2.add(to_oracle(a.v));
      expect_matches(o2, 1e-9, false);
    }
  }
}

TEST_F(KmpTest, QueryInsertionAndRemovalDoNotAllocate) {
  std::mt19937_64 rng(kSeed + 11);
  const TestTkmp::Via a = make_via(2.5, rng), b = make_via(6.5, rng);
  TestTkmp::Input s;
  s(0) = 4.0;
  TestTkmp::Output m;
  TestTkmp::OutputCov c;
  wbl::test::AllocGuard guard;
  ViaId ia = kNoVia, ib = kNoVia;
  bool ok = kmp_->insert_via(a, &ia) == wbl::Status::kOk;
  ok = ok && kmp_->insert_via(b, &ib) == wbl::Status::kOk;
  ok = ok && kmp_->predict_mean(s, m) == wbl::Status::kOk;
  ok = ok && kmp_->predict(s, m, c) == wbl::Status::kOk;
  ok = ok && kmp_->replace_via(ia, b, &ia) == wbl::Status::kOk;
  ok = ok && kmp_->remove_via(ia) == wbl::Status::kOk;
  kmp_->clear_vias();
  guard.disarm();
  EXPECT_TRUE(ok);
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

// ---- M-KMP (vector input) -------------------------------------------------------------------------------------

OracleOptions m_options(const KmpConfig& c, const TestMkmp::Prior* prior) {
  OracleOptions o;
  o.input_dim = 3;
  o.output_dim = 3;
  o.deriv_pairs = 0;
  o.length_scale = c.hyper.length_scale;
  o.lambda1 = c.hyper.lambda1;
  o.lambda2 = c.hyper.lambda2;
  if (prior != nullptr) {
    o.prior_offset = prior->offset;
    o.prior_gain = prior->gain;
  }
  return o;
}

TEST(Mkmp, VectorInputMeanAndCovarianceMatchOracleWithResidualPrior) {
  auto ref = std::make_unique<TestMkmp::Reference>();
  make_m_reference(*ref, 30);
  KmpConfig cfg;
  cfg.hyper.length_scale = 0.3;
  TestMkmp::Prior prior;
  prior.offset << -0.7, -0.15, -0.06;
  prior.gain << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.1, 0.0, 0.0;
  auto k = std::make_unique<TestMkmp>();
  ASSERT_EQ(k->init(cfg, *ref, prior), wbl::Status::kOk);
  DenseOracle o = oracle_of(*ref, m_options(cfg, &prior));
  TestMkmp::Via v;
  v.s = Eigen::Vector3d(2.0, 0.3, 0.95);
  v.mu = Eigen::Vector3d(1.2, 0.2, 0.25);
  v.sigma = Eigen::Matrix3d::Identity() * 1e-5;
  ASSERT_EQ(k->insert_via(v), wbl::Status::kOk);
  OraclePoint op;
  op.s = v.s;
  op.mu = v.mu;
  op.sigma = v.sigma;
  op.obs = {0, 1, 2};
  o.add(op);
  std::mt19937_64 rng(kSeed);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d x = ee_path(i / 19.0) + Eigen::Vector3d(u(rng), u(rng), u(rng));
    TestMkmp::Output m;
    TestMkmp::OutputCov c;
    ASSERT_EQ(k->predict(x, m, c), wbl::Status::kOk);
    EXPECT_LE(rel_err(m, o.mean(x)), 1e-9);
    EXPECT_LE(rel_err(c, o.cov(x)), 1e-9);
  }
}

TEST(Mkmp, FarFromTheDemosThePredictionRevertsToThePriorNotTheOrigin) {
  auto ref = std::make_unique<TestMkmp::Reference>();
  make_m_reference(*ref, 30);
  KmpConfig cfg;
  cfg.hyper.length_scale = 0.2;
  TestMkmp::Prior prior;  // the synthetic base_of() is affine: fit it exactly
  prior.offset << -0.7, -0.15, -0.06;
  prior.gain << 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.1, 0.0, 0.0;
  auto with = std::make_unique<TestMkmp>();
  auto without = std::make_unique<TestMkmp>();
  ASSERT_EQ(with->init(cfg, *ref, prior), wbl::Status::kOk);
  ASSERT_EQ(without->init(cfg, *ref), wbl::Status::kOk);
  const Eigen::Vector3d far(3.0, 1.6, 0.93);  // ~1 m beside the demonstrated EE path
  TestMkmp::Output a, b;
  QueryInfo info;
  ASSERT_EQ(with->predict_mean(far, a, &info), wbl::Status::kOk);
  EXPECT_TRUE(info.outside_span);
  EXPECT_FALSE(info.clamped);
  ASSERT_EQ(without->predict_mean(far, b), wbl::Status::kOk);
  EXPECT_LE((a - base_of(far)).norm(), 1e-6);
  EXPECT_LE(b.norm(), 1e-3);  // plain RBF KMP collapses to the world origin
}

}  // namespace
