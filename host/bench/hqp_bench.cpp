/// @file hqp_bench.cpp
/// HQP solve time, ours vs ALGLIB QP-BLEIC (the paper's solver) on identical problems in one run: the project's one
/// HQP-vs-ALGLIB program (`wbl bench` runs it with --json).
///   cold: independent random problems (reachable / saturated families of wbl/bench/hqp_problem_gen.hpp), each
///         solved without warm start;
///   cold with rows: the same problems plus damper-shaped inequality rows (wbl/bench/hqp_row_problem_gen.hpp):
///         "rows-scene" (the controller beside a table: TCP and flange rows against the top, a base corner pair
///         against a wall, mostly active), "rows-active" (1-16 feasible rows cutting the box-only answer) and
///         "rows-infeas" (a row set no point of the box meets); every third problem saturated.
///         ALGLIB is not run on them (its wrapper has no rows); the yardstick is the same run's nullspace_qr;
///   warm: the sequence of problems the controller builds along a shipped scenario (default: the reactive
///         pick-and-place, 31 k ticks, simulator in the loop), solved in order with the warm start as in the 1 kHz
///         loop (ALGLIB: each tick a fresh two-level solve, as the paper does). Without the simulator build, a
///         synthetic closed-loop trajectory.
/// Per solver and set: median / p99 / p99.9 / max in microseconds, as the per-problem minimum over R repeats
/// (noise-robust against a shared machine) and raw (every single timing).
///
/// Usage: wbl_bench_hqp [--cold N] [--ticks N] [--repeats R] [--seed S] [--no-alglib] [--no-rows]
///                      [--scenario FILE]   warm set: the controller's problems along this scenario (.scn)
///                      [--synthetic]       warm set: the synthetic trajectory (--ticks long)
///                      [--sequence FILE]   warm set read from FILE
///                      [--dump FILE]       write the warm set to FILE (same format)
///        wbl_bench_hqp --json [--problems N] [--seed S]
///                      one cold mixed set (every third problem saturated), one pass, both solvers; prints one JSON
///                      object (ours/alglib median, p99, max in us, speedup, max iterations). Exit 3 if this build
///                      has no ALGLIB.
/// Sequence file format: one problem per line, 196 whitespace-separated numbers:
///   A0 (6x10 row-major, 60) b0 (6) A1 (10x10 row-major, 100) b1 (10) lo (10) hi (10).
/// Run pinned: taskset -c 1 ./wbl_bench_hqp
#include <cstdio>
#include <exception>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/QR>
#include <benchmark/benchmark.h>  // DoNotOptimize only: this program times with its own loop

#if defined(WBL_HQP_BENCH_ALGLIB)
#include "wbl/bench/hqp_alglib.hpp"
#endif
#include "wbl/bench/hqp_problem_gen.hpp"
#include "wbl/bench/hqp_row_problem_gen.hpp"
#include "wbl/hqp/hqp.hpp"
#if defined(WBL_HQP_BENCH_SCENARIO)
#include <memory>

#include "wbl/sim/run/model_files.hpp"
#include "wbl/sim/run/runner.hpp"
#include "wbl/sim/scenario.hpp"
#endif

namespace {

using namespace wbl::hqp;
using namespace wbl::hqp::testing;
using Clock = std::chrono::steady_clock;

struct Stats {
  double median, p99, p999, max, mean;
};

Stats stats(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<std::size_t>(f * static_cast<double>(v.size())))]; };
  double sum = 0.0;
  for (double x : v) sum += x;
  return {q(0.5), q(0.99), q(0.999), v.back(), sum / static_cast<double>(v.size())};
}

void row(const char* set, const char* solver, const char* kind, const Stats& s) {
  std::printf("| %-10s | %-16s | %-8s | %8.2f | %8.2f | %8.2f | %9.1f | %8.2f |\n", set, solver, kind, s.median, s.p99,
              s.p999, s.max, s.mean);
}

inline double us_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
}

/// Times one problem set: per-problem minimum over repeats plus all raw timings.
struct Timing {
  std::vector<double> min_us, raw_us;
  long iterations = 0;
  int not_optimal = 0;
};

template <typename Solve>
Timing time_set(const std::vector<WholeBodyHqpProblem>& set, int repeats, Solve&& solve, bool reset_each_repeat,
                const std::function<void()>& reset) {
  Timing t;
  t.min_us.assign(set.size(), 1e300);
  t.raw_us.reserve(set.size() * static_cast<std::size_t>(repeats));
  for (int r = 0; r < repeats; ++r) {
    if (reset_each_repeat) reset();
    for (std::size_t i = 0; i < set.size(); ++i) {
      const auto t0 = Clock::now();
      solve(set[i], t, r == 0);
      const double us = us_since(t0);
      t.min_us[i] = std::min(t.min_us[i], us);
      t.raw_us.push_back(us);
    }
  }
  return t;
}

