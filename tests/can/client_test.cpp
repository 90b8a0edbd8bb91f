// GatewayClient (controller-side HAL) over the in-process bus with a fake clock: closed loop, safe stop on faults,
// latching, no allocation in the cyclic path. The same scenarios run over a kernel vcan in vcan_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "alloc_guard.hpp"
#include "loop_rig.hpp"

namespace p = wbl::protocol;
namespace sc = wbl::hal::socketcan;
namespace lf = p::link_fault;
using wbl::Status;
using wbl::hal::TimeUs;

namespace {
constexpr auto kReady = wbl::kinematics::panda::kQReady;
struct Rig {
  sc::MemoryBus bus;
  sc::ManualClock clock;
  sc::GatewayClient client{bus.endpoint(0), clock};
  wbl::test::PlantGateway gw;
  wbl::hal::ArmCommand arm_cmd{};
  wbl::hal::BaseCommand base_cmd{};
  Rig() {
    gw.init(bus.endpoint(1));
    EXPECT_EQ(client.configure(sc::GatewayClientConfig{}), Status::kOk);
    EXPECT_EQ(client.start(), Status::kOk);
    base_cmd.vx = 0.2;
    for (std::size_t j = 0; j < arm_cmd.q.size(); ++j) arm_cmd.q[j] = kReady[j] + 0.05;
  }
  // One 1 ms control cycle: gateway step, then controller read -> write.
  Status cycle(wbl::hal::ArmState& a, wbl::hal::BaseState& b) {
    gw.tick(clock.now_us());
    const Status sa = client.read(a);
    const Status sb = client.read(b);
    (void)client.write(base_cmd);
    (void)client.write(arm_cmd);
    clock.advance(1000);
    return sa != Status::kOk ? sa : sb;
  }
  Status run(int ticks) {
    wbl::hal::ArmState a{};
    wbl::hal::BaseState b{};
    Status last = Status::kOk;
    for (int i = 0; i < ticks; ++i) last = cycle(a, b);
    return last;
  }
};
}  // namespace

TEST(GatewayClient, ClosedLoopFollowsCommandsWithoutFaults) {
  Rig r;
  EXPECT_EQ(r.run(200), Status::kOk);
  EXPECT_FALSE(r.client.stop_required()) << r.client.faults();
  wbl::hal::ArmState a{};
  EXPECT_EQ(r.client.read(a), Status::kOk);
  EXPECT_EQ(a.valid, 1);
  EXPECT_NEAR(a.q[3], kReady[3] + 0.05, 1e-6);
  wbl::hal::BaseState b{};
  EXPECT_EQ(r.client.read(b), Status::kOk);
  EXPECT_NEAR(b.vx, 0.2, 1e-3);
  EXPECT_GT(b.x, 0.02);
  EXPECT_EQ(r.client.stats().base_cmds_sent, 100u) << "BASE_CMD at 500 Hz from 1 kHz writes";
  EXPECT_EQ(r.client.stats().arm_cmds_sent, 200u);
  EXPECT_EQ(r.gw.node.stats().corrupt, 0u);
}

TEST(GatewayClient, GatewaySilenceSendsStopWithin5msAndHoldsFromThenOn) {
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  const TimeUs silent_at = r.clock.now_us();
  r.gw.silent = true;
  TimeUs stopped_at = 0;
  for (int i = 0; i < 20 && stopped_at == 0; ++i) {
    (void)r.run(1);
    if (r.client.stats().stops_sent > 0) stopped_at = r.clock.now_us() - 1000;
  }
  ASSERT_NE(stopped_at, 0u);
  EXPECT_LE(stopped_at - silent_at, p::kMaxStopLatencyUs);
  EXPECT_TRUE(r.client.faults() & lf::kArmTimeout);
  // The gateway received the STOP and latched; and every later command is a hold/stop.
  r.gw.tick(r.clock.now_us());
  EXPECT_EQ(r.gw.node.mode(), p::GatewayMode::kLatched);
  EXPECT_EQ(r.gw.node.latch_reason() & p::latch_bit::kStopFrame, p::latch_bit::kStopFrame);
  r.gw.silent = false;
  (void)r.run(30);
  EXPECT_TRUE(r.client.stop_required()) << "latched until clear_faults()";
  EXPECT_EQ(r.gw.out.arm.hold, 1);
  EXPECT_EQ(r.gw.out.base.stop, 1);
  wbl::hal::ArmState a{};
  EXPECT_EQ(r.client.read(a), Status::kTimeout);
  EXPECT_EQ(a.valid, 0);
}

