#pragma once
// A socket-free closed loop for tests: GatewayClient on one endpoint, a GatewayNode + trivial plant on another
// (the plant starts at the Panda's ready pose, follows the commanded q at most at the joint velocity limits and
// integrates the base twist: a physically plausible robot), all on one ManualClock.
#include <algorithm>
#include <cstddef>

#include "wbl/hal/socketcan/gateway_client.hpp"
#include "wbl/hal/socketcan/memory_bus.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/protocol/gateway_node.hpp"

namespace wbl::test {

struct PlantGateway {
  protocol::GatewayNode node;
  hal::socketcan::CanTransport* bus = nullptr;
  hal::ArmState arm{};
  hal::BaseState base{};
  protocol::GatewayOutput out{};
  bool silent = false;  // stop transmitting (gateway silence)
  int drop_arm_states = 0;  // frame loss: build (counter advances) but do not send the next N ARM_STATE
  std::size_t rx_frames = 0;
  hal::socketcan::RxFrame rx[64]{};

  void init(hal::socketcan::CanTransport& b) {
    bus = &b;
    (void)node.configure(protocol::GatewayConfig{});
    arm.q = kinematics::panda::kQReady;
    arm.valid = 1;
    base.valid = 1;
  }
  void tick(hal::TimeUs now) {
    std::size_t n = 0;
    do {
      (void)bus->receive(rx, 64, n);
      rx_frames += n;
      for (std::size_t i = 0; i < n; ++i) (void)node.on_frame(rx[i].frame, now);
    } while (n == 64);
    node.step(now, out);
    if (!out.arm.hold) {
      for (std::size_t j = 0; j < arm.q.size(); ++j) {
        const double step = kinematics::panda::kDqMax[j] * 1e-3;  // one 1 ms tick at the velocity limit
        arm.q[j] += std::clamp(out.arm.q[j] - arm.q[j], -step, step);
      }
    }
    if (!out.base.stop) {
      base.x += out.base.vx * 1e-3;
      base.vx = out.base.vx;
    } else {
      base.vx = 0;
    }
    if (silent) return;
    protocol::CanFrame f{};
    if (node.base_odom_due(now) && node.make_base_odom(base, f) == Status::kOk) (void)bus->send(f);
    if (node.arm_state_due(now) && node.make_arm_state(arm, f) == Status::kOk) {
      if (drop_arm_states > 0) {
        --drop_arm_states;
      } else {
        (void)bus->send(f);
      }
    }
    if (node.heartbeat_due(now) && node.make_heartbeat(f) == Status::kOk) (void)bus->send(f);
  }
};

}  // namespace wbl::test
