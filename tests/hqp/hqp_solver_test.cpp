/// Unit tests of wbl::hqp::Solver: hand-derived small problems, the project instance on seeded random problems
/// (KKT oracle), warm start, iteration bound, bad input, allocation freedom.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "alloc_guard.hpp"
#include "hqp_kkt.hpp"
#include "small_solvers.hpp"
#include "wbl/bench/hqp_problem_gen.hpp"
#include "wbl/hqp/hqp.hpp"

namespace {

using namespace wbl::hqp;
using wbl::Status;

constexpr std::uint64_t kSeed = 0x5eed'4a9bULL;

TEST(Hqp, TwoLevelsHandDerivedLevel1ThenLevel2InItsNullspace) {
  // level 0: x0 + x1 = 1; level 1: x0 = 1 -> (1, 0). With x0 <= 0.8 -> (0.8, 0.2).
  Solver<2, 1, 1> s;
  Solver<2, 1, 1>::ProblemType p;
  p.level<0>().a << 1, 1;
  p.level<0>().b << 1;
  p.level<1>().a << 1, 0;
  p.level<1>().b << 1;
  p.lo << -1, -1;
  p.hi << 1, 1;
  Solver<2, 1, 1>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_EQ(r.outcome, Outcome::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-14);
  EXPECT_NEAR(r.x(1), 0.0, 1e-14);
  p.hi(0) = 0.8;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), 0.8, 1e-14);
  EXPECT_NEAR(r.x(1), 0.2, 1e-14);
  EXPECT_EQ(r.bound[0], BoundState::kUpper);
  EXPECT_NEAR(r.objective[0], 0.0, 1e-28);
  EXPECT_NEAR(r.objective[1], 0.04, 1e-14);
}

TEST(Hqp, UnreachableLevel1LocksItsActiveBoundsAndLevel2UsesTheRest) {
  // level 0: x0 + x1 = 3 on [-1, 1]^3 -> x0 = x1 = 1 (both strongly active, residual 1 kept, not an equality);
  // level 1: x2 = 0.5 and x0 = -5 (cannot move x0 without hurting level 0) -> (1, 1, 0.5).
  Solver<3, 1, 2> s;
  Solver<3, 1, 2>::ProblemType p;
  p.level<0>().a << 1, 1, 0;
  p.level<0>().b << 3;
  p.level<1>().a << 0, 0, 1, 1, 0, 0;
  p.level<1>().b << 0.5, -5;
  p.lo.setConstant(-1);
  p.hi.setConstant(1);
  Solver<3, 1, 2>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_EQ(r.outcome, Outcome::kOptimal);
  EXPECT_NEAR(r.x(0), 1.0, 1e-15);
  EXPECT_NEAR(r.x(1), 1.0, 1e-15);
  EXPECT_NEAR(r.x(2), 0.5, 1e-14);
  EXPECT_NEAR(r.objective[0], 1.0, 1e-14);
  EXPECT_TRUE(r.flags.level_unreachable);
  EXPECT_EQ(r.locked_at[0], 0);
  EXPECT_EQ(r.locked_at[1], 0);
  EXPECT_EQ(r.locked_at[2], -1);
}

TEST(Hqp, LexicographicAnswerDiffersFromTheWeightedSum) {
  // level 0: x0 = 1; level 1: x0 + x1 = 3; x1 in [-1, 1]. Lexicographic: (1, 1), level 0 exact.
  // Weighted sum (both rows in one level): min (x0-1)^2 + (x0+x1-3)^2 -> x1 = 1, x0 = 1.5.
  Solver<2, 1, 1> lex;
  Solver<2, 1, 1>::ProblemType p;
  p.level<0>().a << 1, 0;
  p.level<0>().b << 1;
  p.level<1>().a << 1, 1;
  p.level<1>().b << 3;
  p.lo << -5, -1;
  p.hi << 5, 1;
  Solver<2, 1, 1>::ResultType r;
  ASSERT_EQ(lex.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), 1.0, 1e-14);
  EXPECT_NEAR(r.x(1), 1.0, 1e-14);
  EXPECT_NEAR(r.objective[0], 0.0, 1e-28);

  Solver<2, 2> weighted;
  Solver<2, 2>::ProblemType pw;
  pw.level<0>().a << 1, 0, 1, 1;
  pw.level<0>().b << 1, 3;
  pw.lo = p.lo;
  pw.hi = p.hi;
  Solver<2, 2>::ResultType rw;
  ASSERT_EQ(weighted.solve(pw, rw), Status::kOk);
  EXPECT_NEAR(rw.x(0), 1.5, 1e-14);
  EXPECT_NEAR(rw.x(1), 1.0, 1e-14);
  EXPECT_GT(std::fabs(rw.x(0) - r.x(0)), 0.4);
}