/// The machine yardstick (`nullspace_qr`): both levels solved with no bounds
/// at all, level 1 by a QR of A0' and level 2 in its nullspace by a QR of A1 N. Not a valid answer when a bound is
/// active; it times the unavoidable linear algebra, so ours / nullspace_qr compares machines of different speed.
Eigen::Matrix<double, 10, 1> nullspace_qr(const WholeBodyHqpProblem& p) {
  const auto& l0 = p.level<0>();
  const auto& l1 = p.level<1>();
  const Eigen::HouseholderQR<Eigen::Matrix<double, 10, 6>> qr0(l0.a.transpose());
  const Eigen::Matrix<double, 10, 10> q = qr0.householderQ();
  const Eigen::Matrix<double, 6, 1> y =
      qr0.matrixQR().template topLeftCorner<6, 6>().template triangularView<Eigen::Upper>().transpose().solve(l0.b);
  const Eigen::Matrix<double, 10, 1> x1 = q.template leftCols<6>() * y;
  const Eigen::Matrix<double, 10, 4> nb = q.template rightCols<4>();
  const Eigen::Matrix<double, 10, 4> an = l1.a * nb;
  const Eigen::HouseholderQR<Eigen::Matrix<double, 10, 4>> qr1(an);
  const Eigen::Matrix<double, 4, 1> z = qr1.solve(Eigen::Matrix<double, 10, 1>(l1.b - l1.a * x1));
  return x1 + nb * z;
}

#if defined(WBL_HQP_BENCH_SCENARIO)
/// The HQP problem of every controller tick of a full simulated run of `path` (its model or the default one).
bool scenario_sequence(const std::string& path, std::vector<WholeBodyHqpProblem>& out, std::string& err) {
  const auto sr = wbl::sim::load_scenario(path);
  if (!sr.ok) {
    err = sr.error;
    return false;
  }
  auto model = std::make_unique<wbl::model::ModelImage>();
  const std::string model_path = !sr.scenario.model.empty() ? sr.scenario.model : wbl::sim::run::default_model_path();
  if (!wbl::sim::run::load_model_file(model_path, *model, &err)) return false;
  auto run = std::make_unique<wbl::sim::run::Runner>();
  if (!run->setup(sr.scenario, *model, model_path, wbl::sim::run::RunOptions{}, &err)) return false;
  out.reserve(run->tick_count());
  while (!run->done()) {
    run->tick();
    out.push_back(run->controller().last_problem());
  }
  return !out.empty();
}
#endif

bool read_sequence(const std::string& path, std::vector<WholeBodyHqpProblem>& out) {
  std::ifstream f(path);
  if (!f) return false;
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    WholeBodyHqpProblem p;
    auto& l0 = p.level<0>();
    auto& l1 = p.level<1>();
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 10; ++j) is >> l0.a(i, j);
    for (int i = 0; i < 6; ++i) is >> l0.b(i);
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) is >> l1.a(i, j);
    for (int i = 0; i < 10; ++i) is >> l1.b(i);
    for (int i = 0; i < 10; ++i) is >> p.lo(i);
    for (int i = 0; i < 10; ++i) is >> p.hi(i);
    if (!is) return false;
    out.push_back(p);
  }
  return !out.empty();
}

void write_sequence(const std::string& path, const std::vector<WholeBodyHqpProblem>& seq) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return;
  std::fprintf(f, "# A0(60) b0(6) A1(100) b1(10) lo(10) hi(10)\n");
  for (const auto& p : seq) {
    const auto put = [&](double v) { std::fprintf(f, "%.17g ", v); };
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 10; ++j) put(p.level<0>().a(i, j));
    for (int i = 0; i < 6; ++i) put(p.level<0>().b(i));
    for (int i = 0; i < 10; ++i)
      for (int j = 0; j < 10; ++j) put(p.level<1>().a(i, j));
    for (int i = 0; i < 10; ++i) put(p.level<1>().b(i));
    for (int i = 0; i < 10; ++i) put(p.lo(i));
    for (int i = 0; i < 10; ++i) put(p.hi(i));
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

