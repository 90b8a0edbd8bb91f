// Every shipped scenario through the gateway protocol on the in-memory bus (no kernel needed): the runner with the
// GatewayClient (lock-step) drives the gateway emulator. With the plausibility checks on at both ends, a genuine
// closed loop (reaching, grasps, base stops, 30 s runs) raises no fault and refuses nothing.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "wbl/gateway/emulator.hpp"
#include "wbl/gateway/link_text.hpp"
#include "wbl/hal/socketcan/gateway_client.hpp"
#include "wbl/hal/socketcan/memory_bus.hpp"
#include "wbl/sim/run/model_data.hpp"
#include "wbl/sim/run/runner.hpp"

namespace p = wbl::protocol;
namespace sc = wbl::hal::socketcan;
using wbl::Status;

class MemoryBusScenario : public ::testing::TestWithParam<const char*> {};

TEST_P(MemoryBusScenario, GenuineClosedLoopRaisesNoPlausibilityFaultAtEitherEnd) {
  const auto sr = wbl::sim::load_scenario(std::string(WBL_SOURCE_DIR "/host/data/scenarios/") + GetParam() + ".scn");
  ASSERT_TRUE(sr.ok) << sr.error;
  const wbl::sim::Scenario& scn = sr.scenario;
  auto model = std::make_unique<wbl::sim::run::ModelData>();
  std::string err;
  ASSERT_TRUE(wbl::sim::run::load_model(!scn.model.empty() ? scn.model : wbl::sim::run::default_model_path(), *model,
                                        &err))
      << err;
  auto bus = std::make_unique<sc::MemoryBus>();
  auto emu = std::make_unique<wbl::gateway::Emulator>(bus->endpoint(1));
  auto ecfg = std::make_unique<wbl::gateway::EmulatorConfig>();
  ecfg->apply_scenario(scn);
  ecfg->lockstep = true;
  ASSERT_EQ(emu->configure(*ecfg), Status::kOk);
  auto run = std::make_unique<wbl::sim::run::Runner>();
  auto client = std::make_unique<sc::GatewayClient>(bus->endpoint(0), run->sim().clock());
  sc::GatewayClientConfig cc{};
  cc.lockstep = true;
  cc.monitor.startup_grace_us = 1'000'000;
  ASSERT_EQ(client->configure(cc), Status::kOk);
  ASSERT_EQ(client->start(), Status::kOk);
  (void)emu->lockstep_cycle(0);  // takes the CLEAR
  emu->send_state_now();
  wbl::sim::run::RunOptions opts{};
  opts.base_io = &client->base();
  opts.arm_io = &client->arm();
  ASSERT_TRUE(run->setup(scn, *model, opts, &err)) << err;
  std::size_t ticks = 0;
  while (!run->done()) {
    run->tick();
    ASSERT_TRUE(emu->lockstep_cycle(0)) << "the gateway got no ARM_CMD at tick " << ticks;
    ++ticks;
  }
  const wbl::gateway::EmulatorSummary plant = emu->summary();
  const auto& ls = client->monitor().stats();
  std::printf("%zu ticks; controller: %u ARM_STATE, %u BASE_ODOM, implausible %u, conflicting %u, repeated %u, "
              "faults %s; gateway: %u ARM_CMD, %u BASE_CMD, implausible %u, conflicting %u, latch %s; grasped %d\n",
              ticks, ls.arm_frames, ls.base_frames, ls.implausible, ls.conflicting, ls.repeated,
              wbl::gateway::describe_link_faults(client->faults()).c_str(), plant.gateway.arm_cmds,
              plant.gateway.base_cmds, plant.gateway.implausible, plant.gateway.conflicting,
              wbl::gateway::describe_latch_reasons(plant.latch_reason).c_str(), plant.object.grasped ? 1 : 0);
  EXPECT_EQ(client->faults(), 0u);
  EXPECT_EQ(ls.implausible, 0u);
  EXPECT_EQ(ls.conflicting, 0u);
  EXPECT_EQ(plant.gateway.implausible, 0u);
  EXPECT_EQ(plant.gateway.conflicting, 0u);
  EXPECT_EQ(plant.mode, p::GatewayMode::kActive);
  EXPECT_EQ(plant.steps, ticks);
}

INSTANTIATE_TEST_SUITE_P(Shipped, MemoryBusScenario,
                         ::testing::Values("ablation_with", "ablation_without", "reactive_pick_and_place",
                                           "reactive_reaching"));