TEST(Hqp, TieBreakGivesTheMinimumNormPointOfTheRemainingFreedom) {
  // level 0: x0 + x1 = 1; level 1: x2 = 0.5; (x0, x1) still free on a line -> tie-break min norm: (0.5, 0.5, 0.5).
  Solver<3, 1, 1> s;
  Solver<3, 1, 1>::ProblemType p;
  p.level<0>().a << 1, 1, 0;
  p.level<0>().b << 1;
  p.level<1>().a << 0, 0, 1;
  p.level<1>().b << 0.5;
  p.lo.setConstant(-1);
  p.hi.setConstant(1);
  p.lo(0) = 0.1;  // the centre start is not the answer
  Solver<3, 1, 1>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_EQ(r.free_dim, 1);
  EXPECT_NEAR(r.x(0), 0.5, 1e-14);
  EXPECT_NEAR(r.x(1), 0.5, 1e-14);
  EXPECT_NEAR(r.x(2), 0.5, 1e-14);
  // a tie-break target moves the answer along the free line only
  p.x_tie << 1, 0, 0;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), 1.0, 1e-14);
  EXPECT_NEAR(r.x(1), 0.0, 1e-14);
  EXPECT_NEAR(r.x(2), 0.5, 1e-14);
  // and the box still wins over the tie-break
  p.x_tie << -3, 4, 0;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), 0.1, 1e-14);
  EXPECT_NEAR(r.x(1), 0.9, 1e-14);
}

TEST(Hqp, FixedVariableIsHeldAndInconsistentBoxIsRepairedToTheMidpointFlagged) {
  Solver<3, 1, 1> s;
  Solver<3, 1, 1>::ProblemType p;
  p.level<0>().a << 1, 1, 1;
  p.level<0>().b << 10;
  p.level<1>().a << 0, 1, -1;
  p.level<1>().b << 0;
  p.lo << 0.2, -1, 0.3;
  p.hi << 0.2, 1, 0.1;  // x0 fixed; x2 inconsistent (lo > hi) -> 0.2
  Solver<3, 1, 1>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_TRUE(r.flags.box_repaired);
  EXPECT_EQ(r.bound[0], BoundState::kFixed);
  EXPECT_EQ(r.bound[2], BoundState::kFixed);
  EXPECT_DOUBLE_EQ(r.x(0), 0.2);
  EXPECT_DOUBLE_EQ(r.x(2), 0.2);
  EXPECT_DOUBLE_EQ(r.x(1), 1.0);  // level 0 saturates x1 at its upper bound
}

TEST(Hqp, NanOrInfInputReturnsZeroSafeCommandAndInvalidArgument) {
  wbl::hqp::testing::Generator gen(kSeed);
  auto smp = gen.next(wbl::hqp::testing::Family::kReachable);
  WholeBodyHqp s;
  WholeBodyHqpResult r;
  ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
  for (int which = 0; which < 4; ++which) {
    auto bad = smp.p;
    const double v = which % 2 == 0 ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    if (which == 0) bad.level<0>().a(2, 3) = v;
    if (which == 1) bad.hi(4) = v;
    if (which == 2) bad.level<1>().b(7) = v;
    if (which == 3) bad.x_tie(0) = v;
    EXPECT_EQ(s.solve(bad, r), Status::kInvalidArgument);
    EXPECT_EQ(r.outcome, Outcome::kInvalidInput);
    EXPECT_TRUE(r.flags.invalid_input);
    EXPECT_EQ(r.x, WholeBodyHqpResult{}.x);
  }
  // recovers on the next valid problem, cold (the warm start was dropped)
  ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
  EXPECT_FALSE(r.flags.warm_started);
  EXPECT_EQ(r.outcome, Outcome::kOptimal);
}

