// Fault injection over real frames on a kernel vcan (label vcan): the controller's GatewayClient and a gateway
// (GatewayNode + trivial plant) on their own sockets, an injector socket playing the faulty node, one fake clock.
#include <gtest/gtest.h>

#include <linux/can/error.h>

#include <memory>

#include "loop_rig.hpp"
#include "vcan_support.hpp"

namespace p = wbl::protocol;
namespace sc = wbl::hal::socketcan;
namespace lf = p::link_fault;
using wbl::Status;
using wbl::hal::TimeUs;

namespace {
struct VcanRig {
  sc::CanSocket ctrl_sock, gw_sock, inj, sniff;
  sc::ManualClock clock;
  std::unique_ptr<sc::GatewayClient> client;
  wbl::test::PlantGateway gw;
  wbl::hal::ArmCommand arm_cmd{};
  wbl::hal::BaseCommand base_cmd{};

  bool open() {
    const std::string iface = wbl::test::can_iface();
    auto c = wbl::test::socket_config(iface);
    c.add_filter(p::msg_id::kArmState);
    c.add_filter(p::msg_id::kBaseOdom);
    c.add_filter(p::msg_id::kGwHeartbeat);
    c.err_mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL;
    if (ctrl_sock.open(c) != Status::kOk) return false;
    auto g = wbl::test::socket_config(iface);
    for (auto id : {p::msg_id::kStop, p::msg_id::kClear, p::msg_id::kArmCmd, p::msg_id::kBaseCmd,
                    p::msg_id::kCtrlHeartbeat}) {
      g.add_filter(id);
    }
    EXPECT_EQ(gw_sock.open(g), Status::kOk);
    EXPECT_EQ(inj.open(wbl::test::socket_config(iface)), Status::kOk);  // send-only
    auto s = wbl::test::socket_config(iface);
    s.add_filter(p::msg_id::kStop);
    EXPECT_EQ(sniff.open(s), Status::kOk);
    gw.init(gw_sock);
    client = std::make_unique<sc::GatewayClient>(ctrl_sock, clock);
    EXPECT_EQ(client->configure(sc::GatewayClientConfig{}), Status::kOk);
    EXPECT_EQ(client->start(), Status::kOk);
    for (std::size_t j = 0; j < arm_cmd.q.size(); ++j) arm_cmd.q[j] = wbl::kinematics::panda::kQReady[j] + 0.05;
    base_cmd.vx = 0.1;
    return true;
  }
  void cycle() {
    (void)gw_sock.wait_readable(2'000);
    gw.tick(clock.now_us());
    (void)ctrl_sock.wait_readable(2'000);
    wbl::hal::ArmState a{};
    wbl::hal::BaseState b{};
    (void)client->read(a);
    (void)client->read(b);
    (void)client->write(base_cmd);
    (void)client->write(arm_cmd);
    clock.advance(1000);
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) cycle();
  }
  void inject(const p::CanFrame& f) { ASSERT_EQ(inj.send(f), Status::kOk); }
  std::size_t stops_on_bus() {
    sc::RxFrame buf[sc::kRxBatch];
    std::size_t n = 0, total = 0;
    do {
      (void)sniff.receive(buf, sc::kRxBatch, n);
      total += n;
    } while (n > 0);
    return total;
  }
};
}  // namespace

#define OPEN_RIG(r)                                                                                          \
  VcanRig r;                                                                                                 \
  if (!r.open()) {                                                                                           \
    if (wbl::test::vcan_required()) FAIL() << "no vcan " << wbl::test::can_iface() << " [required]";       \
    GTEST_SKIP() << "no kernel CAN interface " << wbl::test::can_iface() << ": run under tools/can/uml_run.sh"; \
  }                                                                                                          \
  r.run(30);                                                                                                 \
  ASSERT_EQ(r.client->faults(), 0u);                                                                         \
  ASSERT_EQ(r.gw.node.mode(), p::GatewayMode::kActive)

TEST(VcanFault, HealthyLinkOverRealFramesHasNoFaultAndNoStop) {
  OPEN_RIG(r);
  r.run(100);
  EXPECT_EQ(r.client->faults(), 0u);
  EXPECT_EQ(r.stops_on_bus(), 0u);
  EXPECT_GE(r.client->monitor().stats().arm_frames, 125u);
  EXPECT_GT(r.client->arm_rx_time_ns(), 0u) << "kernel receive timestamp";
}

TEST(VcanFault, GatewaySilenceStopsWithin5msAndTheStopFrameIsOnTheBus) {
  OPEN_RIG(r);
  const TimeUs silent = r.clock.now_us();
  r.gw.silent = true;
  TimeUs t_stop = 0;
  for (int i = 0; i < 10 && t_stop == 0; ++i) {
    r.cycle();
    if (r.client->stop_required()) t_stop = r.client->monitor().fault_time();
  }
  ASSERT_NE(t_stop, 0u);
  EXPECT_LE(t_stop - silent, p::kMaxStopLatencyUs);
  EXPECT_GE(r.stops_on_bus(), 1u);
  r.gw.tick(r.clock.now_us());
  EXPECT_EQ(r.gw.node.mode(), p::GatewayMode::kLatched);
}

TEST(VcanFault, ControllerSilenceLatchesTheGatewayBaseStopArmHold) {
  OPEN_RIG(r);
  for (int i = 0; i < 30; ++i) {
    r.gw.tick(r.clock.now_us());
    r.clock.advance(1000);
  }
  EXPECT_EQ(r.gw.node.mode(), p::GatewayMode::kLatched);
  EXPECT_EQ(r.gw.node.latch_reason(), p::latch_bit::kCommandTimeout);
  EXPECT_EQ(r.gw.out.base.stop, 1);
  EXPECT_EQ(r.gw.out.arm.hold, 1);
}

TEST(VcanFault, OneLostStateFrameIsCountedWithoutAStop) {
  OPEN_RIG(r);
  r.gw.drop_arm_states = 1;  // frame loss: one ARM_STATE never reaches the bus
  r.run(20);
  EXPECT_EQ(r.client->faults(), 0u);
  EXPECT_GE(r.client->monitor().stats().lost, 1u);
}

TEST(VcanFault, CorruptedCrcFramesAreRejectedAndThreeInARowStop) {
  OPEN_RIG(r);
  p::ArmStateMsg m{};
  m.counter = 77;
  p::CanFrame f{};
  ASSERT_EQ(p::encode(m, f), Status::kOk);
  f.data[62] ^= 0x5A;
  r.inject(f);
  r.run(3);
  EXPECT_EQ(r.client->faults(), 0u) << "a single corrupt frame is dropped";
  r.gw.silent = true;
  for (int i = 0; i < 3; ++i) {
    r.inject(f);
    r.cycle();
  }
  EXPECT_TRUE(r.client->faults() & lf::kArmCorrupt);
  EXPECT_GE(r.client->monitor().stats().corrupt, 4u);
}

TEST(VcanFault, StaleRepeatedStateFramesDoNotKeepTheLinkAlive) {
  OPEN_RIG(r);
  r.gw.silent = true;
  p::CanFrame f{};
  p::ArmStateMsg m = r.client->last_arm_state();  // replay the last accepted frame over and over
  ASSERT_EQ(p::encode(m, f), Status::kOk);
  for (int i = 0; i < 8 && !r.client->stop_required(); ++i) {
    r.inject(f);
    r.cycle();
  }
  EXPECT_TRUE(r.client->faults() & lf::kArmTimeout);
  EXPECT_GT(r.client->monitor().stats().repeated, 0u);
}

TEST(VcanFault, UnknownIdsAndWrongLengthsDoNotDisturbTheLink) {
  OPEN_RIG(r);
  p::CanFrame u{};
  u.id = 0x555;
  u.len = 8;
  r.inject(u);  // filtered by the kernel (exact filters)
  p::CanFrame w{};
  ASSERT_EQ(p::encode(p::BaseOdomMsg{}, w), Status::kOk);
  w.len = 20;  // wrong length on a protocol ID: reaches the decoder, rejected
  r.inject(w);
  r.run(10);
  EXPECT_EQ(r.client->faults(), 0u);
  EXPECT_EQ(r.client->monitor().stats().corrupt, 1u);
}

TEST(VcanFault, BusOffErrorFrameStops) {
  OPEN_RIG(r);
  p::CanFrame e{};
  e.flags = p::frame_flag::kError;
  e.id = CAN_ERR_BUSOFF;
  e.len = 8;
  r.inject(e);
  r.run(2);
  EXPECT_TRUE(r.client->faults() & lf::kBusOff);
  EXPECT_GE(r.stops_on_bus(), 1u);
}
