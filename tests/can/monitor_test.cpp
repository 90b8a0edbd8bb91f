// Fake-clock tests of the safety logic on both sides of the link: LinkMonitor (controller) and GatewayNode.
#include <gtest/gtest.h>

#include <cmath>

#include "wbl/protocol/gateway_node.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/protocol/link_monitor.hpp"

namespace p = wbl::protocol;
namespace lf = p::link_fault;
using wbl::Status;
using wbl::hal::TimeUs;

namespace {
struct MonitorRig {
  p::LinkMonitor mon;
  std::uint8_t arm_c = 0, base_c = 0, hb_c = 0;
  MonitorRig() {
    EXPECT_EQ(mon.configure(p::LinkMonitorConfig{}), Status::kOk);
    mon.start(0);
  }
  void arm(TimeUs t, std::uint8_t echo = 0) {
    p::ArmStateMsg m{};
    m.counter = arm_c++;
    m.cmd_echo = echo;
    m.valid = true;
    m.q = wbl::kinematics::panda::kQReady;
    mon.on_arm_state(m, t);
  }
  void base(TimeUs t) {
    p::BaseOdomMsg m{};
    m.counter = base_c++;
    m.valid = true;
    mon.on_base_odom(m, t);
  }
  void hb(TimeUs t) { mon.on_gw_heartbeat(p::GwHeartbeatMsg{hb_c++, p::NodeState::kRunning, 0, 0}, t); }
  // Healthy traffic from t0 to t1 (exclusive) in 1 ms ticks.
  void healthy(TimeUs t0, TimeUs t1) {
    for (TimeUs t = t0; t < t1; t += 1000) {
      arm(t);
      if ((t / 1000) % 2 == 0) base(t);
      if ((t / 1000) % 100 == 0) hb(t);
      mon.step(t);
    }
  }
};
}  // namespace

TEST(LinkMonitor, ConfigWithATimeoutThatCannotStopWithin5msIsRejected) {
  p::LinkMonitorConfig c{};
  c.arm.timeout_us = 4'500;  // + 1 ms control period > 5 ms
  p::LinkMonitor m;
  EXPECT_EQ(m.configure(c), Status::kInvalidConfig);
  EXPECT_EQ(m.configure(p::LinkMonitorConfig{}), Status::kOk);
}

