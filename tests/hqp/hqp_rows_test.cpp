/// Unit tests of the HQP's inequality rows (C x <= d above level 0): hand-derived feasible and infeasible row sets,
/// the row-aware KKT oracle on seeded random problems of every row family, iteration bound, warm start, bad input,
/// allocation freedom, and row_count = 0 reproducing the box-only solver bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "alloc_guard.hpp"
#include "hqp_kkt.hpp"
#include "small_solvers.hpp"
#include "slow_target.hpp"
#include "wbl/bench/hqp_problem_gen.hpp"
#include "wbl/bench/hqp_row_problem_gen.hpp"
#include "wbl/hqp/hqp.hpp"

namespace {

using namespace wbl::hqp;
using namespace wbl::hqp::testing;
using wbl::Status;

#if defined(__x86_64__)
/// FNV-1a hash of the box-only solver's answers in the RowCountZero test, computed with the solver before the rows
/// existed (same seeds, same loop; x86-64).
constexpr std::uint64_t kBoxOnlyHash = 0x5b1663cfab53de7bULL;
#endif

TEST(HqpRows, ActiveRowCutsTheLevel0AnswerToTheNearestPointOnTheRow) {
  // level 0: x0 = 1, x1 = 1; row x0 + x1 <= 1 -> (0.5, 0.5), the row held.
  Solver<2, 2> s;
  Solver<2, 2>::ProblemType p;
  p.level<0>().a.setIdentity();
  p.level<0>().b << 1, 1;
  p.lo.setConstant(-2);
  p.hi.setConstant(2);
  p.c.row(0) << 1, 1;
  p.d(0) = 1;
  p.row_count = 1;
  Solver<2, 2>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_EQ(r.outcome, Outcome::kOptimal);
  EXPECT_NEAR(r.x(0), 0.5, 1e-14);
  EXPECT_NEAR(r.x(1), 0.5, 1e-14);
  EXPECT_EQ(r.row[0], RowState::kActive);
  EXPECT_FALSE(r.flags.rows_infeasible);
  EXPECT_NEAR(r.row_violation, 0.0, 1e-28);
}

TEST(HqpRows, InactiveRowLeavesTheAnswerUnchanged) {
  Solver<2, 2> s;
  Solver<2, 2>::ProblemType p;
  p.level<0>().a.setIdentity();
  p.level<0>().b << 0.3, -0.2;
  p.lo.setConstant(-1);
  p.hi.setConstant(1);
  p.c.row(0) << 1, 1;
  p.d(0) = 1;
  p.row_count = 1;
  Solver<2, 2>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), 0.3, 1e-14);
  EXPECT_NEAR(r.x(1), -0.2, 1e-14);
  EXPECT_EQ(r.row[0], RowState::kInactive);
}

TEST(HqpRows, RowsAboveLevel0WinOverTheTaskAndLevel1UsesWhatIsLeft) {
  // row x0 <= 0.2 over level 0 (x0 = 1); level 1 (x1 = 0.7) is free: (0.2, 0.7).
  Solver<2, 1, 1> s;
  Solver<2, 1, 1>::ProblemType p;
  p.level<0>().a << 1, 0;
  p.level<0>().b << 1;
  p.level<1>().a << 0, 1;
  p.level<1>().b << 0.7;
  p.lo.setConstant(-1);
  p.hi.setConstant(1);
  p.c.row(0) << 1, 0;
  p.d(0) = 0.2;
  p.row_count = 1;
  Solver<2, 1, 1>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), 0.2, 1e-14);
  EXPECT_NEAR(r.x(1), 0.7, 1e-14);
  EXPECT_EQ(r.row[0], RowState::kActive);
}

TEST(HqpRows, InfeasibleRowsAreRelaxedByTheirMinimalViolationAndKeptThereForLowerLevels) {
  // x0 <= -0.5 and -x0 <= -0.5 (x0 >= 0.5) contradict: min (x0 + 0.5)^2 + (0.5 - x0)^2 -> x0 = 0, w = (0.5, 0.5).
  // Level 0 (x0 = 1, x1 = 0.3) may not move x0 (that would raise one violation more than it lowers the other).
  Solver<2, 2> s;
  Solver<2, 2>::ProblemType p;
  p.level<0>().a.setIdentity();
  p.level<0>().b << 1, 0.3;
  p.lo.setConstant(-1);
  p.hi.setConstant(1);
  p.c.row(0) << 1, 0;
  p.d(0) = -0.5;
  p.c.row(1) << -1, 0;
  p.d(1) = -0.5;
  p.row_count = 2;
  Solver<2, 2>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_EQ(r.outcome, Outcome::kOptimal);
  EXPECT_NEAR(r.x(0), 0.0, 1e-14);
  EXPECT_NEAR(r.x(1), 0.3, 1e-14);
  EXPECT_TRUE(r.flags.rows_infeasible);
  EXPECT_EQ(r.row[0], RowState::kRelaxed);
  EXPECT_EQ(r.row[1], RowState::kRelaxed);
  EXPECT_NEAR(r.row_violation, 0.5, 1e-14);
}

