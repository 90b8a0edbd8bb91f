// The full reactive pick-and-place over a kernel vcan (label vcan): the robot runner (the skill on the loop runner,
// `wbl run --hal socketcan`, lock-step) drives the gateway emulator (the simulator behind the protocol, on its own
// thread) over real CAN FD frames, and reaches the same targets and grasps at the same time as the simulator's
// in-process run. Both nodes live in this process on their own sockets (the two-process CLI flow is
// vcan_cli_test.sh; the same comparison over an in-memory bus runs natively: tests/robot/robot_run_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "vcan_support.hpp"
#include <csignal>
#include <thread>

#include "wbl/gateway/can_hal.hpp"
#include "wbl/gateway/emulator.hpp"
#include "wbl/sim/run/model_files.hpp"
#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/runner.hpp"
#include "wbl/robot/robot_run.hpp"
#include "wbl/protocol/link_monitor.hpp"

namespace p = wbl::protocol;
namespace sc = wbl::hal::socketcan;
using wbl::Status;

TEST(VcanPickAndPlace, FullRunOverVcanReachesTheSameTargetsAsTheInProcessRun) {
  const std::string iface = wbl::test::can_iface();
  auto gw_sock = std::make_unique<sc::CanSocket>();
  auto gw_cfg = wbl::test::socket_config(iface);
  for (std::uint32_t id : {p::msg_id::kStop, p::msg_id::kClear, p::msg_id::kArmCmd, p::msg_id::kBaseCmd,
                           p::msg_id::kCtrlHeartbeat}) {
    gw_cfg.add_filter(id);
  }
  WBL_OPEN_OR_SKIP(*gw_sock, gw_cfg);

  const auto sr = wbl::sim::load_scenario(WBL_SOURCE_DIR "/host/data/scenarios/reactive_pick_and_place.scn");
  ASSERT_TRUE(sr.ok) << sr.error;
  const wbl::sim::Scenario& scn = sr.scenario;
  auto model = std::make_unique<wbl::model::ModelImage>();
  const std::string model_path = wbl::sim::run::default_model_path();
  std::string err;
  ASSERT_TRUE(wbl::sim::run::load_model_file(model_path, *model, &err)) << err;

  // In-process reference.
  auto ref = std::make_unique<wbl::sim::run::Runner>();
  ASSERT_TRUE(ref->setup(scn, *model, model_path, wbl::sim::run::RunOptions{}, &err)) << err;
  ref->run();
  const wbl::sim::run::Summary s_ref = wbl::sim::run::summarize(*ref);

  // Over vcan: the emulator (plant) on its thread <-> the robot runner with the SocketCAN HAL.
  auto emu = std::make_unique<wbl::gateway::Emulator>(*gw_sock);
  auto ecfg = std::make_unique<wbl::gateway::EmulatorConfig>();
  ecfg->apply_scenario(scn);
  ecfg->lockstep = true;
  ecfg->idle_exit_s = 20.0;
  ASSERT_EQ(emu->configure(*ecfg), Status::kOk);
  volatile std::sig_atomic_t stop = 0;
  Status emu_status = Status::kOk;
  std::thread gateway([&] { emu_status = emu->run(&stop); });
  auto run = std::make_unique<wbl::robot::RobotRun>();
  wbl::robot::RobotRunOptions opt;
  opt.iface = iface;
  opt.lockstep = true;
  const bool set = run->setup(scn, *model, model_path, opt, &err);
  if (set) (void)run->run();
  stop = 1;
  gateway.join();
  ASSERT_TRUE(set) << err;
  EXPECT_EQ(emu_status, Status::kOk);
  const wbl::sim::run::RunRecord rec = run->record();
  const wbl::sim::run::Summary s_can = wbl::sim::run::summarize(rec);
  const wbl::gateway::EmulatorSummary plant = emu->summary();
  std::printf("%s\n", run->link_summary().c_str());
  std::printf("in-process: grasped %d at %.3f s, placed %d, object (%.4f, %.4f, %.4f)\n", s_ref.grasped, s_ref.t_grasp,
              s_ref.placed, s_ref.object_final[0], s_ref.object_final[1], s_ref.object_final[2]);
  std::printf("over vcan : grasped %d at %.3f s, placed %d, object (%.4f, %.4f, %.4f) [gateway plant]\n",
              plant.object.grasped || plant.object.placed, plant.object.grasp_time, plant.object.placed,
              plant.object.position[0], plant.object.position[1], plant.object.position[2]);

  // The link stayed healthy the whole run: no fault but the end-of-run stop, no loss.
  EXPECT_EQ(run->link_faults(), p::link_fault::kOperator);
  EXPECT_EQ(run->tick_stats().hal_read_errors, 0);
  EXPECT_EQ(plant.gateway.corrupt, 0u);

  // Same targets: per move, the same verdict and closest approach (the wire's fixed point makes the loops differ
  // slightly).
  ASSERT_EQ(s_can.targets.size(), s_ref.targets.size());
  for (std::size_t i = 0; i < s_ref.targets.size(); ++i) {
    std::printf("target %d: min distance %.4f m in-process, %.4f m over vcan\n", s_ref.targets[i].move,
                s_ref.targets[i].min_distance, s_can.targets[i].min_distance);
    if (!s_ref.targets[i].required) continue;
    EXPECT_EQ(s_can.targets[i].reached, s_ref.targets[i].reached) << "target " << i;
    EXPECT_NEAR(s_can.targets[i].min_distance, s_ref.targets[i].min_distance, 2e-3) << "target " << i;
  }
  // The remote plant (the gateway's simulator, its gripper following the skill's GRIPPER bit) grasped when the
  // in-process plant did, and placed the object at the same spot.
  ASSERT_GE(s_ref.t_grasp, 0.0);
  EXPECT_NEAR(plant.object.grasp_time, s_ref.t_grasp, 0.005);
  EXPECT_TRUE(plant.object.placed);
  EXPECT_LT((plant.object.position - s_ref.object_final).norm(), 5e-3);
}
