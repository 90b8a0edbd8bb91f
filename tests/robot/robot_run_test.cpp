// The robot runner (the skill on the loop runner, over the gateway protocol) against the gateway emulator (the
// simulator behind the protocol) in lock-step, in one process over an in-memory CAN bus: it reaches the same
// targets and grasps at the same time as the simulator's in-process runner (the UML tier repeats this over a real
// kernel vcan: tests/can/vcan_pick_place_test.cpp).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "wbl/gateway/emulator.hpp"
#include "emulated_gateway.hpp"
#include "wbl/gateway/link_text.hpp"
#include "wbl/hal/socketcan/memory_bus.hpp"
#include "wbl/protocol/link_monitor.hpp"
#include "wbl/robot/robot_run.hpp"
#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/runner.hpp"

namespace {

using namespace wbl;
namespace sc = hal::socketcan;
using wbl::test::EmulatedGateway;

sim::Scenario scenario(const char* name) {
  const auto r = sim::load_scenario(std::string(WBL_SOURCE_DIR) + "/host/data/scenarios/" + name + ".scn");
  EXPECT_TRUE(r.ok) << r.error;
  return r.scenario;
}

TEST(RobotRun, LockStepOverTheGatewayProtocolReachesTheSameTargetsAndGraspsAtTheSameTimeAsTheSimulatorRun) {
  const sim::Scenario sc = scenario("reactive_pick_and_place");
  auto model = std::make_unique<model::ModelImage>();
  const std::string model_path = sim::run::default_model_path();
  std::string err;
  ASSERT_TRUE(sim::run::load_model_file(model_path, *model, &err)) << err;

  auto ref = std::make_unique<sim::run::Runner>();
  ASSERT_TRUE(ref->setup(sc, *model, model_path, sim::run::RunOptions{}, &err)) << err;
  ref->run();
  const sim::run::Summary s_ref = sim::run::summarize(*ref);

  auto bus = std::make_unique<sc::MemoryBus>();
  auto emu = std::make_unique<gateway::Emulator>(bus->endpoint(0));
  auto ecfg = std::make_unique<gateway::EmulatorConfig>();
  ecfg->apply_scenario(sc);
  ecfg->lockstep = true;
  ASSERT_EQ(emu->configure(*ecfg), Status::kOk);
  EmulatedGateway link(bus->endpoint(1), *emu);
  auto run = std::make_unique<robot::RobotRun>();
  robot::RobotRunOptions opt;
  opt.iface = "memory";
  opt.lockstep = true;
  opt.transport = &link;
  ASSERT_TRUE(run->setup(sc, *model, model_path, opt, &err)) << err;
  const rt::RunExit exit = run->run();
  EXPECT_EQ(exit, rt::RunExit::kMaxTicks);
  while (emu->lockstep_cycle(0)) {
  }  // the emulator takes the last commands and the end-of-run STOP
  (void)emu->lockstep_cycle(0);
  const sim::run::RunRecord rec = run->record();
  const sim::run::Summary s_run = sim::run::summarize(rec);
  const gateway::EmulatorSummary plant = emu->summary();
  std::printf("%s\n", run->link_summary().c_str());
  std::printf("in-process: grasp at %.3f s, placed %d, object (%.4f, %.4f, %.4f)\n", s_ref.t_grasp, s_ref.placed,
              s_ref.object_final[0], s_ref.object_final[1], s_ref.object_final[2]);
  std::printf("over CAN  : grasp at %.3f s, placed %d, object (%.4f, %.4f, %.4f) [emulator's plant]\n",
              plant.object.grasp_time, plant.object.placed, plant.object.position[0], plant.object.position[1],
              plant.object.position[2]);

  EXPECT_EQ(run->link_faults(), protocol::link_fault::kOperator) << "only the end-of-run stop";
  EXPECT_EQ(run->tick_stats().hal_read_errors, 0);
  // Lock-step: every command stepped the plant exactly once (the last one with the end-of-run STOP behind it).
  EXPECT_EQ(plant.steps, static_cast<std::uint64_t>(run->tick_stats().ticks));
  EXPECT_EQ(plant.gateway.arm_cmds, static_cast<std::uint32_t>(run->tick_stats().ticks));
  EXPECT_EQ(run->client().stats().lockstep_timeouts, 0u);
  EXPECT_EQ(plant.mode, protocol::GatewayMode::kLatched) << "the run ends with the operator stop";
  // The same targets: each move's verdict and closest approach. The controller sees the state through the wire's
  // fixed point (q 1e-6 rad, dq 1e-3 rad/s), so the loop differs slightly from the in-process one.
  ASSERT_EQ(s_run.targets.size(), s_ref.targets.size());
  for (std::size_t i = 0; i < s_ref.targets.size(); ++i) {
    std::printf("target %d: min distance %.4f m in-process, %.4f m over CAN\n", s_ref.targets[i].move,
                s_ref.targets[i].min_distance, s_run.targets[i].min_distance);
    EXPECT_EQ(s_run.targets[i].required, s_ref.targets[i].required);
    if (!s_ref.targets[i].required) continue;
    EXPECT_EQ(s_run.targets[i].reached, s_ref.targets[i].reached) << "target " << i;
    EXPECT_NEAR(s_run.targets[i].min_distance, s_ref.targets[i].min_distance, 2e-3) << "target " << i;
  }
  // The same grasp (the emulator's gripper followed the skill's GRIPPER bit) and the same place.
  ASSERT_GE(s_ref.t_grasp, 0.0);
  EXPECT_NEAR(plant.object.grasp_time, s_ref.t_grasp, 0.005);
  EXPECT_NEAR(s_run.t_grasp, s_ref.t_grasp, 0.005) << "the controller's own record of the grasp";
  EXPECT_TRUE(plant.object.placed);
  EXPECT_LT((plant.object.position - s_ref.object_final).norm(), 5e-3);
}

/// Every shipped scenario through the protocol: with the plausibility checks on at both ends, a genuine closed loop
/// (reaching, grasps, base stops, 30 s runs) raises no fault and refuses nothing.
class ShippedOverTheGateway : public ::testing::TestWithParam<const char*> {};

TEST_P(ShippedOverTheGateway, GenuineClosedLoopRaisesNoPlausibilityFaultAtEitherEnd) {
  const sim::Scenario sc = scenario(GetParam());
  auto model = std::make_unique<model::ModelImage>();
  const std::string model_path = sim::run::default_model_path();
  std::string err;
  ASSERT_TRUE(sim::run::load_model_file(model_path, *model, &err)) << err;
  auto bus = std::make_unique<sc::MemoryBus>();
  auto emu = std::make_unique<gateway::Emulator>(bus->endpoint(0));
  auto ecfg = std::make_unique<gateway::EmulatorConfig>();
  ecfg->apply_scenario(sc);
  ecfg->lockstep = true;
  ASSERT_EQ(emu->configure(*ecfg), Status::kOk);
  EmulatedGateway link(bus->endpoint(1), *emu);
  auto run = std::make_unique<robot::RobotRun>();
  robot::RobotRunOptions opt;
  opt.iface = "memory";
  opt.lockstep = true;
  opt.transport = &link;
  opt.keep_log = false;
  ASSERT_TRUE(run->setup(sc, *model, model_path, opt, &err)) << err;
  (void)run->run();
  const gateway::EmulatorSummary plant = emu->summary();
  const auto& ls = run->client().monitor().stats();
  std::printf("%s: controller: %u ARM_STATE, implausible %u, conflicting %u, repeated %u, faults %s; gateway: %u "
              "ARM_CMD, implausible %u, conflicting %u, latch %s\n",
              GetParam(), ls.arm_frames, ls.implausible, ls.conflicting, ls.repeated,
              gateway::describe_link_faults(run->link_faults()).c_str(), plant.gateway.arm_cmds,
              plant.gateway.implausible, plant.gateway.conflicting,
              gateway::describe_latch_reasons(plant.latch_reason).c_str());
  EXPECT_EQ(run->link_faults(), protocol::link_fault::kOperator) << "only the end-of-run stop";
  EXPECT_EQ(ls.implausible, 0u);
  EXPECT_EQ(ls.conflicting, 0u);
  EXPECT_EQ(plant.gateway.implausible, 0u);
  EXPECT_EQ(plant.gateway.conflicting, 0u);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedOverTheGateway,
                         ::testing::Values("ablation_with", "ablation_without", "reactive_pick_and_place",
                                           "reactive_reaching"));

}  // namespace