TEST(HqpRows, RowBeyondTheBoxIsMetAsFarAsTheBoxAllowsAndLocksTheBounds) {
  // x0 + x1 <= -3 on [-1, 1]^2: best is (-1, -1) (violation 1), both bounds locked by the row level.
  Solver<3, 3> s;
  Solver<3, 3>::ProblemType p;
  p.level<0>().a.setIdentity();
  p.level<0>().b << 1, 1, 0.4;
  p.lo.setConstant(-1);
  p.hi.setConstant(1);
  p.c.row(0) << 1, 1, 0;
  p.d(0) = -3;
  p.row_count = 1;
  Solver<3, 3>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_NEAR(r.x(0), -1.0, 1e-15);
  EXPECT_NEAR(r.x(1), -1.0, 1e-15);
  EXPECT_NEAR(r.x(2), 0.4, 1e-14);
  EXPECT_EQ(r.locked_at[0], kLockedByRows);
  EXPECT_EQ(r.locked_at[1], kLockedByRows);
  EXPECT_EQ(r.row[0], RowState::kRelaxed);
  EXPECT_NEAR(r.row_violation, 1.0, 1e-14);
}

TEST(HqpRows, DuplicateAndImpliedRowsGiveTheSameAnswerAsTheRowAlone) {
  Solver<2, 2> s;
  Solver<2, 2>::ProblemType p;
  p.level<0>().a.setIdentity();
  p.level<0>().b << 1, 1;
  p.lo.setConstant(-2);
  p.hi.setConstant(2);
  p.c.row(0) << 1, 1;
  p.d(0) = 1;
  p.c.row(1) << 1, 1;
  p.d(1) = 1;
  p.c.row(2) << 2, 2;
  p.d(2) = 2;
  p.c.row(3) << 1, 0;  // x0 <= 0.5 + x1 <= 0.5 imply the first row
  p.d(3) = 0.5;
  p.c.row(4) << 0, 1;
  p.d(4) = 0.5;
  p.row_count = 5;
  Solver<2, 2>::ResultType r;
  ASSERT_EQ(s.solve(p, r), Status::kOk);
  EXPECT_EQ(r.outcome, Outcome::kOptimal);
  EXPECT_NEAR(r.x(0), 0.5, 1e-14);
  EXPECT_NEAR(r.x(1), 0.5, 1e-14);
}