TEST(Hqp, ConfigureRefusesInvalidSettingsAndKeepsThePreviousOnes) {
  WholeBodyHqp s;
  Settings bad;
  bad.max_iterations = 0;
  EXPECT_EQ(s.configure(bad), Status::kInvalidConfig);
  bad = Settings{};
  bad.dual_tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.configure(bad), Status::kInvalidConfig);
  bad = Settings{};
  bad.rank_tolerance = -1.0;
  EXPECT_EQ(s.configure(bad), Status::kInvalidConfig);
  bad = Settings{};
  bad.lock_tolerance = 0.5;
  EXPECT_EQ(s.configure(bad), Status::kInvalidConfig);
  EXPECT_EQ(s.settings().max_iterations, Settings{}.max_iterations);
  Settings good;
  good.max_iterations = 7;
  EXPECT_EQ(s.configure(good), Status::kOk);
  EXPECT_EQ(s.settings().max_iterations, 7);
}

TEST(Hqp, IterationBoundReturnsAFeasibleImprovedIterateFlagged) {
  wbl::hqp::testing::Generator gen(kSeed + 1);
  WholeBodyHqp s;
  Settings st;
  st.max_iterations = 2;
  st.warm_start = false;
  ASSERT_EQ(s.configure(st), Status::kOk);
  int limited = 0;
  for (int k = 0; k < 500; ++k) {
    auto smp = gen.next(wbl::hqp::testing::Family::kSaturated);
    WholeBodyHqpResult r;
    ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
    EXPECT_LE(r.iterations, 2);
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(std::isfinite(r.x(i)));
      EXPECT_GE(r.x(i), smp.p.lo(i));
      EXPECT_LE(r.x(i), smp.p.hi(i));
    }
    if (r.outcome == Outcome::kIterationLimit) {
      ++limited;
      EXPECT_TRUE(r.flags.iteration_limit);
      // the interrupted level improved on the start point (the box centre)
      const WholeBodyHqpProblem::Vector c = 0.5 * (smp.p.lo + smp.p.hi);
      const double f0c = (smp.p.level<0>().a * c - smp.p.level<0>().b).squaredNorm();
      EXPECT_LE(r.objective[0], f0c + 1e-15);
    }
  }
  EXPECT_GT(limited, 100);
}

TEST(Hqp, ProjectInstanceSatisfiesLexicographicKktOnRandomProblemsOfEveryFamily) {
  using wbl::hqp::testing::Family;
  wbl::hqp::testing::Generator gen(kSeed + 2);
  std::printf("seed %llu\n", static_cast<unsigned long long>(kSeed + 2));
  WholeBodyHqp s;
  Settings st;
  st.warm_start = false;
  ASSERT_EQ(s.configure(st), Status::kOk);
  for (Family f : {Family::kReachable, Family::kSaturated, Family::kAblation}) {
    double worst = 0.0;
    int max_it = 0;
    for (int k = 0; k < 2000; ++k) {
      auto smp = gen.next(f);
      WholeBodyHqpResult r;
      ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
      ASSERT_EQ(r.outcome, Outcome::kOptimal) << to_string(f) << " " << k;
      const auto rep = wbl::hqp::testing::check_kkt(smp.p, r.x, true);
      EXPECT_LE(rep.primal, 0.0);
      worst = std::max(worst, rep.worst());
      max_it = std::max(max_it, r.iterations);
      EXPECT_LE(rep.worst(), 1e-9) << to_string(f) << " problem " << k;
    }
    std::printf("%-10s worst relative KKT residual %.2e, max iterations %d\n", to_string(f), worst, max_it);
  }
}