TEST(LinkMonitor, MissingArmStateCommandsAStopWithin5msOfTheLastValidFrame) {
  MonitorRig r;
  r.healthy(0, 50'000);
  ASSERT_FALSE(r.mon.stop_required());
  const TimeUs last = r.mon.arm_last_us();
  TimeUs t = 50'000;
  for (; t < 100'000 && !r.mon.stop_required(); t += 1000) {
    if ((t / 1000) % 2 == 0) r.base(t);  // base keeps coming; only the arm is missing
    r.mon.step(t);
  }
  ASSERT_TRUE(r.mon.stop_required());
  EXPECT_TRUE(r.mon.faults() & lf::kArmTimeout);
  EXPECT_LE(r.mon.fault_time() - last, p::kMaxStopLatencyUs);
}

TEST(LinkMonitor, MissingOdometryCommandsAStopWithin5ms) {
  MonitorRig r;
  r.healthy(0, 20'000);
  const TimeUs last = r.mon.base_last_us();
  TimeUs t = 20'000;
  for (; t < 60'000 && !r.mon.stop_required(); t += 1000) {
    r.arm(t);
    r.mon.step(t);
  }
  ASSERT_TRUE(r.mon.faults() & lf::kBaseTimeout);
  EXPECT_LE(r.mon.fault_time() - last, p::kMaxStopLatencyUs);
}

TEST(LinkMonitor, OneLostFrameIsCountedButDoesNotStop) {
  MonitorRig r;
  r.healthy(0, 10'000);
  r.arm_c++;  // frame lost
  r.healthy(10'000, 20'000);
  EXPECT_FALSE(r.mon.stop_required());
  EXPECT_EQ(r.mon.stats().lost, 1u);
}

TEST(LinkMonitor, ACounterJumpBeyondTheToleranceStops) {
  MonitorRig r;
  r.healthy(0, 10'000);
  r.arm_c += 5;  // 5 frames lost at once (> max_counter_delta - 1)
  r.arm(10'000);
  EXPECT_TRUE(r.mon.faults() & lf::kArmSequence);
}

TEST(LinkMonitor, RepeatedCounterIsStaleAndDoesNotKeepTheStreamAlive) {
  MonitorRig r;
  r.healthy(0, 10'000);
  const TimeUs last = r.mon.arm_last_us();
  for (TimeUs t = 10'000; t < 30'000 && !r.mon.stop_required(); t += 1000) {
    r.arm_c = 9;  // the gateway keeps repeating the same frame (frozen)
    r.arm(t);
    if ((t / 1000) % 2 == 0) r.base(t);
    r.mon.step(t);
  }
  EXPECT_TRUE(r.mon.faults() & lf::kArmTimeout);
  EXPECT_GT(r.mon.stats().repeated, 0u);
  EXPECT_LE(r.mon.fault_time() - last, p::kMaxStopLatencyUs);
}

TEST(LinkMonitor, SingleCorruptFrameIsDroppedThreeInARowStop) {
  MonitorRig r;
  r.healthy(0, 10'000);
  r.mon.on_bad_frame(p::MessageKind::kArmState, Status::kCorrupt, 10'000);
  r.healthy(10'000, 12'000);
  EXPECT_FALSE(r.mon.stop_required());
  for (int i = 0; i < 3; ++i) r.mon.on_bad_frame(p::MessageKind::kArmState, Status::kCorrupt, 12'000 + i * 1000);
  EXPECT_TRUE(r.mon.faults() & lf::kArmCorrupt);
  EXPECT_EQ(r.mon.stats().corrupt, 4u);
}

TEST(LinkMonitor, GatewayReportingLatchedStopsTheController) {
  MonitorRig r;
  r.healthy(0, 5'000);
  p::ArmStateMsg m{};
  m.counter = r.arm_c++;
  m.latched = true;
  r.mon.on_arm_state(m, 5'000);
  EXPECT_TRUE(r.mon.faults() & lf::kGatewayLatched);
}

TEST(LinkMonitor, EchoThatStopsFollowingOurCommandsStops) {
  MonitorRig r;
  std::uint8_t sent = 0;
  for (TimeUs t = 0; t < 10'000; t += 1000) {
    r.mon.on_arm_cmd_sent(sent);
    r.arm(t, sent);  // echo follows
    ++sent;
    if ((t / 1000) % 2 == 0) r.base(t);
    if (t == 0) r.hb(t);
    r.mon.step(t);
  }
  ASSERT_FALSE(r.mon.stop_required());
  TimeUs t = 10'000;
  for (; t < 30'000 && !r.mon.stop_required(); t += 1000) {
    r.mon.on_arm_cmd_sent(sent++);
    r.arm(t, 9);  // the gateway no longer accepts our commands
    if ((t / 1000) % 2 == 0) r.base(t);
    r.mon.step(t);
  }
  EXPECT_TRUE(r.mon.faults() & lf::kArmEchoLag);
}

TEST(LinkMonitor, NoStateAtAllFaultsAfterTheStartupGrace) {
  MonitorRig r;
  r.mon.step(499'000);
  EXPECT_FALSE(r.mon.stop_required());
  r.mon.step(501'000);
  EXPECT_TRUE(r.mon.faults() & lf::kArmTimeout);
  EXPECT_TRUE(r.mon.faults() & lf::kBaseTimeout);
}

TEST(LinkMonitor, GatewayHeartbeatTimeoutAndBusOffStop) {
  MonitorRig r;
  r.healthy(0, 1'000);
  for (TimeUs t = 1'000; t < 400'000; t += 1000) {
    r.arm(t);
    if ((t / 1000) % 2 == 0) r.base(t);
    r.mon.step(t);
  }
  EXPECT_EQ(r.mon.faults(), lf::kHeartbeatTimeout);
  MonitorRig b;
  b.healthy(0, 5'000);
  b.mon.on_error_frame(0x40, false, 5'000);
  EXPECT_FALSE(b.mon.stop_required()) << "an error frame that is not bus-off only counts";
  b.mon.on_error_frame(0x40, true, 5'000);
  EXPECT_TRUE(b.mon.faults() & lf::kBusOff);
}

TEST(LinkMonitor, FaultsStayLatchedUntilAnExplicitClear) {
  MonitorRig r;
  r.healthy(0, 5'000);
  r.mon.raise(lf::kOperator, 5'000);
  r.healthy(5'000, 20'000);
  EXPECT_TRUE(r.mon.stop_required());
  r.mon.clear(20'000);
  r.healthy(20'000, 30'000);
  EXPECT_FALSE(r.mon.stop_required());
}

TEST(LinkMonitor, JointsMovingAtTheirVelocityLimitPassAndAStepBeyondIsRefusedWithoutConsumingItsCounter) {
  MonitorRig r;
  r.healthy(0, 5'000);
  p::ArmStateMsg m{};
  m.valid = true;
  m.q = wbl::kinematics::panda::kQReady;
  TimeUs t = 5'000;
  for (int i = 0; i < 100; ++i, t += 1000) {  // joint 1 at 2.175 rad/s for 0.1 s
    m.counter = r.arm_c++;
    m.q[0] += 2.175e-3;
    m.dq[0] = 2.175;
    ASSERT_TRUE(r.mon.on_arm_state(m, t)) << i;
  }
  // Bunched by OS latency: two frames received at the same time are still a period apart at the sender.
  m.counter = r.arm_c++;
  m.q[0] += 2.175e-3;
  EXPECT_TRUE(r.mon.on_arm_state(m, t));
  m.counter = r.arm_c++;
  m.q[0] += 2.175e-3;
  EXPECT_TRUE(r.mon.on_arm_state(m, t));
  ASSERT_FALSE(r.mon.stop_required());
  // 0.05 rad in one frame: > 2.175 x 1.25 x (1 ms + 2 ms slack) = 8.2 mrad.
  p::ArmStateMsg jump = m;
  jump.counter = r.arm_c;
  jump.q[0] += 0.05;
  EXPECT_FALSE(r.mon.on_arm_state(jump, t + 1000));
  EXPECT_EQ(r.mon.faults(), lf::kImplausibleState);
  EXPECT_EQ(r.mon.implausible_finding().what, p::Implausible::kJointStep);
  EXPECT_NEAR(r.mon.implausible_finding().limit, 2.175 * 1.25 * 3e-3 + 2e-6, 1e-12);
  m.counter = r.arm_c++;  // the genuine frame with that counter: accepted, not "repeated"
  m.q[0] += 2.175e-3;
  EXPECT_TRUE(r.mon.on_arm_state(m, t + 1000));
  EXPECT_EQ(r.mon.stats().repeated, 0u);
  EXPECT_EQ(r.mon.stats().implausible, 1u);
}

TEST(LinkMonitor, StatesFlaggedInvalidAndWrappedHeadingsAreNotImplausible) {
  MonitorRig r;  // no traffic yet: the first odometry frame below has no predecessor
  p::ArmStateMsg m{};
  m.counter = r.arm_c++;
  m.valid = false;  // "no state": content unused
  m.q[3] = 3.0;
  EXPECT_TRUE(r.mon.on_arm_state(m, 5'000));
  p::BaseOdomMsg o{};
  o.valid = true;
  o.counter = r.base_c++;
  o.yaw = M_PI - 0.001;
  EXPECT_TRUE(r.mon.on_base_odom(o, 6'000));
  o.counter = r.base_c++;
  o.yaw = -M_PI + 0.001;  // wrapped by the gateway: a 2 mrad turn, not a 6.28 rad jump
  EXPECT_TRUE(r.mon.on_base_odom(o, 8'000));
  o.counter = r.base_c++;
  o.yaw = 1.0;
  EXPECT_FALSE(r.mon.on_base_odom(o, 10'000));
  EXPECT_EQ(r.mon.implausible_finding().what, p::Implausible::kBaseYawStep);
  EXPECT_EQ(r.mon.faults(), lf::kImplausibleState);
}

TEST(LinkMonitor, RepeatedCounterWithOtherContentIsTwoSenders) {
  MonitorRig r;
  r.healthy(0, 5'000);
  p::ArmStateMsg m{};
  m.counter = static_cast<std::uint8_t>(r.arm_c - 1);  // the last accepted counter
  m.valid = true;
  m.q = wbl::kinematics::panda::kQReady;
  m.q[2] += 1e-4;
  EXPECT_FALSE(r.mon.on_arm_state(m, 5'000));
  EXPECT_EQ(r.mon.faults(), lf::kTwoSenders);
  EXPECT_EQ(r.mon.stats().conflicting, 1u);
  EXPECT_EQ(r.mon.stats().repeated, 0u);
}

// ---- Gateway node --------------------------------------------------------------------------------------------
namespace {
struct GatewayRig {
  p::GatewayNode gw;
  std::uint8_t arm_c = 0, base_c = 0, hb_c = 0, stop_c = 0;
  p::GatewayOutput out{};
  GatewayRig() { EXPECT_EQ(gw.configure(p::GatewayConfig{}), Status::kOk); }
  Status arm_cmd(TimeUs t, double q0 = 0.1) {
    p::ArmCommandMsg m{};
    m.counter = arm_c++;
    m.q[0] = q0;
    p::CanFrame f{};
    EXPECT_EQ(p::encode(m, f), Status::kOk);
    return gw.on_frame(f, t);
  }
  Status base_cmd(TimeUs t, double vx = 0.5) {
    p::CanFrame f{};
    EXPECT_EQ(p::encode(p::BaseCommandMsg{base_c++, false, vx, 0, 0}, f), Status::kOk);
    return gw.on_frame(f, t);
  }
  Status send(const p::CanFrame& f, TimeUs t) { return gw.on_frame(f, t); }
  void clear(TimeUs t) {
    p::CanFrame f{};
    EXPECT_EQ(p::encode(p::ClearMsg{0}, f), Status::kOk);
    EXPECT_EQ(gw.on_frame(f, t), Status::kOk);
  }
  void run(TimeUs t0, TimeUs t1) {
    for (TimeUs t = t0; t < t1; t += 1000) {
      (void)arm_cmd(t);
      if ((t / 1000) % 2 == 0) (void)base_cmd(t);
      gw.step(t, out);
    }
  }
};
}  // namespace

TEST(GatewayNode, IdleHoldsTheArmAndStopsTheBaseUntilValidCommandsArrive) {
  GatewayRig r;
  r.gw.step(0, r.out);
  EXPECT_EQ(r.out.mode, p::GatewayMode::kIdle);
  EXPECT_EQ(r.out.arm.hold, 1);
  EXPECT_EQ(r.out.base.stop, 1);
  r.run(0, 10'000);
  EXPECT_EQ(r.out.mode, p::GatewayMode::kActive);
  EXPECT_EQ(r.out.arm.hold, 0);
  EXPECT_NEAR(r.out.arm.q[0], 0.1, 1e-9);
  EXPECT_EQ(r.out.base.stop, 0);
  EXPECT_NEAR(r.out.base.vx, 0.5, 1e-9);
}

TEST(GatewayNode, CommandSilenceStopsTheBaseAndHoldsTheArmLatchedUntilClear) {
  GatewayRig r;
  r.run(0, 10'000);
  TimeUs t = 10'000;
  for (; t < 100'000 && r.out.mode != p::GatewayMode::kLatched; t += 1000) r.gw.step(t, r.out);
  ASSERT_EQ(r.out.mode, p::GatewayMode::kLatched);
  EXPECT_EQ(r.out.latch_reason, p::latch_bit::kCommandTimeout);
  EXPECT_LE(r.gw.latch_time() - 9'000, r.gw.config().command_timeout_us + 1000);
  EXPECT_EQ(r.out.base.stop, 1);
  EXPECT_EQ(r.out.arm.hold, 1);
  r.run(t, t + 20'000);  // valid commands again: still latched
  EXPECT_EQ(r.out.mode, p::GatewayMode::kLatched);
  EXPECT_EQ(r.out.arm.hold, 1);
  r.clear(t + 20'000);
  r.gw.step(t + 20'000, r.out);
  EXPECT_EQ(r.out.mode, p::GatewayMode::kIdle);
  EXPECT_EQ(r.out.arm.hold, 1) << "after CLEAR the arm waits for the next valid command";
  r.run(t + 21'000, t + 25'000);
  EXPECT_EQ(r.out.mode, p::GatewayMode::kActive);
}

TEST(GatewayNode, AnyFrameOnTheStopIdLatchesEvenWithABadCrc) {
  GatewayRig r;
  r.run(0, 5'000);
  p::CanFrame f{};
  ASSERT_EQ(p::encode(p::StopMsg{0, p::StopReason::kOperator}, f), Status::kOk);
  f.data[7] ^= 0xFF;
  EXPECT_EQ(r.send(f, 5'000), Status::kCorrupt);
  r.gw.step(5'000, r.out);
  EXPECT_EQ(r.out.mode, p::GatewayMode::kLatched);
  EXPECT_EQ(r.out.latch_reason, p::latch_bit::kStopFrame);
}

TEST(GatewayNode, CorruptOrRepeatedCommandsAreRejectedAndDoNotFeedTheWatchdog) {
  GatewayRig r;
  r.run(0, 5'000);
  p::ArmCommandMsg m{};
  m.counter = r.arm_c;
  m.q[0] = 0.1005;
  p::CanFrame good{};
  ASSERT_EQ(p::encode(m, good), Status::kOk);
  p::CanFrame bad = good;
  bad.data[5] ^= 1;
  TimeUs t = 5'000;
  EXPECT_EQ(r.send(bad, t), Status::kCorrupt);
  EXPECT_EQ(r.send(good, t), Status::kOk);
  for (; t < 60'000 && r.gw.mode() != p::GatewayMode::kLatched; t += 1000) {
    EXPECT_NE(r.send(good, t), Status::kOk);  // the same counter again: stale
    r.gw.step(t, r.out);
  }
  EXPECT_EQ(r.gw.mode(), p::GatewayMode::kLatched);
  EXPECT_GE(r.gw.stats().corrupt, 1u);
  EXPECT_GT(r.gw.stats().repeated, 0u);
}

TEST(GatewayNode, StateFramesEchoTheLastAcceptedCommandCounter) {
  GatewayRig r;
  r.run(0, 7'000);
  wbl::hal::ArmState s{};
  s.valid = 1;
  p::CanFrame f{};
  ASSERT_EQ(r.gw.make_arm_state(s, f), Status::kOk);
  p::ArmStateMsg m{};
  ASSERT_EQ(p::decode(f, m), Status::kOk);
  EXPECT_EQ(m.cmd_echo, static_cast<std::uint8_t>(r.arm_c - 1));
  EXPECT_FALSE(m.latched);
  EXPECT_FALSE(m.holding);
  wbl::hal::BaseState b{};
  b.valid = 1;
  b.yaw = 1.0;
  ASSERT_EQ(r.gw.make_base_odom(b, f), Status::kOk);
  p::BaseOdomMsg o{};
  ASSERT_EQ(p::decode(f, o), Status::kOk);
  EXPECT_EQ(o.cmd_echo, static_cast<std::uint8_t>(r.base_c - 1));
}

TEST(GatewayNode, ControllerHeartbeatSilenceLatches) {
  GatewayRig r;
  p::CanFrame f{};
  ASSERT_EQ(p::encode(p::CtrlHeartbeatMsg{0, p::NodeState::kRunning, 0}, f), Status::kOk);
  EXPECT_EQ(r.send(f, 0), Status::kOk);
  r.run(0, 400'000);  // commands keep coming, heartbeats do not
  EXPECT_EQ(r.gw.mode(), p::GatewayMode::kLatched);
  EXPECT_EQ(r.gw.latch_reason(), p::latch_bit::kHeartbeatTimeout);
}

TEST(GatewayNode, UnknownIdsWrongLengthAndGatewayOwnFramesAreIgnoredAndCounted) {
  GatewayRig r;
  p::CanFrame f{};
  f.id = 0x321;
  f.len = 8;
  EXPECT_EQ(r.send(f, 0), Status::kNotFound);
  ASSERT_EQ(p::encode(p::BaseCommandMsg{0, false, 0.1, 0, 0}, f), Status::kOk);
  f.len = 8;
  EXPECT_EQ(r.send(f, 0), Status::kSizeMismatch);
  ASSERT_EQ(p::encode(p::GwHeartbeatMsg{0, p::NodeState::kRunning, 0, 0}, f), Status::kOk);
  EXPECT_EQ(r.send(f, 0), Status::kNotFound);
  EXPECT_EQ(r.gw.stats().unknown, 2u);
  EXPECT_EQ(r.gw.stats().corrupt, 1u);
  r.gw.step(0, r.out);
  EXPECT_EQ(r.out.mode, p::GatewayMode::kIdle);
}

TEST(GatewayNode, CommandCounterJumpLatchesSequence) {
  GatewayRig r;
  r.run(0, 5'000);
  r.arm_c += 10;
  EXPECT_EQ(r.arm_cmd(5'000), Status::kStale);
  EXPECT_EQ(r.gw.latch_reason(), p::latch_bit::kSequence);
}

TEST(GatewayNode, PeriodicScheduleStaysOnItsGridAndSkipsMissedSlots) {
  GatewayRig r;
  r.gw.reset(0);
  int n = 0;
  for (TimeUs t = 0; t < 10'000; t += 500) n += r.gw.base_odom_due(t);
  EXPECT_EQ(n, 5);
  EXPECT_TRUE(r.gw.base_odom_due(20'500));   // after a long gap: once, not a burst
  EXPECT_FALSE(r.gw.base_odom_due(21'000));
  EXPECT_TRUE(r.gw.base_odom_due(22'000));
}

TEST(GatewayNode, ImplausibleCommandsAreRefusedWithoutTheirCounterAndLatch) {
  struct Case {
    const char* what;
    void (*edit)(p::ArmCommandMsg&);
    p::Implausible expected;
    int index;
  };
  const Case cases[] = {
      {"q1* = 3.5 rad", [](p::ArmCommandMsg& m) { m.q[0] = 3.5; }, p::Implausible::kJointPosition, 0},
      {"dq2* = 5 rad/s", [](p::ArmCommandMsg& m) { m.dq[1] = 5.0; }, p::Implausible::kJointVelocity, 1},
      {"tau5 = 100 Nm (limit 12)", [](p::ArmCommandMsg& m) { m.tau[4] = 100.0; }, p::Implausible::kJointTorque, 4},
      {"q3* steps 1 rad", [](p::ArmCommandMsg& m) { m.q[2] += 1.0; }, p::Implausible::kJointStep, 2},
  };
  for (const Case& c : cases) {
    GatewayRig r;
    r.run(0, 5'000);
    p::ArmCommandMsg m{};
    m.counter = r.arm_c;
    m.q[0] = 0.1;
    c.edit(m);
    p::CanFrame f{};
    ASSERT_EQ(p::encode(m, f), Status::kOk);
    EXPECT_EQ(r.send(f, 5'000), Status::kInvalidArgument) << c.what;
    EXPECT_EQ(r.gw.mode(), p::GatewayMode::kLatched) << c.what;
    EXPECT_EQ(r.gw.latch_reason(), p::latch_bit::kImplausibleCommand) << c.what;
    EXPECT_EQ(r.gw.implausible_finding().what, c.expected) << c.what;
    EXPECT_EQ(r.gw.implausible_finding().index, c.index) << c.what;
    EXPECT_EQ(r.arm_cmd(5'000), Status::kOk) << c.what << ": the genuine command with that counter still counts";
    EXPECT_EQ(r.gw.stats().implausible, 1u);
    r.gw.step(5'000, r.out);
    EXPECT_EQ(r.out.arm.hold, 1) << c.what;
  }
  GatewayRig b;
  b.run(0, 5'000);
  EXPECT_EQ(b.base_cmd(5'000, 3.0), Status::kInvalidArgument);  // 3 m/s > 1.5 x 1.25
  EXPECT_EQ(b.gw.implausible_finding().what, p::Implausible::kBaseVelocity);
  EXPECT_EQ(b.gw.latch_reason(), p::latch_bit::kImplausibleCommand);
}

TEST(GatewayNode, HoldAndStopCommandsAndAQStarResyncAreNotImplausible) {
  GatewayRig r;
  r.run(0, 5'000);
  p::ArmCommandMsg m{};
  m.counter = r.arm_c++;
  m.q[0] = 0.1 + 0.25;  // the controller re-synchronises q* to the measured q (resync_arm 0.2 rad)
  p::CanFrame f{};
  ASSERT_EQ(p::encode(m, f), Status::kOk);
  EXPECT_EQ(r.send(f, 5'000), Status::kOk);
  m.counter = r.arm_c++;
  m.hold = true;
  m.q[0] = 3.9;  // ignored while holding
  m.tau[6] = 150.0;
  ASSERT_EQ(p::encode(m, f), Status::kOk);
  EXPECT_EQ(r.send(f, 6'000), Status::kOk);
  m.counter = r.arm_c++;
  m.hold = false;
  m.q[0] = -1.0;  // after a hold, q* restarts anywhere within the limits
  m.tau[6] = 0.0;
  ASSERT_EQ(p::encode(m, f), Status::kOk);
  EXPECT_EQ(r.send(f, 7'000), Status::kOk);
  ASSERT_EQ(p::encode(p::BaseCommandMsg{r.base_c++, true, 4.0, 0, 9.0}, f), Status::kOk);  // STOP: values unused
  EXPECT_EQ(r.send(f, 7'000), Status::kOk);
  EXPECT_EQ(r.gw.mode(), p::GatewayMode::kActive);
  EXPECT_EQ(r.gw.stats().implausible, 0u);
}

TEST(GatewayNode, ACommandIdWithTwoSendersLatches) {
  GatewayRig r;
  r.run(0, 5'000);
  p::ArmCommandMsg m{};
  m.counter = static_cast<std::uint8_t>(r.arm_c - 1);  // the last accepted counter, other content
  m.q[0] = 0.1001;
  p::CanFrame f{};
  ASSERT_EQ(p::encode(m, f), Status::kOk);
  EXPECT_EQ(r.send(f, 5'000), Status::kStale);
  EXPECT_EQ(r.gw.latch_reason(), p::latch_bit::kTwoSenders);
  EXPECT_EQ(r.gw.stats().conflicting, 1u);
}