TEST(GatewayClient, ControllerSilenceLatchesTheGatewayAndClearRecovers) {
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  for (int i = 0; i < 30; ++i) {  // the controller hangs: no commands
    r.gw.tick(r.clock.now_us());
    r.clock.advance(1000);
  }
  EXPECT_EQ(r.gw.node.mode(), p::GatewayMode::kLatched);
  EXPECT_EQ(r.gw.node.latch_reason(), p::latch_bit::kCommandTimeout);
  EXPECT_EQ(r.gw.out.base.stop, 1);
  EXPECT_EQ(r.gw.out.arm.hold, 1);
  (void)r.run(5);
  EXPECT_TRUE(r.client.stop_required());  // sees LATCHED (and its own timeouts)
  ASSERT_EQ(r.client.clear_faults(), Status::kOk);
  EXPECT_EQ(r.run(50), Status::kOk);
  EXPECT_FALSE(r.client.stop_required()) << r.client.faults();
  EXPECT_EQ(r.gw.node.mode(), p::GatewayMode::kActive);
}

TEST(GatewayClient, CorruptStateFramesFromTheBusStopTheRobot) {
  Rig r;
  ASSERT_EQ(r.run(20), Status::kOk);
  // A babbling node sends ARM_STATE frames with a bad CRC, and the real gateway is gone.
  r.gw.silent = true;
  for (int i = 0; i < 5; ++i) {
    p::ArmStateMsg m{};
    m.counter = static_cast<std::uint8_t>(200 + i);
    p::CanFrame f{};
    ASSERT_EQ(p::encode(m, f), Status::kOk);
    f.data[20] ^= 0x10;
    r.bus.endpoint(0).inject(f);
    (void)r.run(1);
  }
  EXPECT_TRUE(r.client.faults() & lf::kArmCorrupt);
  EXPECT_GE(r.client.monitor().stats().corrupt, 3u);
  EXPECT_GT(r.client.stats().stops_sent, 0u);
}

TEST(GatewayClient, NanCommandIsNeverSentAndStops) {
  Rig r;
  ASSERT_EQ(r.run(10), Status::kOk);
  r.arm_cmd.tau[2] = std::nan("");
  (void)r.run(2);
  EXPECT_TRUE(r.client.faults() & lf::kBadCommand);
  EXPECT_EQ(r.gw.out.arm.hold, 1);
}

TEST(GatewayClient, BusOffErrorFrameStops) {
  Rig r;
  ASSERT_EQ(r.run(10), Status::kOk);
  p::CanFrame e{};
  e.flags = p::frame_flag::kError;
  e.id = 0x40;  // CAN_ERR_BUSOFF
  e.len = 8;
  r.bus.endpoint(0).inject(e);
  (void)r.run(1);
  EXPECT_TRUE(r.client.faults() & lf::kBusOff);
}

TEST(GatewayClient, CyclicPathDoesNotAllocate) {
  Rig r;
  ASSERT_EQ(r.run(20), Status::kOk);
  wbl::hal::ArmState a{};
  wbl::hal::BaseState b{};
  wbl::test::AllocGuard g;
  for (int i = 0; i < 200; ++i) (void)r.cycle(a, b);
  EXPECT_EQ(g.heap_calls(), 0u);
  EXPECT_EQ(g.eigen_violations(), 0u);
}

// ---- Lock-step: each command is answered by its own gateway step --------------------------------------------------
namespace {
/// The controller's end of a lock-step link whose gateway takes its turn only while the controller waits (one CPU,
/// as under user-mode Linux: the gateway process runs when the controller blocks). A turn handles every frame
/// queued at the gateway and steps its plant once, as the emulator does (wbl gateway --lockstep).
struct TurnTakingLink final : sc::CanTransport {
  sc::MemoryEndpoint& controller;
  sc::MemoryEndpoint& gateway_end;
  wbl::test::PlantGateway& gw;
  const sc::ManualClock& clock;
  int turns = 0;  // gateway steps
  int waits = 0;  // wait_readable calls by the controller
  TurnTakingLink(sc::MemoryEndpoint& c, sc::MemoryEndpoint& g, wbl::test::PlantGateway& plant,
                 const sc::ManualClock& clk)
      : controller(c), gateway_end(g), gw(plant), clock(clk) {}
  Status send(const p::CanFrame& f) noexcept override { return controller.send(f); }
  Status receive(sc::RxFrame* out, std::size_t cap, std::size_t& n) noexcept override {
    return controller.receive(out, cap, n);
  }
  Status wait_readable(std::uint32_t) noexcept override {
    ++waits;
    if (controller.pending() == 0 && gateway_end.pending() > 0) turn();
    return controller.pending() > 0 ? Status::kOk : Status::kTimeout;
  }
  const sc::TransportStats& stats() const noexcept override { return controller.stats(); }
  void turn() {
    gw.tick(clock.now_us());
    ++turns;
  }
  /// The state at the current (simulated) time, outside a step: the emulator's start-up state and its re-sends
  /// while no command comes (the echo is that of the last accepted command, 0 before any).
  void resend_state() {
    p::CanFrame f{};
    if (gw.node.make_base_odom(gw.base, f) == Status::kOk) (void)gateway_end.send(f);
    if (gw.node.make_arm_state(gw.arm, f) == Status::kOk) (void)gateway_end.send(f);
  }
};
}  // namespace