TEST(Hqp, WarmStartFromASaturatedAnswerHoldingMoreBoundsThanLevel2FreedomStaysOptimal) {
  // A saturated answer holds 6-10 bounds; warm-starting an unrelated problem from it gives level 2 more held rows
  // than its freedom (r = 4), so the range-space step must hand over to the nullspace path, which drops the
  // dependent rows. Every answer must still pass the KKT oracle and match the cold solve's objectives.
  using wbl::hqp::testing::Family;
  wbl::hqp::testing::Generator gen(kSeed + 9);
  WholeBodyHqp warm;
  WholeBodyHqp cold;
  Settings st;
  st.warm_start = false;
  ASSERT_EQ(cold.configure(st), Status::kOk);
  int warm_started = 0;
  for (int k = 0; k < 400; ++k) {
    const auto sat = gen.next(Family::kSaturated);
    WholeBodyHqpResult r;
    ASSERT_EQ(warm.solve(sat.p, r), Status::kOk);
    const auto next = gen.next(k % 2 == 0 ? Family::kReachable : Family::kSaturated);
    WholeBodyHqpResult rw, rc;
    ASSERT_EQ(warm.solve(next.p, rw), Status::kOk);
    ASSERT_EQ(cold.solve(next.p, rc), Status::kOk);
    warm_started += rw.flags.warm_started ? 1 : 0;
    ASSERT_EQ(rw.outcome, Outcome::kOptimal) << k;
    EXPECT_LE(wbl::hqp::testing::check_kkt(next.p, rw.x, true).worst(), 1e-9) << k;
    EXPECT_NEAR(rw.objective[0], rc.objective[0], 1e-9 * (1.0 + rc.objective[0])) << k;
    EXPECT_NEAR(rw.objective[1], rc.objective[1], 1e-7 * (1.0 + rc.objective[1])) << k;
  }
  EXPECT_EQ(warm_started, 400);
}

TEST(Hqp, SaturatedLevel1KeepsLevel2WellPosed) {
  // With >= 5 bounds locked by an unreachable level 0, re-imposing J x = J x0* would leave a point or an
  // (numerically) infeasible set; carrying the locked bounds + nullspace keeps level 1 solvable: every solve is
  // optimal and level 1 is never worse than at the level-0 point.
  wbl::hqp::testing::Generator gen(kSeed + 3);
  WholeBodyHqp s;
  int heavy = 0;
  for (int k = 0; k < 3000; ++k) {
    auto smp = gen.next(wbl::hqp::testing::Family::kSaturated);
    WholeBodyHqpResult r;
    ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
    ASSERT_EQ(r.outcome, Outcome::kOptimal);
    int locked0 = 0;
    for (auto l : r.locked_at) locked0 += l == 0 ? 1 : 0;
    if (locked0 >= 5) {
      ++heavy;
      EXPECT_TRUE(r.flags.level_unreachable);
      const auto rep = wbl::hqp::testing::check_kkt(smp.p, r.x, true);
      EXPECT_LE(rep.worst(), 1e-9);
    }
  }
  std::printf("problems with >= 5 bounds locked by level 0: %d / 3000\n", heavy);
  EXPECT_GT(heavy, 100);
}

/// A smooth trajectory: base and arm move along sinusoids, the level targets follow; the box is rebuilt each tick
/// around the previous answer exactly as in the 1 kHz loop.
TEST(Hqp, WarmStartGivesTheSameAnswerWithFewerIterations) {
  using namespace wbl::hqp::testing;
  Generator gen(kSeed + 4);
  Sample smp;
  gen.state(smp);
  WholeBodyHqp warm, cold;
  Settings cs;
  cs.warm_start = false;
  ASSERT_EQ(cold.configure(cs), Status::kOk);
  Vec10 q = smp.q, qd = Vec10::Zero();
  long it_warm = 0, it_cold = 0;
  int warm_used = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    Sample cur;
    cur.q = q;
    cur.qd_prev = qd;
    cur.p.level<0>().a = whole_body_jacobian(q);
    merged_box(q, qd, cur.p.lo, cur.p.hi);
    Vec10 qd_des;
    for (int i = 0; i < 10; ++i) qd_des(i) = 0.5 * kVMax[static_cast<std::size_t>(i)] * std::sin(2.0 * t + 0.3 * i);
    cur.p.level<0>().b = cur.p.level<0>().a * qd_des;
    cur.p.level<1>().a.setIdentity();
    for (int i = 0; i < 10; ++i) cur.p.level<1>().b(i) = 0.8 * qd_des(i) + 0.3 * std::cos(3.0 * t + i);
    WholeBodyHqpResult rw, rc;
    ASSERT_EQ(warm.solve(cur.p, rw), Status::kOk);
    ASSERT_EQ(cold.solve(cur.p, rc), Status::kOk);
    ASSERT_EQ(rw.outcome, Outcome::kOptimal);
    EXPECT_LE((rw.x - rc.x).lpNorm<Eigen::Infinity>(), 1e-9) << "tick " << k;
    it_warm += rw.iterations;
    it_cold += rc.iterations;
    warm_used += rw.flags.warm_started ? 1 : 0;
    qd = rw.x;
    q += qd * kDt;
  }
  std::printf("iterations over 3000 ticks: warm %ld, cold %ld\n", it_warm, it_cold);
  EXPECT_EQ(warm_used, 2999);
  EXPECT_LT(it_warm, it_cold);
}