TEST(HqpRows, ProjectInstanceSatisfiesRowAwareLexicographicKktOnRandomProblemsOfEveryRowFamily) {
  WholeBodyHqp s;
  Settings st;
  st.warm_start = false;
  ASSERT_EQ(s.configure(st), Status::kOk);
  WholeBodyHqpResult r;
  for (RowFamily rf : {RowFamily::kFeasibleActive, RowFamily::kInfeasible, RowFamily::kDegenerate,
                       RowFamily::kInactive}) {
    for (Family f : {Family::kReachable, Family::kSaturated}) {
      Generator g(0x5eed'0000ULL + 16u * static_cast<unsigned>(rf) + static_cast<unsigned>(f));
      double worst = 0.0, primal = 0.0;
      int not_optimal = 0, active = 0, infeasible = 0;
      for (int k = 0; k < 1500; ++k) {
        Sample smp = g.next(f);
        add_rows(g, smp.p, rf);
        ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
        not_optimal += r.outcome == Outcome::kOptimal ? 0 : 1;
        active += r.active_rows > 0 ? 1 : 0;
        infeasible += r.flags.rows_infeasible ? 1 : 0;
        const KktReport rep = check_kkt(smp.p, r.x, true);
        primal = std::max(primal, rep.primal);  // the box holds at every answer, optimal or not
        if (r.outcome != Outcome::kOptimal) {
          // An iteration-limited answer (flagged, Outcome::kIterationLimit) is feasible but need not be optimal.
          std::printf("%s/%s problem %d: %d iterations, not optimal, KKT %.2e (rows %d)\n", to_string(rf),
                      to_string(f), k, r.iterations, rep.worst(), smp.p.row_count);
          continue;
        }
        worst = std::max(worst, rep.worst());
        if (rep.worst() > 1e-9) {
          std::printf("%s/%s problem %d: KKT %.2e (rows %d)\n", to_string(rf), to_string(f), k, rep.worst(),
                      smp.p.row_count);
        }
        if (!r.flags.rows_infeasible) {  // feasible rows hold at the answer
          const Eigen::VectorXd v = smp.p.c.topRows(smp.p.row_count) * r.x - smp.p.d.head(smp.p.row_count);
          EXPECT_LE(v.maxCoeff(), 1e-9 * (1.0 + smp.p.d.head(smp.p.row_count).cwiseAbs().maxCoeff()));
        }
      }
      std::printf("%s/%s: worst KKT %.2e, box violation %.1e, not optimal %d, with active rows %d, infeasible %d\n",
                  to_string(rf), to_string(f), worst, primal, not_optimal, active, infeasible);
      // Dependent row sets can make the active set zig-zag to the iteration bound: on aarch64 1 of these 1500
      // problems does (on x86-64 none). At most 2 per 1000 may end there; every other answer is optimal.
      EXPECT_LE(not_optimal, rf == RowFamily::kDegenerate ? 3 : 0);
      EXPECT_LE(worst, 1e-9);
      EXPECT_LE(primal, 0.0);
      if (rf == RowFamily::kInfeasible) {
        EXPECT_GT(infeasible, 1400);
      } else {
        EXPECT_EQ(infeasible, 0);
      }
      if (rf == RowFamily::kFeasibleActive) {
        EXPECT_GT(active, 750);
      }
      if (rf == RowFamily::kInactive) {
        EXPECT_EQ(active, 0);
      }
    }
  }
}

TEST(HqpRows, WarmStartWithRowsGivesTheColdAnswer) {
  Generator g(0x3a3a);
  WholeBodyHqp warm, cold;
  Settings st;
  st.warm_start = false;
  ASSERT_EQ(cold.configure(st), Status::kOk);
  WholeBodyHqpResult rw, rc;
  Sample smp = g.next(Family::kReachable);
  add_rows(g, smp.p, RowFamily::kFeasibleActive);
  for (int k = 0; k < 200; ++k) {
    // a slowly changing problem, as along a trajectory
    smp.p.d.head(smp.p.row_count).array() += 1e-4 * std::sin(0.1 * k);
    smp.p.level<0>().b.array() += 1e-3 * std::cos(0.05 * k);
    ASSERT_EQ(warm.solve(smp.p, rw), Status::kOk);
    ASSERT_EQ(cold.solve(smp.p, rc), Status::kOk);
    EXPECT_LE((rw.x - rc.x).lpNorm<Eigen::Infinity>(), 1e-9) << "tick " << k;
  }
}

// Problems per family of the warm-start test. Natively 3600: the negative-step defect it guards against first shows
// at degenerate/saturated problem 3576. On a slow target (qemu, sanitizers) 400.
constexpr int kWarmStartProblems = wbl::test::kSlowTarget ? 400 : 3600;

TEST(HqpRows, WarmStartsFromTheBoxOnlyAnswerOrThePreviousAnswerSatisfyRowAwareKktOnRandomProblemsOfEveryRowFamily) {
  // Every problem is solved cold, warm from the box-only answer of the same problem (its x and working set: the
  // screening pass then rejects it and the row-aware pass starts there), and warm from the previous problem's
  // answer along the family's sequence. Every answer flagged optimal must pass the row-aware KKT oracle.
  Settings cold_settings;
  cold_settings.warm_start = false;
  for (RowFamily rf : {RowFamily::kFeasibleActive, RowFamily::kInfeasible, RowFamily::kDegenerate}) {
    for (Family f : {Family::kReachable, Family::kSaturated}) {
      WholeBodyHqp cold, from_box_answer, along_sequence;
      ASSERT_EQ(cold.configure(cold_settings), Status::kOk);
      WholeBodyHqpResult r;
      Generator g(0x77'0000ULL + 16u * static_cast<unsigned>(rf) + static_cast<unsigned>(f));
      double worst = 0.0;
      int not_optimal = 0;
      const auto grade = [&](const WholeBodyHqpProblem& p, const char* start, int k) {
        if (r.outcome != Outcome::kOptimal) {
          ++not_optimal;
          return;
        }
        const double kkt = check_kkt(p, r.x, true).worst();
        worst = std::max(worst, kkt);
        if (kkt > 1e-9) {
          std::printf("%s/%s problem %d, %s: KKT %.2e (rows %d, %d iterations)\n", to_string(rf), to_string(f), k,
                      start, kkt, p.row_count, r.iterations);
        }
      };
      for (int k = 0; k < kWarmStartProblems; ++k) {
        Sample smp = g.next(f);
        add_rows(g, smp.p, rf);
        WholeBodyHqpProblem box_only = smp.p;
        box_only.row_count = 0;
        ASSERT_EQ(cold.solve(smp.p, r), Status::kOk);
        grade(smp.p, "cold", k);
        from_box_answer.reset_warm_start();  // the box-only answer of a cold solve, as the screening pass gives it
        ASSERT_EQ(from_box_answer.solve(box_only, r), Status::kOk);
        ASSERT_EQ(from_box_answer.solve(smp.p, r), Status::kOk);
        EXPECT_TRUE(r.flags.warm_started);
        grade(smp.p, "warm from the box-only answer", k);
        ASSERT_EQ(along_sequence.solve(smp.p, r), Status::kOk);
        grade(smp.p, "warm from the previous answer", k);
      }
      // (An iteration-limited answer is flagged and need not be optimal: a warm start far from the answer can take
      // more iterations than the cold start. Only an answer flagged optimal is graded.)
      std::printf("%s/%s: worst KKT %.2e, not optimal %d\n", to_string(rf), to_string(f), worst, not_optimal);
      EXPECT_LE(worst, 1e-9) << to_string(rf) << "/" << to_string(f);
    }
  }
}

TEST(HqpRows, IterationBoundWithRowsReturnsABoxFeasibleIterateFlagged) {
  Generator g(0x17e2);
  WholeBodyHqp s;
  Settings st;
  st.warm_start = false;
  st.max_iterations = 1;
  ASSERT_EQ(s.configure(st), Status::kOk);
  WholeBodyHqpResult r;
  int limited = 0;
  for (int k = 0; k < 300; ++k) {
    Sample smp = g.next(Family::kSaturated);
    add_rows(g, smp.p, k % 2 == 0 ? RowFamily::kFeasibleActive : RowFamily::kInfeasible);
    ASSERT_EQ(s.solve(smp.p, r), Status::kOk);
    EXPECT_LE(r.iterations, 1);
    EXPECT_TRUE(((r.x - smp.p.lo).array() >= 0.0).all() && ((smp.p.hi - r.x).array() >= 0.0).all());
    limited += r.flags.iteration_limit ? 1 : 0;
  }
  EXPECT_GT(limited, 0);
}

TEST(HqpRows, NanInARowOrARowCountOutOfRangeIsInvalidInput) {
  WholeBodyHqp s;
  WholeBodyHqpResult r;
  Generator g(7);
  Sample smp = g.next(Family::kReachable);
  add_rows(g, smp.p, RowFamily::kFeasibleActive);
  WholeBodyHqpProblem bad = smp.p;
  bad.c(0, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(s.solve(bad, r), Status::kInvalidArgument);
  EXPECT_EQ(r.outcome, Outcome::kInvalidInput);
  EXPECT_EQ(r.x, WholeBodyHqpResult{}.x);
  bad = smp.p;
  bad.row_count = WholeBodyHqpProblem::kMaxRows + 1;
  EXPECT_EQ(s.solve(bad, r), Status::kInvalidArgument);
  bad.row_count = -1;
  EXPECT_EQ(s.solve(bad, r), Status::kInvalidArgument);
  // rows beyond row_count are ignored, whatever they hold
  bad = smp.p;
  bad.c.row(WholeBodyHqpProblem::kMaxRows - 1).setConstant(std::numeric_limits<double>::infinity());
  bad.row_count = std::min(bad.row_count, WholeBodyHqpProblem::kMaxRows - 1);
  EXPECT_EQ(s.solve(bad, r), Status::kOk);
}

/// FNV-1a of x, iterations and objectives over seeded problems (cold and warm, every family) with row_count = 0
/// and the row block filled with NaN rows (`nan_rows`) or zero rows; false in *ok if a solve failed.
std::uint64_t box_only_answers_hash(bool nan_rows, bool* ok) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&h](const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= b[i];
      h *= 1099511628211ULL;
    }
  };
  *ok = true;
  for (int warm = 0; warm < 2; ++warm) {
    WholeBodyHqp s;
    Settings st;
    st.warm_start = warm == 1;
    *ok = *ok && s.configure(st) == Status::kOk;
    WholeBodyHqpResult r;
    for (int f = 0; f < 3; ++f) {
      Generator g(1234u + static_cast<unsigned>(f));
      for (int k = 0; k < 3000; ++k) {
        Sample smp = g.next(static_cast<Family>(f));
        if (nan_rows) {
          smp.p.c.setConstant(std::numeric_limits<double>::quiet_NaN());  // ignored with row_count = 0
          smp.p.d.setConstant(-1.0);
        } else {
          smp.p.c.setZero();
          smp.p.d.setZero();
        }
        *ok = *ok && s.solve(smp.p, r) == Status::kOk;
        mix(r.x.data(), sizeof(double) * 10);
        mix(&r.iterations, sizeof(int));
        mix(r.objective.data(), sizeof(double) * 2);
      }
    }
  }
  return h;
}