TEST(GatewayClient, LockStepWaitsForTheStepThatAnswersEachCommandWhenTheGatewayStartedLateAndResendsItsState) {
  sc::MemoryBus bus;
  sc::ManualClock clock;
  wbl::test::PlantGateway gw;
  gw.init(bus.endpoint(1));
  TurnTakingLink link(bus.endpoint(0), bus.endpoint(1), gw, clock);
  sc::GatewayClient client{link, clock};
  sc::GatewayClientConfig cfg{};
  cfg.lockstep = true;
  cfg.lockstep_wait_us = 100'000;  // 5 wait slices
  ASSERT_EQ(client.configure(cfg), Status::kOk);
  ASSERT_EQ(client.start(), Status::kOk);
  bus.endpoint(1).clear();  // the gateway bound its socket after the controller's CLEAR and first heartbeat
  link.resend_state();      // its start-up state: what the controller waits for before its first tick
  wbl::hal::ArmState a{};
  wbl::hal::BaseState b{};
  ASSERT_EQ(client.read(b), Status::kOk);
  ASSERT_EQ(client.read(a), Status::kOk);
  wbl::hal::ArmCommand arm_cmd{};
  arm_cmd.q = kReady;
  wbl::hal::BaseCommand base_cmd{};
  constexpr int kTicks = 300;  // past the 8-bit counter's wrap
  for (int i = 0; i < kTicks; ++i) {
    ASSERT_EQ(client.read(b), Status::kOk) << i;
    ASSERT_EQ(client.read(a), Status::kOk) << i;
    // The state this tick computes from is the one after the gateway stepped on every earlier command.
    ASSERT_EQ(gw.node.stats().arm_cmds, static_cast<std::uint32_t>(i)) << i;
    ASSERT_EQ(link.turns, i) << "one gateway step per command, tick " << i;
    arm_cmd.q[0] = kReady[0] + 1e-4 * i;
    (void)client.write(base_cmd);
    (void)client.write(arm_cmd);
    if (i == 0) link.resend_state();  // an idle re-send crossing the first command on the bus
    clock.advance(1000);
  }
  link.turn();  // the gateway takes the last command
  EXPECT_EQ(link.turns, kTicks);
  EXPECT_EQ(gw.node.stats().arm_cmds, static_cast<std::uint32_t>(kTicks));
  EXPECT_EQ(gw.node.stats().lost, 0u);
  EXPECT_EQ(client.stats().lockstep_timeouts, 0u);
  EXPECT_EQ(link.waits, kTicks - 1) << "each command after the first answered on the gateway's first turn";
  EXPECT_FALSE(client.stop_required()) << client.faults();
}

// ---- Spoofing: a second sender on the gateway's state IDs -----------------------------------------------------------
namespace {
/// A node on the bus that listens to the gateway's ARM_STATE and sends its own with the next counter first.
struct ArmStateSpoofer {
  sc::MemoryEndpoint* ep = nullptr;
  p::ArmStateMsg last{};
  bool seen = false;
  void listen() {
    sc::RxFrame rx[64];
    std::size_t n = 0;
    do {
      (void)ep->receive(rx, 64, n);
      for (std::size_t i = 0; i < n; ++i) {
        p::ArmStateMsg m{};
        if (rx[i].frame.id == p::msg_id::kArmState && p::decode(rx[i].frame, m) == Status::kOk) {
          last = m;
          seen = true;
        }
      }
    } while (n == 64);
  }
  void send_ahead(double q1) {
    p::ArmStateMsg m = last;
    m.counter = static_cast<std::uint8_t>(last.counter + 1);
    m.q[0] = q1;
    p::CanFrame f{};
    ASSERT_EQ(p::encode(m, f), Status::kOk);
    (void)ep->send(f);
  }
};
}  // namespace

