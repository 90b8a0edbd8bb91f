#include "wbl/protocol/plausibility.hpp"

#include <cmath>

#include "wbl/index.hpp"

namespace wbl::protocol {
namespace {

constexpr double kTwoPi = 2.0 * kinematics::panda::kPi;
/// Two LSBs of the finest position signal (Q / X / Y / YAW: 1e-6): quantisation of both frames of a step.
constexpr double kQuantum = 2e-6;

PlausibilityFinding finding(Implausible w, int i, double v, double lim) noexcept {
  return {w, static_cast<std::uint8_t>(i), v, lim};
}
double seconds(hal::TimeUs us) noexcept { return static_cast<double>(us) * 1e-6; }

/// Joint positions, velocities and (optionally) torques against the limits, and the step from `prev_q`.
PlausibilityFinding check_joints(const PhysicalLimits& l, const hal::ArmArray& q, const hal::ArmArray& dq,
                                 const hal::ArmArray* tau, const hal::ArmArray* prev_q, double step_time_s,
                                 double step_allowance) noexcept {
  const double k = 1.0 + l.rate_margin;
  for (int j = 0; j < kArmDof; ++j) {
    const auto u = to_index(j);
    if (!(q[u] >= l.q_min[u] - l.q_margin))
      return finding(Implausible::kJointPosition, j, q[u], l.q_min[u] - l.q_margin);
    if (!(q[u] <= l.q_max[u] + l.q_margin))
      return finding(Implausible::kJointPosition, j, q[u], l.q_max[u] + l.q_margin);
    if (!(std::fabs(dq[u]) <= l.dq_max[u] * k)) return finding(Implausible::kJointVelocity, j, dq[u], l.dq_max[u] * k);
    if (tau != nullptr && !(std::fabs((*tau)[u]) <= l.tau_max[u] * k)) {
      return finding(Implausible::kJointTorque, j, (*tau)[u], l.tau_max[u] * k);
    }
    if (prev_q != nullptr) {
      const double step = std::fabs(q[u] - (*prev_q)[u]);
      const double max = l.dq_max[u] * k * step_time_s + kQuantum + step_allowance;
      if (!(step <= max)) return finding(Implausible::kJointStep, j, step, max);
    }
  }
  return {};
}

PlausibilityFinding check_twist(const PhysicalLimits& l, double vx, double vy, double wz) noexcept {
  const double k = 1.0 + l.rate_margin;
  const double v = std::hypot(vx, vy);
  if (!(v <= l.base_speed_max * k)) return finding(Implausible::kBaseVelocity, 0, v, l.base_speed_max * k);
  if (!(std::fabs(wz) <= l.base_yaw_rate_max * k)) {
    return finding(Implausible::kBaseYawRate, 0, wz, l.base_yaw_rate_max * k);
  }
  return {};
}

}  // namespace

Status PhysicalLimits::validate() const noexcept {
  for (std::size_t j = 0; j < q_min.size(); ++j) {
    if (!(q_min[j] < q_max[j]) || !(dq_max[j] > 0.0) || !(tau_max[j] > 0.0) || !std::isfinite(q_min[j]) ||
        !std::isfinite(q_max[j]) || !std::isfinite(dq_max[j]) || !std::isfinite(tau_max[j])) {
      return Status::kInvalidConfig;
    }
  }
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!(std::isfinite(base_speed_max) && base_speed_max > 0.0) ||
      !(std::isfinite(base_yaw_rate_max) && base_yaw_rate_max > 0.0) || !nonneg(q_margin) || !nonneg(rate_margin) ||
      !nonneg(command_step_allowance)) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

const char* to_string(Implausible what) noexcept {
  switch (what) {
    case Implausible::kNone: return "none";
    case Implausible::kJointPosition: return "joint position outside the limits";
    case Implausible::kJointVelocity: return "joint velocity above the limit";
    case Implausible::kJointTorque: return "joint torque above the limit";
    case Implausible::kJointStep: return "joint step faster than the joint can move";
    case Implausible::kBaseVelocity: return "base speed above the limit";
    case Implausible::kBaseYawRate: return "base yaw rate above the limit";
    case Implausible::kBasePositionStep: return "base odometry position jump";
    case Implausible::kBaseYawStep: return "base odometry heading jump";
  }
  return "unknown";
}

PlausibilityFinding check_arm_state(const PhysicalLimits& l, const ArmStateMsg& m, const ArmStateMsg* prev,
                                    hal::TimeUs elapsed_us) noexcept {
  if (!m.valid) return {};  // "no state": its content is not used
  const bool step = prev != nullptr && prev->valid;
  return check_joints(l, m.q, m.dq, nullptr, step ? &prev->q : nullptr, seconds(elapsed_us + l.step_slack_us), 0.0);
}

PlausibilityFinding check_base_odom(const PhysicalLimits& l, const BaseOdomMsg& m, const BaseOdomMsg* prev,
                                    hal::TimeUs elapsed_us) noexcept {
  if (!m.valid) return {};
  const PlausibilityFinding t = check_twist(l, m.vx, m.vy, m.wz);
  if (!t.ok() || prev == nullptr || !prev->valid) return t;
  const double k = 1.0 + l.rate_margin;
  const double dt = seconds(elapsed_us + l.step_slack_us);
  const double dp = std::hypot(m.x - prev->x, m.y - prev->y);
  const double dp_max = l.base_speed_max * k * dt + kQuantum;
  if (!(dp <= dp_max)) return finding(Implausible::kBasePositionStep, 0, dp, dp_max);
  const double dyaw = std::fabs(std::remainder(m.yaw - prev->yaw, kTwoPi));  // a wrapped heading is no jump
  const double dyaw_max = l.base_yaw_rate_max * k * dt + kQuantum;
  if (!(dyaw <= dyaw_max)) return finding(Implausible::kBaseYawStep, 0, dyaw, dyaw_max);
  return {};
}

PlausibilityFinding check_arm_command(const PhysicalLimits& l, const ArmCommandMsg& m, const ArmCommandMsg* prev,
                                      hal::TimeUs elapsed_us) noexcept {
  if (m.hold) return {};  // the gateway holds the measured position and ignores q*, dq*, tau
  const bool step = prev != nullptr && !prev->hold;
  return check_joints(l, m.q, m.dq, &m.tau, step ? &prev->q : nullptr, seconds(elapsed_us + l.step_slack_us),
                      l.command_step_allowance);
}

PlausibilityFinding check_base_command(const PhysicalLimits& l, const BaseCommandMsg& m) noexcept {
  if (m.stop) return {};
  return check_twist(l, m.vx, m.vy, m.wz);
}

bool same_content(const ArmStateMsg& a, const ArmStateMsg& b) noexcept {
  return a.cmd_echo == b.cmd_echo && a.valid == b.valid && a.holding == b.holding && a.latched == b.latched &&
         a.q == b.q && a.dq == b.dq && a.tau == b.tau;
}
bool same_content(const BaseOdomMsg& a, const BaseOdomMsg& b) noexcept {
  return a.cmd_echo == b.cmd_echo && a.valid == b.valid && a.stopped == b.stopped && a.latched == b.latched &&
         a.x == b.x && a.y == b.y && a.yaw == b.yaw && a.vx == b.vx && a.vy == b.vy && a.wz == b.wz;
}
bool same_content(const ArmCommandMsg& a, const ArmCommandMsg& b) noexcept {
  return a.hold == b.hold && a.q == b.q && a.dq == b.dq && a.tau == b.tau;
}
bool same_content(const BaseCommandMsg& a, const BaseCommandMsg& b) noexcept {
  return a.stop == b.stop && a.vx == b.vx && a.vy == b.vy && a.wz == b.wz;
}

}  // namespace wbl::protocol
