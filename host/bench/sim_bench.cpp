// Simulation speed: a whole scenario at 1 kHz (physics + Algorithm 1 + controller/HQP), logging on and off, and
// the plant alone. Target: the 31 s reactive pick-and-place in <= 0.5 s wall (>= 60x real time).
// Run: build/<preset>/host/bench/wbl_bench_sim [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <memory>
#include <string>

#include "wbl/sim/run/runner.hpp"
#include "wbl/sim/scenario.hpp"
#include "wbl/sim/simulator.hpp"

#ifndef WBL_SOURCE_DIR
#define WBL_SOURCE_DIR "."
#endif

namespace {

using namespace wbl;

const std::string& model_path() {
  static const std::string path = sim::run::default_model_path();
  return path;
}

const model::ModelImage* model() {
  static std::unique_ptr<model::ModelImage> m = [] {
    auto p = std::make_unique<model::ModelImage>();
    std::string err;
    if (!sim::run::load_model_file(model_path(), *p, &err)) {
      std::fprintf(stderr, "sim_bench: %s\n", err.c_str());
      return std::unique_ptr<model::ModelImage>();
    }
    return p;
  }();
  return m.get();
}

void scenario_run(benchmark::State& state, const char* name) {
  const bool logging = state.range(0) != 0;
  const auto sr = sim::load_scenario(std::string(WBL_SOURCE_DIR) + "/host/data/scenarios/" + name + ".scn");
  if (!sr.ok || model() == nullptr) {
    state.SkipWithError(sr.ok ? "no model" : sr.error.c_str());
    return;
  }
  auto runner = std::make_unique<sim::run::Runner>();
  sim::run::RunOptions opt;
  opt.keep_log = logging;
  std::string err;
  double sim_seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming();  // setup = model/KMP init (O(n^3), once per run), not the simulation
    if (!runner->setup(sr.scenario, *model(), model_path(), opt, &err)) {
      state.SkipWithError(err.c_str());
      return;
    }
    state.ResumeTiming();
    while (!runner->done()) runner->tick();
    sim_seconds += sr.scenario.duration;
    benchmark::DoNotOptimize(runner->hash().value());
  }
  state.counters["sim_s_per_iter"] = sr.scenario.duration;
  state.counters["ticks"] = double(runner->tick_count());
  state.counters["x_realtime"] = benchmark::Counter(sim_seconds, benchmark::Counter::kIsRate);
  // Per-tick cost = Time (or CPU) / ticks; x_realtime = simulated seconds per second of wall time.
}

void BM_ReactivePickAndPlace(benchmark::State& s) { scenario_run(s, "reactive_pick_and_place"); }
void BM_ReactiveReaching(benchmark::State& s) { scenario_run(s, "reactive_reaching"); }
BENCHMARK(BM_ReactivePickAndPlace)->ArgName("logging")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ReactiveReaching)->ArgName("logging")->Arg(0)->Unit(benchmark::kMillisecond)->Iterations(2);

/// Scenario setup alone (model -> KMP init, controller configure), for reference.
void BM_ScenarioSetup(benchmark::State& state) {
  const auto sr = sim::load_scenario(std::string(WBL_SOURCE_DIR) + "/host/data/scenarios/reactive_pick_and_place.scn");
  if (!sr.ok || model() == nullptr) {
    state.SkipWithError("no scenario/model");
    return;
  }
  auto runner = std::make_unique<sim::run::Runner>();
  std::string err;
  for (auto _ : state) {
    benchmark::DoNotOptimize(runner->setup(sr.scenario, *model(), model_path(), sim::run::RunOptions{}, &err));
  }
}
BENCHMARK(BM_ScenarioSetup)->Unit(benchmark::kMillisecond)->Iterations(3);

/// Plant only: Box2D step + command shaping + kinematic arm + FK/Jacobian, per 1 ms step.
void BM_PlantStep(benchmark::State& state) {
  sim::Simulator s;
  if (!ok(s.configure(sim::SimConfig::defaults()))) {
    state.SkipWithError("configure");
    return;
  }
  hal::BaseCommand c{};
  c.vx = 0.5;
  c.wz = 0.2;
  for (auto _ : state) {
    c.timestamp = s.clock().now_us();
    (void)s.base_io().write(c);
    s.step();
    if (s.base_pose()[0] > 2.5) (void)s.reset();  // stay clear of the table
  }
}
BENCHMARK(BM_PlantStep);

}  // namespace

BENCHMARK_MAIN();
