// End-of-run link messages name the fault and latch flags and the first implausible value (host/gateway).
#include <gtest/gtest.h>

#include "wbl/gateway/link_text.hpp"
#include "wbl/protocol/gateway_node.hpp"
#include "wbl/protocol/link_monitor.hpp"

namespace p = wbl::protocol;

TEST(LinkText, FaultAndLatchFlagsAreSpelledOutNextToTheirHexValue) {
  EXPECT_EQ(wbl::gateway::describe_link_faults(0x2f9f),
            "0x2f9f (arm timeout, base timeout, gateway heartbeat timeout, arm counter jump, base counter jump, arm "
            "echo lag, base echo lag, gateway latched, bus off, send failed, operator stop)");
  EXPECT_EQ(wbl::gateway::describe_link_faults(0), "0x0000 (none)");
  EXPECT_EQ(wbl::gateway::describe_link_faults(p::link_fault::kImplausibleState | p::link_fault::kTwoSenders),
            "0xc000 (implausible state, two senders on a state ID)");
  EXPECT_EQ(wbl::gateway::describe_latch_reasons(p::latch_bit::kStopFrame | p::latch_bit::kImplausibleCommand),
            "0x11 (stop frame, implausible command)");
}

TEST(LinkText, AFindingNamesTheSignalTheValueAndTheBound) {
  p::PlausibilityFinding f{p::Implausible::kJointPosition, 0, 3.9, 2.9973};
  EXPECT_EQ(wbl::gateway::describe_finding(p::MessageKind::kArmState, f),
            "ARM_STATE Q1 = 3.9 rad beyond 2.9973 rad (joint position outside the limits)");
  f = {p::Implausible::kJointStep, 2, 1.0, 0.3099};
  EXPECT_EQ(wbl::gateway::describe_finding(p::MessageKind::kArmCmd, f),
            "ARM_CMD step Q3 = 1 rad beyond 0.3099 rad (joint step faster than the joint can move)");
  f = {p::Implausible::kBasePositionStep, 0, 5.0, 0.0075};
  EXPECT_EQ(wbl::gateway::describe_finding(p::MessageKind::kBaseOdom, f),
            "BASE_ODOM |dX,dY| = 5 m beyond 0.0075 m (base odometry position jump)");
  EXPECT_EQ(wbl::gateway::describe_finding(p::MessageKind::kCount, p::PlausibilityFinding{}), "");
}