TEST(GatewayClient, SpoofedArmStateOutsideTheJointLimitsStopsAndTheGenuineFramesAreKept) {
  // The case: correct CRC and counter (one ahead of the gateway's), q1 = 3.9 rad.
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  ArmStateSpoofer spoof{&r.bus.endpoint(2)};
  spoof.ep->clear();
  int accepted = 0;
  wbl::hal::ArmState a{};
  wbl::hal::BaseState b{};
  for (int i = 0; i < 64; ++i) {
    r.gw.tick(r.clock.now_us());
    spoof.listen();
    if (spoof.seen) spoof.send_ahead(3.9);
    (void)r.client.read(a);
    (void)r.client.read(b);
    if (a.valid && std::fabs(a.q[0] - 3.9) < 1e-6) ++accepted;
    (void)r.client.write(r.base_cmd);
    (void)r.client.write(r.arm_cmd);
    r.clock.advance(1000);
  }
  std::printf("spoofed q1 = 3.9 rad: used by the controller for %d of 64 ticks; genuine frames dropped as repeated: %u\n",
              accepted, r.client.monitor().stats().repeated);
  EXPECT_EQ(accepted, 0);
  EXPECT_TRUE(r.client.stop_required());
  // Implausible state, and (once the STOP arrived) the gateway reporting LATCHED: nothing else.
  EXPECT_EQ(r.client.faults(), lf::kImplausibleState | lf::kGatewayLatched) << r.client.faults();
  EXPECT_EQ(r.client.monitor().stats().repeated, 0u) << "genuine frames dropped as repeated";
  EXPECT_EQ(r.client.monitor().stats().implausible, 64u);
  EXPECT_GE(r.client.monitor().stats().arm_frames, 50u + 64u) << "every genuine frame accepted";
  EXPECT_LT(std::fabs(r.client.last_arm_state().q[0]), 3.0) << "the last accepted state is the gateway's";
  const p::PlausibilityFinding& f = r.client.monitor().implausible_finding();
  EXPECT_EQ(r.client.monitor().implausible_kind(), p::MessageKind::kArmState);
  EXPECT_EQ(f.what, p::Implausible::kJointPosition);
  EXPECT_EQ(f.index, 0);
  EXPECT_EQ(f.value, 3.9);
  EXPECT_DOUBLE_EQ(f.limit, wbl::kinematics::panda::kQMax[0] + 0.1);
  EXPECT_EQ(r.client.read(a), Status::kCorrupt);
  EXPECT_EQ(a.valid, 0);
  r.gw.tick(r.clock.now_us());
  EXPECT_EQ(r.gw.node.mode(), p::GatewayMode::kLatched);
  EXPECT_EQ(r.gw.node.latch_reason(), p::latch_bit::kStopFrame);
  EXPECT_EQ(r.gw.out.arm.hold, 1);
}

TEST(GatewayClient, SpoofedButPlausibleArmStateIsCaughtAsTwoSendersByTheGenuineFrameWithItsCounter) {
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  ArmStateSpoofer spoof{&r.bus.endpoint(2)};
  spoof.ep->clear();
  wbl::hal::ArmState a{};
  wbl::hal::BaseState b{};
  r.gw.tick(r.clock.now_us());
  spoof.listen();
  ASSERT_TRUE(spoof.seen);
  spoof.send_ahead(spoof.last.q[0] + 1e-4);  // inside every bound: accepted until the genuine frame arrives
  (void)r.client.read(a);
  EXPECT_FALSE(r.client.stop_required());
  r.clock.advance(1000);
  r.gw.tick(r.clock.now_us());  // the gateway's frame with the same counter, other content
  EXPECT_EQ(r.client.read(a), Status::kCorrupt);
  (void)r.client.read(b);
  EXPECT_EQ(r.client.faults(), lf::kTwoSenders);
  EXPECT_EQ(r.client.monitor().stats().conflicting, 1u);
  EXPECT_EQ(a.valid, 0);
}