/// Synthetic smooth whole-body trajectory in closed loop: the EE reference moves on a slow Lissajous curve while the
/// base target drifts forward and turns (like the demo's walk-and-turn), CLIK v1 = v_d + Kp (x_d - x) (position rows;
/// orientation rows hold the angular velocity at 0), level 1 = base tracking + arm posture towards the ready pose, as
/// in eq. (7) divided by dt^2; the box is rebuilt each tick around the previous answer.
std::vector<WholeBodyHqpProblem> synthetic_sequence(int ticks, std::uint64_t seed) {
  Generator gen(seed);
  const std::array<double, 7> ready{0, -M_PI / 4, 0, -3 * M_PI / 4, 0, M_PI / 2, M_PI / 4};
  Vec10 q = Vec10::Zero();
  for (int i = 0; i < 7; ++i) q(3 + i) = ready[static_cast<std::size_t>(i)];
  Vec10 qd = Vec10::Zero();
  Eigen::Vector3d p0;
  whole_body_jacobian(q, &p0);
  WholeBodyHqp solver;
  WholeBodyHqpResult r;
  std::vector<WholeBodyHqpProblem> seq;
  seq.reserve(static_cast<std::size_t>(ticks));
  const double ph = gen.uni(0, 1);
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    WholeBodyHqpProblem p;
    Eigen::Vector3d pe;
    p.level<0>().a = whole_body_jacobian(q, &pe);
    const Eigen::Vector3d xd = p0 + Eigen::Vector3d(0.4 * t + 0.15 * std::sin(0.9 * t + ph), 0.2 * std::sin(0.5 * t),
                                                    0.1 * std::sin(1.3 * t));
    const Eigen::Vector3d vd(0.4 + 0.135 * std::cos(0.9 * t + ph), 0.1 * std::cos(0.5 * t), 0.13 * std::cos(1.3 * t));
    p.level<0>().b.setZero();
    p.level<0>().b.head<3>() = vd + 4.0 * (xd - pe);
    // base target: pelvis-like path, 0.3875 m behind the EE reference, heading slowly turning
    const double yaw_d = 0.4 * std::sin(0.2 * t);
    Vec10 qdes = q;
    qdes(0) = xd(0) - 0.3875 * std::cos(yaw_d) - 0.3;
    qdes(1) = xd(1) - 0.3875 * std::sin(yaw_d);
    qdes(2) = yaw_d;
    for (int i = 0; i < 7; ++i) qdes(3 + i) = ready[static_cast<std::size_t>(i)];
    p.level<1>().a.setIdentity();
    p.level<1>().b = (qdes - q) / kDt;
    merged_box(q, qd, p.lo, p.hi);
    seq.push_back(p);
    if (solver.solve(p, r) != wbl::Status::kOk) break;
    qd = r.x;
    q += qd * kDt;
  }
  return seq;
}

/// --json: the comparison `wbl bench` reports (one pass over one cold mixed set, both solvers, cold starts).
int compare_json(int problems, std::uint64_t seed) {
#if defined(WBL_HQP_BENCH_ALGLIB)
  Generator gen(seed);
  std::vector<WholeBodyHqpProblem> set;
  set.reserve(static_cast<std::size_t>(problems));
  for (int i = 0; i < problems; ++i) set.push_back(gen.next(i % 3 == 0 ? Family::kSaturated : Family::kReachable).p);
  WholeBodyHqp ours;
  Settings st;
  st.warm_start = false;  // independent random problems: cold starts for both solvers
  if (ours.configure(st) != wbl::Status::kOk) return 1;
  WholeBodyHqpResult r;
  AlglibHqp<wbl::kDof, wbl::kHqpLevel1Rows, wbl::kHqpLevel2Rows> alg;
  AlglibHqp<wbl::kDof, wbl::kHqpLevel1Rows, wbl::kHqpLevel2Rows>::Out ao;
  for (std::size_t i = 0; i < std::min<std::size_t>(set.size(), 50); ++i) {  // ALGLIB allocates on its first solves
    (void)ours.solve(set[i], r);
    alg.solve(set[i], ao);
  }
  std::vector<double> t_ours, t_alg;
  t_ours.reserve(set.size());
  t_alg.reserve(set.size());
  int max_iter = 0;
  for (const auto& p : set) {
    const auto t0 = Clock::now();
    if (ours.solve(p, r) != wbl::Status::kOk) return 1;
    const double us_ours = us_since(t0);
    const auto t1 = Clock::now();
    alg.solve(p, ao);
    t_alg.push_back(us_since(t1));
    t_ours.push_back(us_ours);
    max_iter = std::max(max_iter, r.iterations);
  }
  const Stats so = stats(t_ours), sa = stats(t_alg);
  std::printf("{\"problems\":%d,\"seed\":%llu,\"ours_median_us\":%.3f,\"ours_p99_us\":%.3f,\"ours_max_us\":%.3f,"
              "\"alglib_median_us\":%.3f,\"alglib_p99_us\":%.3f,\"alglib_max_us\":%.3f,\"speedup_median\":%.2f,"
              "\"ours_max_iterations\":%d}\n",
              problems, static_cast<unsigned long long>(seed), so.median, so.p99, so.max, sa.median, sa.p99, sa.max,
              so.median > 0 ? sa.median / so.median : 0.0, max_iter);
  return 0;
#else
  (void)problems;
  (void)seed;
  std::fprintf(stderr, "wbl_bench_hqp: built without ALGLIB (libalglib-dev): no comparison\n");
  return 3;
#endif
}

}  // namespace

