// KMP benchmarks: init, via-point insertion + re-solve (typical and worst case), mean query,
// covariance query and ReactiveReference::set_goal, for N = 50, 100, 200 reference points, O = 9 (T-KMP layout).
// Run: build/<dir>/host/bench/wbl_bench_kmp --benchmark_counters_tabular=true
// Synthetic reference: 26 s demo (the project's timeline), smooth sinusoids, GMR-like covariance ~1e-4 m^2,
// length scale 1 s (kernel window ~18 s: most reference points couple to every via, close to the worst case).
#include <benchmark/benchmark.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "wbl/kmp/kmp.hpp"
#include "wbl/kmp/reactive_reference.hpp"

namespace {

using wbl::Status;
using namespace wbl::kmp;

constexpr double kT = 26.0;      // [s]

/// Thread CPU time [us]: the worst-case counters must not include preemption by other processes on a shared VM.
double cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) * 1e-3;
}
constexpr double kLength = 1.0;  // [s]

template <class K>
void fill_reference(typename K::Reference& ref, int n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  ref.count = n;
  for (int i = 0; i < n; ++i) {
    auto& p = ref.points[static_cast<std::size_t>(i)];
    const double t = kT * i / (n - 1);
    p.s(0) = t;
    p.mu << 0.15 * t, 0.3 * std::sin(0.2 * t), 0.9 + 0.1 * std::sin(t), 0.15, 0.06 * std::cos(0.2 * t),
        0.1 * std::cos(t), 0.14 * t, 0.4 * std::sin(0.1 * t), 0.04 * t;
    Eigen::Matrix<double, 9, 9> a;
    for (int r = 0; r < 9; ++r)
      for (int c = 0; c < 9; ++c) a(r, c) = g(rng);
    p.sigma = 1e-4 * (a * a.transpose() / 9.0 + Eigen::Matrix<double, 9, 9>::Identity());
    p.sigma.template block<3, 3>(3, 3) *= 10.0;
    p.sigma = 0.5 * (p.sigma + p.sigma.transpose()).eval();
  }
}

template <int N>
struct Fixture {
  using K = Kmp<1, 9, N, wbl::kTkmpViaCapacity, 3>;
  std::unique_ptr<typename K::Reference> ref = std::make_unique<typename K::Reference>();
  std::unique_ptr<K> kmp = std::make_unique<K>();
  KmpConfig cfg;
  Fixture() {
    fill_reference<K>(*ref, N);
    cfg.hyper.length_scale = kLength;
    if (kmp->init(cfg, *ref) != Status::kOk) std::abort();
  }
  typename K::Via via(double t, bool full) const {
    typename K::Via v;
    v.s(0) = t;
    v.mu = ref->points[static_cast<std::size_t>(N / 2)].mu;
    v.mu(0) += 0.2;
    v.sigma = Eigen::Matrix<double, 9, 9>::Identity() * 1e-10;
    v.observed = full ? kAllObserved : 0b111000111u;
    return v;
  }
};

template <int N>
void BM_Init(benchmark::State& st) {
  Fixture<N> f;
  for (auto _ : st) {
    const Status s = f.kmp->init(f.cfg, *f.ref);
    benchmark::DoNotOptimize(s);
  }
}

/// One insertion + re-solve of a 6-row (position + base, velocity don't care) via-point into an empty buffer.
template <int N>
void BM_InsertTypical(benchmark::State& st) {
  Fixture<N> f;
  const auto v = f.via(kT * 0.5 + 0.013, false);
  for (auto _ : st) {
    st.PauseTiming();
    f.kmp->clear_vias();
    st.ResumeTiming();
    const Status s = f.kmp->insert_via(v);
    benchmark::DoNotOptimize(s);
  }
}

/// Worst case: a 9-row via-point mid-span added to a buffer holding ViaCapacity-1 full via-points (largest S, most
/// cross blocks). Reports the max thread-CPU time over iterations as a counter too.
template <int N>
void BM_InsertWorst(benchmark::State& st) {
  Fixture<N> f;
  for (int i = 0; i < wbl::kTkmpViaCapacity - 1; ++i)
    if (f.kmp->insert_via(f.via(0.5 + 3.5 * i, true)) != Status::kOk) std::abort();
  const auto v = f.via(kT * 0.5 + 0.013, true);
  double worst = 0.0;
  for (auto _ : st) {
    ViaId id = kNoVia;
    const double t0 = cpu_us();
    const Status s = f.kmp->insert_via(v, &id);
    worst = std::max(worst, cpu_us() - t0);
    benchmark::DoNotOptimize(s);
    st.PauseTiming();
    if (f.kmp->remove_via(id) != Status::kOk) std::abort();
    st.ResumeTiming();
  }
  st.counters["worst_cpu_us"] = worst;
}

