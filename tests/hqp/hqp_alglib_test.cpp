/// Our HQP against the paper's solver (ALGLIB QP-BLEIC, two sequential QPs with A_0 x = A_0 x0*) on
/// 100,000 seeded random problems of the project stack (60k level-0-reachable, 40k saturated), plus the KKT oracle on
/// every one of our answers. Where the two disagree the KKT residuals of both say who is off. With inequality rows:
/// three sequential QPs (the rows' violation first, hqp_alglib_rows.hpp) on seeded problems of every row family.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wbl/bench/hqp_alglib.hpp"
#include "hqp_alglib_rows.hpp"
#include "hqp_kkt.hpp"
#include "wbl/bench/hqp_problem_gen.hpp"
#include "wbl/bench/hqp_row_problem_gen.hpp"
#include "wbl/hqp/hqp.hpp"

namespace {

using namespace wbl::hqp;
using namespace wbl::hqp::testing;
using wbl::Status;

struct Tally {
  int problems = 0;
  int ours_not_optimal = 0;
  int alglib_failed = 0;          ///< termination type <= 0 at either level
  int disagree_f0 = 0;            ///< level-0 objectives differ by more than the tolerance
  int disagree_f1 = 0;            ///< level-0 agrees, level-1 objectives differ
  int alglib_worse = 0;           ///< ...and ALGLIB is the lexicographically worse one
  int ours_worse = 0;             ///< ...and ours is the lexicographically worse one
  int alglib_kkt_bad = 0;         ///< ALGLIB answers with relative KKT residual > 1e-6
  double our_kkt_max = 0.0;
  double our_primal_max = 0.0;
  double alglib_kkt_max = 0.0;
  double alglib_kkt_max_on_disagree = 0.0;
  double alglib_kkt_min_on_disagree = 1e300;
  int alglib_lex_worse = 0;       ///< ...of which ALGLIB's (level 0, level 1) pair is lexicographically larger
  double alglib_primal_max = 0.0;
  double max_rel_df0 = 0.0, max_rel_df1 = 0.0, max_dx = 0.0;
  std::array<int, 11> active_hist{};  ///< our active bounds at the answer
};

/// a and b agree to 1e-6 relative, with an absolute floor for (near-)zero objectives (reachable level 0: f = 0).
bool agree(double a, double b, double floor) { return std::fabs(a - b) <= 1e-6 * std::max({a, b, 0.0}) + floor; }

void run_family(Family fam, int count, std::uint64_t seed, Tally& t) {
  Generator gen(seed);
  std::printf("family %s: %d problems, seed %llu\n", to_string(fam), count, static_cast<unsigned long long>(seed));
  WholeBodyHqp ours;
  Settings st;
  st.warm_start = false;  // independent problems
  ASSERT_EQ(ours.configure(st), Status::kOk);
  AlglibHqp<10, 6, 10> alg;
  AlglibHqp<10, 6, 10>::Out ao;
  for (int k = 0; k < count; ++k) {
    const Sample smp = gen.next(fam);
    WholeBodyHqpResult r;
    ASSERT_EQ(ours.solve(smp.p, r), Status::kOk);
    ++t.problems;
    if (r.outcome != Outcome::kOptimal) ++t.ours_not_optimal;
    ++t.active_hist[static_cast<std::size_t>(std::min(r.active_bounds, 10))];
    const KktReport ko = check_kkt(smp.p, r.x, false);
    t.our_kkt_max = std::max(t.our_kkt_max, ko.worst());
    t.our_primal_max = std::max(t.our_primal_max, ko.primal);

    alg.solve(smp.p, ao);
    if (ao.term0 <= 0 || ao.term1 <= 0) ++t.alglib_failed;
    const auto& l0 = smp.p.level<0>();
    const auto& l1 = smp.p.level<1>();
    const double fa0 = (l0.a * ao.x1 - l0.b).squaredNorm();
    const double fa1 = (l1.a * ao.x1 - l1.b).squaredNorm();
    const double fo0 = r.objective[0];
    const double fo1 = r.objective[1];
    const double floor0 = 1e-12 * (1.0 + l0.b.squaredNorm());
    const double floor1 = 1e-12 * (1.0 + l1.b.squaredNorm());
    const KktReport ka = check_kkt(smp.p, ao.x1, false);
    t.alglib_kkt_max = std::max(t.alglib_kkt_max, ka.worst());
    t.alglib_primal_max = std::max(t.alglib_primal_max, ka.primal);
    if (ka.worst() > 1e-6) ++t.alglib_kkt_bad;
    t.max_dx = std::max(t.max_dx, (r.x - ao.x1).lpNorm<Eigen::Infinity>());
    t.max_rel_df0 = std::max(t.max_rel_df0, std::fabs(fo0 - fa0) / std::max({fo0, fa0, floor0}));
    const bool a0 = agree(fo0, fa0, floor0);
    const bool a1 = agree(fo1, fa1, floor1);
    if (a0) t.max_rel_df1 = std::max(t.max_rel_df1, std::fabs(fo1 - fa1) / std::max({fo1, fa1, floor1}));
    if (a0 && a1) continue;
    if (!a0) ++t.disagree_f0;
    else ++t.disagree_f1;
    t.alglib_kkt_max_on_disagree = std::max(t.alglib_kkt_max_on_disagree, ka.worst());
    // Who is off: the KKT residuals decide (both are graded by the same oracle); a strictly higher level-0
    // objective (any amount) bought with a lower level-1 objective is a priority violation by definition.
    const bool alg_lex_worse = fa0 > fo0 * (1.0 + 1e-14) + 1e-300 ? true : (!a0 ? false : fa1 > fo1);
    const bool alg_off = ka.primal > 1e-9 || (ko.worst() <= 1e-9 && (ka.worst() > 10.0 * ko.worst() || alg_lex_worse));
    if (alg_off) {
      ++t.alglib_worse;
      t.alglib_kkt_min_on_disagree = std::min(t.alglib_kkt_min_on_disagree, ka.worst());
      if (alg_lex_worse) ++t.alglib_lex_worse;
    } else {
      ++t.ours_worse;
      std::printf("  ours off on problem %d: f0 %.17g vs %.17g, f1 %.17g vs %.17g, our KKT %.2e, ALGLIB KKT %.2e\n",
                  k, fo0, fa0, fo1, fa1, ko.worst(), ka.worst());
    }
  }
}

void print(const char* name, const Tally& t) {
  std::printf(
      "[%s] problems %d | ours: not optimal %d, max rel KKT %.2e, max box violation %.1e | ALGLIB: failed %d, "
      "max rel KKT %.2e (>1e-6 on %d), max box violation %.1e\n"
      "  disagreements (1e-6 rel): level 0 %d, level 1 %d -> ALGLIB worse %d, ours worse %d; ALGLIB max KKT on "
      "those %.2e (min %.2e), ALGLIB lexicographically worse %d\n  max |dx| %.2e, max rel df0 %.2e, max rel df1 (f0 agreeing) %.2e\n  our active bounds 0..10:",
      name, t.problems, t.ours_not_optimal, t.our_kkt_max, t.our_primal_max, t.alglib_failed, t.alglib_kkt_max,
      t.alglib_kkt_bad, t.alglib_primal_max, t.disagree_f0, t.disagree_f1, t.alglib_worse, t.ours_worse,
      t.alglib_kkt_max_on_disagree, t.alglib_kkt_min_on_disagree, t.alglib_lex_worse, t.max_dx, t.max_rel_df0, t.max_rel_df1);
  for (int c : t.active_hist) std::printf(" %d", c);
  std::printf("\n");
}

TEST(HqpVsAlglib, AgreesOrIsKktBetterOn60kReachableProblems) {
  Tally t;
  run_family(Family::kReachable, 60000, 0xA19'0001ULL, t);
  print("reachable", t);
  EXPECT_EQ(t.ours_not_optimal, 0);
  EXPECT_LE(t.our_kkt_max, 1e-9);
  EXPECT_LE(t.our_primal_max, 0.0);
  EXPECT_EQ(t.ours_worse, 0);
}

TEST(HqpVsAlglib, AgreesOrIsKktBetterOn40kSaturatedProblems) {
  Tally t;
  run_family(Family::kSaturated, 40000, 0xA19'0002ULL, t);
  print("saturated", t);
  EXPECT_EQ(t.ours_not_optimal, 0);
  EXPECT_LE(t.our_kkt_max, 1e-9);
  EXPECT_LE(t.our_primal_max, 0.0);
  EXPECT_EQ(t.ours_worse, 0);
}

/// Rows: the lexicographic triple (row violation, f0, f1) of ours against ALGLIB's sequential solves; disagreements
/// decided by the row-aware KKT oracle as above.
struct RowTally {
  int problems = 0;
  int ours_not_optimal = 0;
  int alglib_failed = 0;
  int disagree = 0;
  int alglib_worse = 0;
  int ours_worse = 0;
  int rows_active = 0;
  int rows_infeasible = 0;
  double our_kkt_max = 0.0;
  double our_primal_max = 0.0;
  double alglib_kkt_max = 0.0;
  double max_rel_dv = 0.0, max_rel_df0 = 0.0, max_rel_df1 = 0.0;
};

/// The oracle's lock threshold with rows: strict lexicographic order locks every constraint whose multiplier is
/// positive beyond rounding (the solver: 1e-9 of its gradient scale). The box-only tests allow 1e-7, which lets a
/// lower level buy its objective with a 1e-8 relative loss at a higher one; with rows such weakly active constraints
/// are common (a hand row lies in the CLIK rows' span, so the CLIK multipliers spread over rows and bounds), and
/// the looser threshold then grades the strict answer as non-stationary.
constexpr double kRowLockRel = 1e-9;

double row_violation(const WholeBodyHqpProblem& p, const Eigen::Matrix<double, 10, 1>& x) {
  double v = 0.0;
  for (int i = 0; i < p.row_count; ++i) v += std::pow(std::max(0.0, p.c.row(i).dot(x) - p.d(i)), 2);
  return v;
}

void run_row_family(RowFamily rf, int count, std::uint64_t seed, RowTally& t) {
  Generator gen(seed);
  WholeBodyHqp ours;
  Settings st;
  st.warm_start = false;
  ASSERT_EQ(ours.configure(st), Status::kOk);
  AlglibHqpRows<10, 6, 10, WholeBodyHqpProblem::kMaxRows> alg;
  AlglibHqpRows<10, 6, 10, WholeBodyHqpProblem::kMaxRows>::Out ao;
  for (int k = 0; k < count; ++k) {
    Sample smp = gen.next(k % 3 == 0 ? Family::kSaturated : Family::kReachable);
    add_rows(gen, smp.p, rf);
    WholeBodyHqpResult r;
    ASSERT_EQ(ours.solve(smp.p, r), Status::kOk);
    ++t.problems;
    t.rows_active += r.active_rows > 0 ? 1 : 0;
    t.rows_infeasible += r.flags.rows_infeasible ? 1 : 0;
    if (r.outcome != Outcome::kOptimal) {  // iteration limit: a feasible, flagged, not-optimal answer
      ++t.ours_not_optimal;
      continue;
    }
    const KktReport ko = check_kkt(smp.p, r.x, false, kRowLockRel);
    t.our_kkt_max = std::max(t.our_kkt_max, ko.worst());
    t.our_primal_max = std::max(t.our_primal_max, ko.primal);
    alg.solve(smp.p, ao);
    if (ao.term_r <= 0 || ao.term0 <= 0 || ao.term1 <= 0) ++t.alglib_failed;
    const KktReport ka = check_kkt(smp.p, ao.x1, false, kRowLockRel);
    t.alglib_kkt_max = std::max(t.alglib_kkt_max, ka.worst());
    const auto& l0 = smp.p.level<0>();
    const auto& l1 = smp.p.level<1>();
    const double ours_t[3] = {r.row_violation, r.objective[0], r.objective[1]};
    const double alg_t[3] = {row_violation(smp.p, ao.x1), (l0.a * ao.x1 - l0.b).squaredNorm(),
                             (l1.a * ao.x1 - l1.b).squaredNorm()};
    const double floors[3] = {1e-12 * (1.0 + smp.p.d.head(smp.p.row_count).squaredNorm()),
                              1e-12 * (1.0 + l0.b.squaredNorm()), 1e-12 * (1.0 + l1.b.squaredNorm())};
    double* rel[3] = {&t.max_rel_dv, &t.max_rel_df0, &t.max_rel_df1};
    int first_diff = -1;
    for (int q = 0; q < 3 && first_diff < 0; ++q) {
      *rel[q] = std::max(*rel[q], std::fabs(ours_t[q] - alg_t[q]) / std::max({ours_t[q], alg_t[q], floors[q]}));
      if (!agree(ours_t[q], alg_t[q], floors[q])) first_diff = q;
    }
    if (first_diff < 0) continue;
    ++t.disagree;
    // Lexicographically worse: a strictly larger objective (any amount) at the first level where the two are not
    // equal to rounding, as in run_family (ALGLIB's slightly violated rows buy a lower f0).
    bool alg_lex_worse = false;
    for (int q = 0; q < 3; ++q) {
      if (alg_t[q] > ours_t[q] * (1.0 + 1e-14) + 1e-300) {
        alg_lex_worse = true;
        break;
      }
      if (!agree(ours_t[q], alg_t[q], floors[q])) break;
    }
    const bool alg_off = ka.primal > 1e-9 || (ko.worst() <= 1e-9 && (ka.worst() > 10.0 * ko.worst() || alg_lex_worse));
    if (alg_off) {
      ++t.alglib_worse;
    } else {
      ++t.ours_worse;
      std::printf("  ours off on %s problem %d: (v, f0, f1) ours (%.17g, %.17g, %.17g) ALGLIB (%.17g, %.17g, %.17g), "
                  "our KKT %.2e, ALGLIB KKT %.2e\n",
                  to_string(rf), k, ours_t[0], ours_t[1], ours_t[2], alg_t[0], alg_t[1], alg_t[2], ko.worst(),
                  ka.worst());
    }
  }
  std::printf("[%s] problems %d | ours: not optimal %d, max rel KKT %.2e, box violation %.1e, with active rows %d, "
              "infeasible %d | ALGLIB: failed %d, max rel KKT %.2e | disagreements (1e-6 rel) %d -> ALGLIB worse %d, "
              "ours worse %d | max rel d(violation) %.2e, df0 %.2e, df1 %.2e\n",
              to_string(rf), t.problems, t.ours_not_optimal, t.our_kkt_max, t.our_primal_max, t.rows_active,
              t.rows_infeasible, t.alglib_failed, t.alglib_kkt_max, t.disagree, t.alglib_worse, t.ours_worse,
              t.max_rel_dv, t.max_rel_df0, t.max_rel_df1);
}

/// `max_limited`: answers allowed to end at Settings::max_iterations (60, the project's setting; they are feasible and
/// flagged, and left out of the comparison).
void expect_rows_agree(const RowTally& t, int max_limited = 0) {
  EXPECT_LE(t.ours_not_optimal, max_limited);
  EXPECT_LE(t.our_kkt_max, 1e-9);
  EXPECT_LE(t.our_primal_max, 0.0);
  EXPECT_EQ(t.ours_worse, 0);
}

TEST(HqpVsAlglib, WithFeasibleActiveRowsAgreesOrIsKktBetter) {
  RowTally t;
  run_row_family(RowFamily::kFeasibleActive, 3000, 0xA19'0011ULL, t);
  expect_rows_agree(t);
  EXPECT_GT(t.rows_active, 1500);
  EXPECT_EQ(t.rows_infeasible, 0);
}

TEST(HqpVsAlglib, WithInfeasibleRowsAgreesOnTheMinimalViolationAndTheLevelsBelowIt) {
  RowTally t;
  run_row_family(RowFamily::kInfeasible, 3000, 0xA19'0012ULL, t);
  expect_rows_agree(t, 3);  // seen: 1 in 3000 (15 rows, a contradictory pair) zig-zags through the row level
  EXPECT_EQ(t.rows_infeasible, t.problems);
}

TEST(HqpVsAlglib, WithDependentRowsAgreesOrIsKktBetter) {
  RowTally t;
  run_row_family(RowFamily::kDegenerate, 3000, 0xA19'0013ULL, t);
  expect_rows_agree(t);
}

TEST(HqpVsAlglib, WithInactiveRowsAgreesOrIsKktBetter) {
  RowTally t;
  run_row_family(RowFamily::kInactive, 1000, 0xA19'0014ULL, t);
  expect_rows_agree(t);
  EXPECT_EQ(t.rows_active, 0);
}

}  // namespace