TEST(GatewayClient, ReplayedCopiesOfEveryStateFrameAreTwoSendersButOneDoubleReceptionIsNot) {
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  sc::MemoryEndpoint& replay = r.bus.endpoint(2);
  replay.clear();
  const auto copy_arm_states = [&](int max_copies) {
    sc::RxFrame rx[64];
    std::size_t n = 0;
    (void)replay.receive(rx, 64, n);
    for (std::size_t i = 0; i < n && max_copies > 0; ++i) {
      if (rx[i].frame.id != p::msg_id::kArmState) continue;
      (void)replay.send(rx[i].frame);  // bit-identical copy, right behind the original
      --max_copies;
    }
  };
  wbl::hal::ArmState a{};
  wbl::hal::BaseState b{};
  const auto tick = [&](int copies) {
    r.gw.tick(r.clock.now_us());
    copy_arm_states(copies);
    (void)r.client.read(a);
    (void)r.client.read(b);
    (void)r.client.write(r.base_cmd);
    (void)r.client.write(r.arm_cmd);
    r.clock.advance(1000);
  };
  tick(1);  // a single double reception: counted, stale, no fault
  for (int i = 0; i < 20; ++i) tick(0);
  EXPECT_EQ(r.client.faults(), 0u);
  EXPECT_EQ(r.client.monitor().stats().repeated, 1u);
  int ticks = 0;
  for (; ticks < 20 && !r.client.stop_required(); ++ticks) tick(1);  // a copy of every frame: a second sender
  EXPECT_EQ(r.client.faults(), lf::kTwoSenders);
  EXPECT_EQ(ticks, 3) << "the third resume after a repeat within 32 frames (the first was 21 frames ago)";
}

TEST(GatewayClient, OdometryJumpFromASecondSenderStops) {
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  sc::MemoryEndpoint& spoof = r.bus.endpoint(2);
  spoof.clear();
  r.gw.tick(r.clock.now_us());
  r.gw.tick(r.clock.now_us() + 1000);  // make sure an odometry frame went out (500 Hz)
  sc::RxFrame rx[64];
  std::size_t n = 0;
  (void)spoof.receive(rx, 64, n);
  p::BaseOdomMsg last{};
  bool seen = false;
  for (std::size_t i = 0; i < n; ++i) seen = (rx[i].frame.id == p::msg_id::kBaseOdom && p::decode(rx[i].frame, last) == Status::kOk) || seen;
  ASSERT_TRUE(seen);
  last.counter = static_cast<std::uint8_t>(last.counter + 1);
  last.x += 5.0;  // 5 m in 2 ms
  p::CanFrame f{};
  ASSERT_EQ(p::encode(last, f), Status::kOk);
  (void)spoof.send(f);
  wbl::hal::BaseState b{};
  EXPECT_EQ(r.client.read(b), Status::kCorrupt);
  EXPECT_EQ(b.valid, 0);
  EXPECT_EQ(r.client.faults(), lf::kImplausibleState);
  EXPECT_EQ(r.client.monitor().implausible_kind(), p::MessageKind::kBaseOdom);
  EXPECT_EQ(r.client.monitor().implausible_finding().what, p::Implausible::kBasePositionStep);
  EXPECT_LT(r.client.last_base_odom().x, 1.0) << "the spoofed pose is never the last state";
}

TEST(GatewayClient, AGatewayReportingAJointOutsideItsLimitsStops) {
  Rig r;
  ASSERT_EQ(r.run(50), Status::kOk);
  r.gw.arm.q[3] = 0.5;  // a broken encoder: q4 must stay below -0.07 rad
  (void)r.run(2);
  EXPECT_TRUE(r.client.faults() & lf::kImplausibleState);
  const auto& f = r.client.monitor().implausible_finding();
  EXPECT_EQ(f.what, p::Implausible::kJointPosition);
  EXPECT_EQ(f.index, 3);
  EXPECT_GT(f.value, 0.49);  // the plant moved 2 mrad towards q* before it reported
}

TEST(GatewayClient, FaultAndLatchFlagsHaveNames) {
  char buf[256];
  EXPECT_EQ(p::describe_link_faults(lf::kArmTimeout | lf::kImplausibleState, buf, sizeof buf), 30u);
  EXPECT_STREQ(buf, "arm timeout, implausible state");
  (void)p::describe_link_faults(0, buf, sizeof buf);
  EXPECT_STREQ(buf, "none");
  (void)p::describe_link_faults(0x2f9f, buf, sizeof buf);  // the final message
  EXPECT_STREQ(buf, "arm timeout, base timeout, gateway heartbeat timeout, arm counter jump, base counter jump, arm "
                    "echo lag, base echo lag, gateway latched, bus off, send failed, operator stop");
  (void)p::describe_link_faults(0xFFFF, buf, 24);
  EXPECT_STREQ(buf, "arm timeout, base ti...");
  for (int b = 0; b < 16; ++b) EXPECT_STRNE(p::link_fault_name(static_cast<std::uint16_t>(1u << b)), "unknown") << b;
  (void)p::describe_latch_reasons(p::latch_bit::kCommandTimeout | p::latch_bit::kTwoSenders, buf, sizeof buf);
  EXPECT_STREQ(buf, "command timeout, two senders on a command ID");
  (void)p::describe_latch_reasons(0x80, buf, sizeof buf);
  EXPECT_STREQ(buf, "unknown 0x80");
}