TEST(Hqp, KktOracleFlagsAPerturbedSolution) {
  // The oracle must not be vacuous: moving an optimal answer by 1e-6 inside the box shows up in some level.
  using namespace wbl::hqp::testing;
  Generator gen(kSeed + 6);
  WholeBodyHqp s;
  int detected = 0, tried = 0;
  for (int k = 0; k < 300; ++k) {
    auto smp = gen.next(static_cast<Family>(k % 2));
    WholeBodyHqpResult r;
    ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
    for (int i = 0; i < 10; ++i) {
      Eigen::VectorXd x = r.x;
      const double step = 1e-6;
      if (x(i) + step > smp.p.hi(i)) continue;
      x(i) += step;
      ++tried;
      detected += check_kkt(smp.p, x, true).worst() > 1e-9 ? 1 : 0;
    }
  }
  EXPECT_EQ(detected, tried);
}

TEST(Hqp, KktOracleNnlsDoesNotStallWhenABlockingMultiplierRoundsToATinyPositive) {
  // Regression for the oracle itself: on this system (the level-2 check of reachable problem 23007 of the ALGLIB
  // test's seed) the Lawson-Hanson interpolation left a leaving multiplier at 3e-241 instead of 0, kept it in the
  // passive set and stopped at residual 0.046. The exact solution is positive: 1.875, 0.0709, 0.00221, 0.276.
  Eigen::MatrixXd c(4, 4);
  c << 0.047584662733820317, -0.18814766362145702, 0.66097661217601589, 0.33887844367269893,  //
      0.047305921283476035, -0.034849857476718205, -0.12640858738073768, 0.47718145983508037,  //
      -0.11568450175581145, 0.74416273205710703, -0.10300592662874339, 0.50604728470133553,    //
      0.045208460372069499, 0.1656605406617713, -0.48750396445542837, -0.34740821757178575;
  Eigen::VectorXd d(4);
  d << 0.17100296660540126, 0.21781630616384715, -0.02459049446040892, -0.00056728223226509659;
  Eigen::VectorXd lam;
  EXPECT_LT(wbl::hqp::testing::nnls(c, d, lam), 1e-12);
  const Eigen::VectorXd exact = c.fullPivLu().solve(d);
  EXPECT_LT((lam - exact).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_GT(exact.minCoeff(), 0.0);
}

TEST(Hqp, SolveDoesNotAllocate) {
  using namespace wbl::hqp::testing;
  Generator gen(kSeed + 5);
  std::vector<Sample> probs;
  for (int k = 0; k < 300; ++k) probs.push_back(gen.next(static_cast<Family>(k % 3)));
  WholeBodyHqp s;
  WholeBodyHqpResult r;
  wbl::test::AllocGuard g;
  int ok = 0;
  for (const auto& smp : probs) ok += s.solve(smp.p, r) == Status::kOk ? 1 : 0;
  auto bad = probs[0].p;
  bad.lo(0) = std::numeric_limits<double>::quiet_NaN();
  ok += s.solve(bad, r) == Status::kInvalidArgument ? 1 : 0;
  EXPECT_EQ(g.heap_calls(), 0u);
  EXPECT_EQ(g.eigen_violations(), 0u);
  g.disarm();
  EXPECT_EQ(ok, 301);
}

}  // namespace