static int run(int argc, char** argv) {
  int cold_n = 20000, ticks = 20000, repeats = 3;
  std::uint64_t seed = 0xBE7C4ULL;
  bool with_alglib = true;
  std::string seq_in, seq_out, scenario, warm_name = "warm-traj";
  bool synthetic = false, json = false, with_rows = true;
  int json_problems = 2000;
#if defined(WBL_HQP_BENCH_SCENARIO)
  scenario = WBL_DEFAULT_SCENARIO;
#endif
  for (int i = 1; i < argc; ++i) {
    const auto arg = [&](const char* n) { return std::strcmp(argv[i], n) == 0 && i + 1 < argc; };
    if (arg("--cold")) cold_n = std::atoi(argv[++i]);
    else if (arg("--ticks")) ticks = std::atoi(argv[++i]);
    else if (arg("--repeats")) repeats = std::atoi(argv[++i]);
    else if (arg("--seed")) seed = std::strtoull(argv[++i], nullptr, 0);
    else if (arg("--sequence")) seq_in = argv[++i];
    else if (arg("--dump")) seq_out = argv[++i];
    else if (arg("--scenario")) scenario = argv[++i];
    else if (arg("--problems")) json_problems = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--json") == 0) json = true;
    else if (std::strcmp(argv[i], "--synthetic") == 0) synthetic = true;
    else if (std::strcmp(argv[i], "--no-alglib") == 0) with_alglib = false;
    else if (std::strcmp(argv[i], "--no-rows") == 0) with_rows = false;
    else {
      std::fprintf(stderr, "unknown argument %s\n", argv[i]);
      return 2;
    }
  }
  if (json) return compare_json(std::max(1, json_problems), seed);
  std::printf("wbl_bench_hqp: cold %d problems/family, warm %d ticks, %d repeats, seed %llu\n", cold_n, ticks, repeats,
              static_cast<unsigned long long>(seed));

  std::vector<std::pair<std::string, std::vector<WholeBodyHqpProblem>>> sets;
  for (Family f : {Family::kReachable, Family::kSaturated}) {
    Generator gen(seed + static_cast<std::uint64_t>(f));
    std::vector<WholeBodyHqpProblem> v;
    v.reserve(static_cast<std::size_t>(cold_n));
    for (int k = 0; k < cold_n; ++k) v.push_back(gen.next(f).p);
    sets.emplace_back(std::string("cold-") + to_string(f), std::move(v));
  }
  const std::size_t box_sets = sets.size();
  if (with_rows) {
    for (RowFamily rf : {RowFamily::kDamperScene, RowFamily::kFeasibleActive, RowFamily::kInfeasible}) {
      Generator gen(seed + 100u + static_cast<std::uint64_t>(rf));
      std::vector<WholeBodyHqpProblem> v;
      v.reserve(static_cast<std::size_t>(cold_n));
      for (int k = 0; k < cold_n; ++k) {
        Sample smp = gen.next(k % 3 == 0 ? Family::kSaturated : Family::kReachable);
        add_rows(gen, smp.p, rf);
        v.push_back(smp.p);
      }
      const char* name = rf == RowFamily::kDamperScene ? "rows-scene"
                         : rf == RowFamily::kFeasibleActive ? "rows-active"
                                                             : "rows-infeas";
      sets.emplace_back(name, std::move(v));
    }
  }
  std::vector<WholeBodyHqpProblem> seq;
  if (!seq_in.empty()) {
    if (!read_sequence(seq_in, seq)) {
      std::fprintf(stderr, "cannot read sequence %s\n", seq_in.c_str());
      return 1;
    }
    std::printf("warm set: %zu problems from %s\n", seq.size(), seq_in.c_str());
    warm_name = "warm-file";
  } else if (!synthetic && !scenario.empty()) {
#if defined(WBL_HQP_BENCH_SCENARIO)
    std::string err;
    if (!scenario_sequence(scenario, seq, err)) {
      std::fprintf(stderr, "cannot run scenario %s: %s\n", scenario.c_str(), err.c_str());
      return 1;
    }
    std::printf("warm set: the controller's HQP problems along %s, %zu ticks\n", scenario.c_str(), seq.size());
    warm_name = "warm-scn";
#else
    std::fprintf(stderr, "--scenario needs the simulator build (WBL_BUILD_SIM=ON)\n");
    return 2;
#endif
  } else {
    seq = synthetic_sequence(ticks, seed);
    std::printf("warm set: synthetic closed-loop trajectory, %zu ticks\n", seq.size());
  }
  if (!seq_out.empty()) write_sequence(seq_out, seq);

  std::printf("\n| set        | solver           | stat     | median   | p99      | p99.9    | max       | mean     |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::vector<std::string> notes;
  double yardstick_median = 0.0;
  const auto run = [&](const std::string& name, const std::vector<WholeBodyHqpProblem>& set, bool warm,
                       bool alglib_applies) {
    WholeBodyHqp ours;
    Settings st;
    st.warm_start = warm;
    if (ours.configure(st) != wbl::Status::kOk) std::abort();
    WholeBodyHqpResult r;
    long with_active_rows = 0;
    long rows_present = 0;
    for (const auto& p : set) rows_present += p.row_count > 0 ? 1 : 0;
    Timing to = time_set(
        set, repeats,
        [&](const WholeBodyHqpProblem& p, Timing& t, bool first) {
          if (ours.solve(p, r) != wbl::Status::kOk) std::abort();
          if (first) {
            t.iterations += r.iterations;
            t.not_optimal += r.outcome == Outcome::kOptimal ? 0 : 1;
            with_active_rows += r.active_rows > 0 ? 1 : 0;
          }
        },
        true, [&] { ours.reset_warm_start(); });
    const char* lbl = warm ? "ours (warm)" : "ours (cold)";
    row(name.c_str(), lbl, "min-of-R", stats(to.min_us));
    row(name.c_str(), lbl, "raw", stats(to.raw_us));
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s %s: mean iterations %.2f, not optimal %d, with rows %ld, with active rows %ld",
                  name.c_str(), lbl, static_cast<double>(to.iterations) / static_cast<double>(set.size()),
                  to.not_optimal, rows_present, with_active_rows);
    notes.emplace_back(buf);
    const double med = stats(to.min_us).median;
    if (!warm && yardstick_median > 0.0) {
      std::snprintf(buf, sizeof buf, "%s %s: cold median / nullspace_qr median = %.2f", name.c_str(), lbl,
                    med / yardstick_median);
      notes.emplace_back(buf);
    }
#if defined(WBL_HQP_BENCH_ALGLIB)
    if (with_alglib && alglib_applies) {
      AlglibHqp<10, 6, 10> alg;
      AlglibHqp<10, 6, 10>::Out ao;
      Timing ta = time_set(
          set, repeats, [&](const WholeBodyHqpProblem& p, Timing&, bool) { alg.solve(p, ao); }, false, [] {});
      row(name.c_str(), "ALGLIB BLEIC", "min-of-R", stats(ta.min_us));
      row(name.c_str(), "ALGLIB BLEIC", "raw", stats(ta.raw_us));
    }
#else
    (void)with_alglib;
    (void)alglib_applies;
#endif
  };
  {
    // The yardstick (no bounds, see nullspace_qr) on the reachable cold set.
    const auto& set = sets.front().second;
    Timing tn = time_set(
        set, repeats,
        [](const WholeBodyHqpProblem& p, Timing&, bool) {
          const Eigen::Matrix<double, 10, 1> x = nullspace_qr(p);
          benchmark::DoNotOptimize(x);
        },
        false, [] {});
    yardstick_median = stats(tn.min_us).median;
    row(sets.front().first.c_str(), "nullspace_qr", "min-of-R", stats(tn.min_us));
    notes.emplace_back("nullspace_qr: both levels, no bounds (the machine yardstick: unavoidable linear algebra)");
  }
  for (std::size_t k = 0; k < sets.size(); ++k) run(sets[k].first, sets[k].second, false, k < box_sets);
  run(warm_name, seq, true, true);
  run(warm_name, seq, false, true);  // the same sequence solved cold, for the warm-start gain
  std::printf("\n");
  for (const auto& n : notes) std::printf("%s\n", n.c_str());
  return 0;
}

/// An exception that reaches here (a bug, or the C++ library refusing something the checks missed) is reported
/// and ends the program with exit status 3, never an abort.
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", "wbl_bench_hqp", e.what());
  } catch (...) {
    std::fprintf(stderr, "%s: internal error (unknown exception)\n", "wbl_bench_hqp");
  }
  return 3;
}