TEST(HqpRows, RowsTheBoxOnlyAnswerMeetsGiveExactlyTheBoxOnlyAnswerAndViolatedRowsGetTheirOwnIterationBudget) {
  // Rows far from binding: the answer is the box-only solver's, bit for bit, with no row-aware pass. Rows that cut
  // the box-only answer: the row-aware pass runs (screening_iterations counts the discarded box-only pass) and its
  // own iterations stay within Settings::max_iterations.
  WholeBodyHqp with_rows, box_only;
  Settings st;
  st.warm_start = false;
  ASSERT_EQ(with_rows.configure(st), Status::kOk);
  ASSERT_EQ(box_only.configure(st), Status::kOk);
  WholeBodyHqpResult r, rb;
  Generator g(0x0e1f);
  int screened = 0;
  for (int k = 0; k < 400; ++k) {
    Sample smp = g.next(k % 2 == 0 ? Family::kReachable : Family::kSaturated);
    add_rows(g, smp.p, k % 4 < 2 ? RowFamily::kInactive : RowFamily::kFeasibleActive);
    WholeBodyHqpProblem q = smp.p;
    q.row_count = 0;
    ASSERT_EQ(with_rows.solve(smp.p, r), Status::kOk);
    ASSERT_EQ(box_only.solve(q, rb), Status::kOk);
    if (k % 4 < 2) {
      EXPECT_EQ(std::memcmp(r.x.data(), rb.x.data(), sizeof(double) * 10), 0) << k;
      EXPECT_EQ(r.iterations, rb.iterations) << k;
      EXPECT_EQ(r.screening_iterations, 0) << k;
      EXPECT_EQ(r.active_rows, 0) << k;
    } else if (r.screening_iterations > 0) {
      ++screened;
      EXPECT_EQ(r.screening_iterations, rb.iterations) << k;
      EXPECT_LE(r.iterations, st.max_iterations) << k;
    }
  }
  EXPECT_GT(screened, 50);
}

