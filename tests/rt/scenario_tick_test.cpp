// Every shipped scenario, whole run, through the simulator's runner: zero heap allocations in every tick after
// setup, and the HQP iteration count bounded by the configured maximum (the max is printed for the report).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "wbl/sim/run/runner.hpp"
#include "wbl/sim/scenario.hpp"

namespace {

std::vector<std::string> shipped() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(WBL_SCENARIO_DIR)) {
    if (e.path().extension() == ".scn") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedScenarios, EveryTickIsAllocationFreeAndWithinTheHqpIterationBound) {
  const auto files = shipped();
  ASSERT_FALSE(files.empty());
  for (const auto& f : files) {
    const wbl::sim::ScenarioResult sr = wbl::sim::load_scenario(f);
    ASSERT_TRUE(sr.ok) << sr.error;
    auto model = std::make_unique<wbl::model::ModelImage>();
    std::string err;
    const std::string mp = sr.scenario.model.empty() ? wbl::sim::run::default_model_path() : sr.scenario.model;
    ASSERT_TRUE(wbl::sim::run::load_model_file(mp, *model, &err)) << err;
    auto runner = std::make_unique<wbl::sim::run::Runner>();
    wbl::sim::run::RunOptions opt;
    opt.keep_log = false;
    ASSERT_TRUE(runner->setup(sr.scenario, *model, mp, opt, &err)) << err;
    std::uint64_t heap = 0, heap_update_ticks = 0, eigen = 0, updates = 0;
    std::size_t first_bad = 0;
    while (!runner->done()) {
      const std::size_t k = runner->tick_index();
      wbl::test::AllocGuard g;
      runner->tick();
      g.disarm();
      const bool update = runner->last_row()[wbl::sim::run::k_goal_update] != 0.0;
      updates += update ? 1 : 0;
      if (g.heap_calls() != 0 && heap == 0 && heap_update_ticks == 0) first_bad = k;
      (update ? heap_update_ticks : heap) += g.heap_calls();
      eigen += g.eigen_violations();
    }
    const int bound = wbl::control::ControllerConfig{}.hqp.max_iterations;
    std::printf("%s: %zu ticks, %llu updates, max HQP iterations %d (bound %d), mean %.2f; heap calls: %llu in "
                "normal ticks, %llu in update ticks\n",
                sr.scenario.name.c_str(), runner->tick_count(), static_cast<unsigned long long>(updates),
                runner->counters().max_hqp_iterations, bound,
                double(runner->counters().hqp_iteration_sum) / double(std::max<std::uint64_t>(1, runner->counters().ticks)),
                static_cast<unsigned long long>(heap), static_cast<unsigned long long>(heap_update_ticks));
    EXPECT_EQ(heap, 0u) << sr.scenario.name << ": first allocating tick " << first_bad;
    EXPECT_EQ(heap_update_ticks, 0u) << sr.scenario.name << ": allocation in an update tick (first " << first_bad
                                     << ")";
    EXPECT_EQ(eigen, 0u) << sr.scenario.name;
    EXPECT_LE(runner->counters().max_hqp_iterations, bound) << sr.scenario.name;
    EXPECT_EQ(runner->counters().eigen_assert_ticks, 0u) << sr.scenario.name;
  }
}

}  // namespace