/// Mean at one time (the per-tick query), with one via-point active.
template <int N>
void BM_QueryMean(benchmark::State& st) {
  Fixture<N> f;
  if (f.kmp->insert_via(f.via(kT * 0.5, false)) != Status::kOk) std::abort();
  typename Fixture<N>::K::Input s;
  typename Fixture<N>::K::Output m;
  double t = 0.0;
  for (auto _ : st) {
    s(0) = t;
    const Status r = f.kmp->predict_mean(s, m);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(m.data());
    t += 0.001;
    if (t > kT) t = 0.0;
  }
}

template <int N>
void BM_QueryCovariance(benchmark::State& st) {
  Fixture<N> f;
  if (f.kmp->insert_via(f.via(kT * 0.5, false)) != Status::kOk) std::abort();
  typename Fixture<N>::K::Input s;
  typename Fixture<N>::K::Output m;
  typename Fixture<N>::K::OutputCov c;
  double t = 0.0;
  for (auto _ : st) {
    s(0) = t;
    const Status r = f.kmp->predict(s, m, c);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(c.data());
    t += 0.37;
    if (t > kT) t = 0.0;
  }
}

BENCHMARK_TEMPLATE(BM_Init, 50)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_TEMPLATE(BM_Init, 100)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_TEMPLATE(BM_Init, 200)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK_TEMPLATE(BM_InsertTypical, 50)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_InsertTypical, 100)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_InsertTypical, 200)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_InsertWorst, 50)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_InsertWorst, 100)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_InsertWorst, 200)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_QueryMean, 50)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(BM_QueryMean, 100)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(BM_QueryMean, 200)->Unit(benchmark::kNanosecond);
BENCHMARK_TEMPLATE(BM_QueryCovariance, 50)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_QueryCovariance, 100)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(BM_QueryCovariance, 200)->Unit(benchmark::kMicrosecond);

// ---- ReactiveReference::set_goal with the project's T-KMP (capacity 128) at N = 100 ---------------------------

struct Reactive {
  std::unique_ptr<Tkmp> t = std::make_unique<Tkmp>();
  std::unique_ptr<Mkmp> m = std::make_unique<Mkmp>();
  std::unique_ptr<TkmpReference> tr = std::make_unique<TkmpReference>();
  std::unique_ptr<MkmpReference> mr = std::make_unique<MkmpReference>();
  ReactiveReference rr;
  Reactive() {
    fill_reference<Tkmp>(*tr, 100);
    KmpConfig c;
    c.hyper.length_scale = kLength;
    if (t->init(c, *tr) != Status::kOk) std::abort();
    mr->count = 100;
    for (int i = 0; i < 100; ++i) {
      auto& p = mr->points[static_cast<std::size_t>(i)];
      const auto& q = tr->points[static_cast<std::size_t>(i)];
      p.s = q.mu.head<3>() + Eigen::Vector3d(0.0, 0.0, 0.001 * i);
      p.mu = q.mu.tail<3>();
      p.sigma = 1e-4 * Eigen::Matrix3d::Identity();
    }
    KmpConfig cm;
    cm.hyper.length_scale = 0.3;
    if (m->init(cm, *mr) != Status::kOk) std::abort();
    if (rr.init(ReactiveReference::Config{}, *t, *m) != Status::kOk) std::abort();
    if (rr.start(0.0, tr->points[0].mu.head<3>(), tr->points[0].mu.tail<3>()) != Status::kOk) std::abort();
  }
};

void BM_ReactiveSetGoal(benchmark::State& st) {
  Reactive r;
  Goal g;
  g.t_via = 20.0;
  g.velocity = GoalVelocity::kGiven;
  g.ee_velocity = Eigen::Vector3d(0.056, 0.164, 0.072);
  double t_now = 1.0, worst = 0.0;
  int k = 0;
  for (auto _ : st) {
    g.ee_position = Eigen::Vector3d(3.687 + 0.01 * (k % 7), 0.423, 0.93);  // object moving: replaces the via
    const double t0 = cpu_us();
    const Status s = r.rr.set_goal(t_now, g);
    worst = std::max(worst, cpu_us() - t0);
    benchmark::DoNotOptimize(s);
    t_now += 0.05;
    if (t_now > 15.0) t_now = 1.0;
    ++k;
  }
  st.counters["worst_cpu_us"] = worst;
}

void BM_ReactiveSample(benchmark::State& st) {
  Reactive r;
  Goal g;
  g.t_via = 20.0;
  g.ee_position = Eigen::Vector3d(3.687, 0.423, 0.93);
  if (r.rr.set_goal(1.0, g) != Status::kOk) std::abort();
  wbl::ReferenceSample out;
  double t = 0.0;
  for (auto _ : st) {
    const Status s = r.rr.sample(t, out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out.ee_position.data());
    t += 0.001;
    if (t > kT) t = 0.0;
  }
}

BENCHMARK(BM_ReactiveSetGoal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ReactiveSample)->Unit(benchmark::kNanosecond);

}  // namespace

BENCHMARK_MAIN();
