// SocketCAN transport on a real kernel vcan (label vcan): CC/FD round trips, exact filters, error frames, drop
// detection (SO_RXQ_OVFL), ENOBUFS bounded retry, receive timestamps.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "alloc_guard.hpp"
#include "vcan_support.hpp"
#include "wbl/protocol/codec.hpp"

namespace p = wbl::protocol;
namespace sc = wbl::hal::socketcan;
using wbl::Status;

namespace {
// Receives until `want` frames arrived or ~1 s passed.
std::vector<sc::RxFrame> receive_n(sc::CanSocket& s, std::size_t want) {
  std::vector<sc::RxFrame> got;
  sc::RxFrame buf[sc::kRxBatch];
  for (int spins = 0; got.size() < want && spins < 100; ++spins) {
    if (s.wait_readable(10'000) != Status::kOk) continue;
    std::size_t n = 0;
    EXPECT_EQ(s.receive(buf, sc::kRxBatch, n), Status::kOk);
    got.insert(got.end(), buf, buf + n);
  }
  return got;
}
}  // namespace

TEST(VcanSocket, ClassicFrameRoundTripsWithTimestamp) {
  sc::CanSocket tx, rx;
  auto c = wbl::test::socket_config(wbl::test::can_iface());
  WBL_OPEN_OR_SKIP(tx, c);
  auto rc = c;
  rc.add_filter(p::msg_id::kCtrlHeartbeat);
  ASSERT_EQ(rx.open(rc), Status::kOk);
  p::CanFrame f{};
  ASSERT_EQ(p::encode(p::CtrlHeartbeatMsg{7, p::NodeState::kRunning, 0x0102}, f), Status::kOk);
  ASSERT_EQ(tx.send(f), Status::kOk);
  const auto got = receive_n(rx, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_FALSE(got[0].frame.is_fd());
  EXPECT_EQ(got[0].frame.id, f.id);
  EXPECT_EQ(got[0].frame.len, 8);
  EXPECT_EQ(std::memcmp(got[0].frame.data.data(), f.data.data(), 8), 0);
  EXPECT_GT(got[0].rx_time_ns, 1'000'000'000ull) << "SO_TIMESTAMPNS receive timestamp";
  p::CtrlHeartbeatMsg m{};
  ASSERT_EQ(p::decode(got[0].frame, m), Status::kOk);
  EXPECT_EQ(m.faults, 0x0102);
}

TEST(VcanSocket, FdFrameRoundTripsWithBrs) {
  sc::CanSocket tx, rx;
  auto c = wbl::test::socket_config(wbl::test::can_iface());
  WBL_OPEN_OR_SKIP(tx, c);
  auto rc = c;
  rc.add_filter(p::msg_id::kArmCmd);
  ASSERT_EQ(rx.open(rc), Status::kOk);
  ASSERT_TRUE(tx.fd_enabled()) << "the vcan must have MTU 72 (ip link set vcan0 mtu 72)";
  p::ArmCommandMsg a{};
  a.counter = 200;
  for (int j = 0; j < 7; ++j) a.q[j] = 0.1 * j - 0.3;
  p::CanFrame f{};
  ASSERT_EQ(p::encode(a, f), Status::kOk);
  ASSERT_EQ(tx.send(f), Status::kOk);
  const auto got = receive_n(rx, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].frame.is_fd());
  EXPECT_TRUE(got[0].frame.flags & p::frame_flag::kBrs);
  EXPECT_EQ(got[0].frame.len, 64);
  p::ArmCommandMsg b{};
  ASSERT_EQ(p::decode(got[0].frame, b), Status::kOk);
  EXPECT_EQ(b.counter, 200);
  EXPECT_NEAR(b.q[6], 0.3, 1e-6);
}

TEST(VcanSocket, FdFramesAreRefusedOnAClassicOnlyInterface) {
  sc::CanSocket tx;
  auto c = wbl::test::socket_config("vcan1");
  if (tx.open(c) != Status::kOk) GTEST_SKIP() << "no classic-only vcan1 (created by tools/can/uml_run.sh)";
  EXPECT_FALSE(tx.fd_enabled());
  p::CanFrame f{};
  ASSERT_EQ(p::encode(p::ArmCommandMsg{}, f), Status::kOk);
  EXPECT_EQ(tx.send(f), Status::kInvalidArgument);
  ASSERT_EQ(p::encode(p::StopMsg{}, f), Status::kOk);
  EXPECT_EQ(tx.send(f), Status::kOk);
}

TEST(VcanSocket, ExactFiltersPassOnlyTheirSffIdNotEffRtrOrNeighbours) {
  sc::CanSocket tx, rx;
  auto c = wbl::test::socket_config(wbl::test::can_iface());
  WBL_OPEN_OR_SKIP(tx, c);
  auto rc = c;
  rc.add_filter(0x200);
  ASSERT_EQ(rx.open(rc), Status::kOk);
  p::CanFrame f{};
  f.len = 8;
  f.data[0] = 1;
  f.id = 0x201;
  ASSERT_EQ(tx.send(f), Status::kOk);
  f.id = 0x200;
  f.flags = p::frame_flag::kExtended;  // EFF 0x00000200: same low bits
  ASSERT_EQ(tx.send(f), Status::kOk);
  f.id = 0x10000200;
  ASSERT_EQ(tx.send(f), Status::kOk);
  f.id = 0x200;
  f.flags = p::frame_flag::kRtr;
  ASSERT_EQ(tx.send(f), Status::kOk);
  f.flags = 0;
  f.data[0] = 42;
  ASSERT_EQ(tx.send(f), Status::kOk);
  const auto got = receive_n(rx, 2);  // wait long enough to see any extra frame
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].frame.id, 0x200u);
  EXPECT_EQ(got[0].frame.flags, 0);
  EXPECT_EQ(got[0].frame.data[0], 42);
}

TEST(VcanSocket, ErrorFramesReachOnlySocketsWithAnErrorMask) {
  sc::CanSocket tx, rx_err, rx_plain;
  auto c = wbl::test::socket_config(wbl::test::can_iface());
  WBL_OPEN_OR_SKIP(tx, c);
  auto ec = c;
  ec.err_mask = CAN_ERR_BUSOFF | CAN_ERR_CRTL | CAN_ERR_TX_TIMEOUT;
  ec.add_filter(p::msg_id::kArmState);
  ASSERT_EQ(rx_err.open(ec), Status::kOk);
  auto pc = c;
  pc.receive_all = true;
  ASSERT_EQ(rx_plain.open(pc), Status::kOk);
  p::CanFrame e{};
  e.flags = p::frame_flag::kError;  // CAN_ERR_FLAG frame written from user space (canerrsim style)
  e.id = CAN_ERR_BUSOFF;
  e.len = 8;
  ASSERT_EQ(tx.send(e), Status::kOk);
  const auto got = receive_n(rx_err, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].frame.flags & p::frame_flag::kError);
  EXPECT_EQ(got[0].frame.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  EXPECT_EQ(rx_err.stats().rx_error_frames, 1u);
  EXPECT_TRUE(receive_n(rx_plain, 1).empty()) << "error frames are off by default";
}

TEST(VcanSocket, KernelDropsAreDetectedFromTheCumulativeOverflowCounter) {
  sc::CanSocket tx, rx;
  auto c = wbl::test::socket_config(wbl::test::can_iface());
  WBL_OPEN_OR_SKIP(tx, c);
  auto rc = c;
  rc.add_filter(0x321);
  rc.rcvbuf_bytes = 4096;  // a tiny queue (the kernel doubles it and applies its minimum)
  ASSERT_EQ(rx.open(rc), Status::kOk);
  p::CanFrame f{};
  f.id = 0x321;
  f.len = 8;
  constexpr int kSent = 1500;
  for (int i = 0; i < kSent; ++i) {
    f.data[0] = static_cast<std::uint8_t>(i);
    ASSERT_EQ(tx.send(f), Status::kOk);
  }
  std::vector<sc::RxFrame> got = receive_n(rx, kSent);  // drains what fit, then times out
  ASSERT_FALSE(got.empty());
  EXPECT_LT(got.size(), static_cast<std::size_t>(kSent)) << "the queue should have overflowed";
  // The drop count arrives with the next delivered frame.
  ASSERT_EQ(tx.send(f), Status::kOk);
  const auto more = receive_n(rx, 1);
  ASSERT_EQ(more.size(), 1u);
  EXPECT_EQ(rx.stats().rx_frames + rx.stats().rx_dropped, static_cast<std::uint64_t>(kSent + 1));
  EXPECT_EQ(rx.stats().rx_dropped, rx.kernel_dropcount());
}

TEST(VcanSocket, EnobufsIsRetriedABoundedNumberOfTimesThenReportedBusy) {
  // Plain vcan never returns ENOBUFS; a rate-limiting qdisc makes the TX queue fill (Linux tc-tbf).
  const std::string dev = wbl::test::can_iface();
  sc::CanSocket tx;
  auto c = wbl::test::socket_config(dev);
  WBL_OPEN_OR_SKIP(tx, c);
  const std::string add = "tc qdisc add dev " + dev + " root tbf rate 100kbit burst 1600 limit 3200 2>/dev/null";
  if (std::system(add.c_str()) != 0) {
    if (std::getenv("WBL_IN_UML") != nullptr) FAIL() << "tc/sch_tbf should be available inside UML";
    GTEST_SKIP() << "cannot add a tbf qdisc on " << dev << " (needs tc and CAP_NET_ADMIN)";
  }
  p::CanFrame f{};
  f.id = 0x322;
  f.len = 8;
  int busy = 0;
  for (int i = 0; i < 3000 && busy < 5; ++i) busy += tx.send(f) == Status::kBusy;
  (void)std::system(("tc qdisc del dev " + dev + " root 2>/dev/null").c_str());
  EXPECT_GT(busy, 0);
  EXPECT_GE(tx.stats().tx_retries, static_cast<std::uint64_t>(busy) * 3u) << "3 retries per frame before kBusy";
  EXPECT_EQ(tx.stats().tx_failed, static_cast<std::uint64_t>(busy));
}

TEST(VcanSocket, SendAndReceiveDoNotAllocate) {
  sc::CanSocket tx, rx;
  auto c = wbl::test::socket_config(wbl::test::can_iface());
  WBL_OPEN_OR_SKIP(tx, c);
  auto rc = c;
  rc.add_filter(p::msg_id::kArmState);
  ASSERT_EQ(rx.open(rc), Status::kOk);
  p::CanFrame f{};
  ASSERT_EQ(p::encode(p::ArmStateMsg{}, f), Status::kOk);
  sc::RxFrame buf[sc::kRxBatch];
  std::size_t total = 0;
  wbl::test::AllocGuard g;
  for (int i = 0; i < 50; ++i) {
    ASSERT_EQ(tx.send(f), Status::kOk);
    std::size_t n = 0;
    (void)rx.wait_readable(10'000);
    ASSERT_EQ(rx.receive(buf, sc::kRxBatch, n), Status::kOk);
    total += n;
  }
  g.disarm();
  EXPECT_EQ(g.heap_calls(), 0u);
  EXPECT_EQ(total, 50u);
}