TEST(HqpRows, RowCountZeroIgnoresTheRowBlockAndReproducesTheBoxOnlySolverBitForBit) {
  bool ok_nan = false, ok_zero = false;
  const std::uint64_t h = box_only_answers_hash(true, &ok_nan);
  ASSERT_TRUE(ok_nan);
#if defined(__x86_64__)
  // The value the box-only solver (before the inequality rows existed) gives; the pinned value is the x86-64
  // build's (other targets' libm gives the generator other problems).
  EXPECT_EQ(h, kBoxOnlyHash) << std::hex << h;
#endif
  // On every target: the row block's contents are ignored with row_count = 0 (NaN rows against zero rows).
  const std::uint64_t h_zero = box_only_answers_hash(false, &ok_zero);
  ASSERT_TRUE(ok_zero);
  EXPECT_EQ(h, h_zero);
}

TEST(HqpRows, SolveWithRowsDoesNotAllocate) {
  Generator g(99);
  WholeBodyHqp s;
  WholeBodyHqpResult r;
  std::vector<WholeBodyHqpProblem> probs;
  for (int k = 0; k < 50; ++k) {
    Sample smp = g.next(k % 2 == 0 ? Family::kReachable : Family::kSaturated);
    add_rows(g, smp.p, static_cast<RowFamily>(k % 4));
    probs.push_back(smp.p);
  }
  wbl::test::AllocGuard guard;
  int ok = 0;
  for (const auto& p : probs) ok += s.solve(p, r) == Status::kOk ? 1 : 0;
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
  guard.disarm();
  EXPECT_EQ(ok, 50);
}

}  // namespace
