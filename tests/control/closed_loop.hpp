#pragma once
/// @file closed_loop.hpp
/// Test harness: a velocity-perfect kinematic plant for the controller. Each tick the test builds the HAL state from
/// the plant, calls Controller::step(), and integrates dq* itself (q += dq* dt): base pose from the world-frame rates,
/// arm joints directly. Measured velocities are the last command.
#include <cmath>

#include "wbl/control/controller.hpp"
#include "wbl/kinematics/whole_body.hpp"

namespace wbl::test {

struct KinematicPlant {
  JointVec q = JointVec::Zero();   ///< [x, y, yaw, q1..q7]
  JointVec dq = JointVec::Zero();  ///< world-frame base rates, arm rates
  hal::TimeUs now = 0;

  [[nodiscard]] hal::BaseState base_state() const {
    hal::BaseState b{};
    b.timestamp = now;
    b.x = q[0];
    b.y = q[1];
    b.yaw = q[2];
    const BaseVec twist = kinematics::base_twist_from_rates(q[2], dq.head<kBaseDof>());
    b.vx = twist[0];
    b.vy = twist[1];
    b.wz = twist[2];
    b.valid = 1;
    return b;
  }
  [[nodiscard]] hal::ArmState arm_state() const {
    hal::ArmState a{};
    a.timestamp = now;
    for (int i = 0; i < kArmDof; ++i) {
      a.q[static_cast<std::size_t>(i)] = q[kBaseDof + i];
      a.dq[static_cast<std::size_t>(i)] = dq[kBaseDof + i];
      a.tau[static_cast<std::size_t>(i)] = 0.0;
    }
    a.valid = 1;
    return a;
  }
  [[nodiscard]] control::ControllerInput input(const ReferenceSample& ref) const {
    control::ControllerInput in;
    in.now = now;
    in.base = base_state();
    in.arm = arm_state();
    in.reference = ref;
    return in;
  }
  void apply(const control::ControllerOutput& out, double dt) {
    dq = out.dq;
    q += dq * dt;
    now += static_cast<hal::TimeUs>(std::llround(dt * 1e6));
  }
};

/// A reference that holds still: EE at `ee` (velocity 0), base pose `base`.
inline ReferenceSample static_reference(const Vec3& ee, const BaseVec& base) {
  ReferenceSample r;
  r.ee_position = ee;
  r.ee_velocity.setZero();
  r.base_pose = base;
  return r;
}

/// Default start: base at the origin, arm in the ready pose.
inline JointVec start_configuration() {
  JointVec q;
  q << 0.0, 0.0, 0.0, control::ControllerConfig::ready_posture();
  return q;
}

/// EE pose at q with the default mount/tip.
inline kinematics::Pose ee_pose(const JointVec& q, const control::ControllerConfig& c = {}) {
  kinematics::Pose p;
  kinematics::pose(c.mount, q, c.ee_tip, p);
  return p;
}

/// A configured and reset controller on a kinematic plant at `q0`; tick() runs one step and integrates the plant.
struct ClosedLoop {
  explicit ClosedLoop(const control::ControllerConfig& cfg = {}, const JointVec& q0 = start_configuration()) {
    configured = ctrl.configure(cfg);
    plant.q = q0;
    reset = ctrl.reset(plant.base_state(), plant.arm_state());
  }
  Status tick(const ReferenceSample& ref) {
    const Status s = ctrl.step(plant.input(ref), out);
    plant.apply(out, ctrl.config().dt);
    return s;
  }
  control::Controller ctrl;
  KinematicPlant plant;
  control::ControllerOutput out;
  Status configured = Status::kNotInitialized;  ///< what configure() returned
  Status reset = Status::kNotInitialized;       ///< what reset() returned
};

}  // namespace wbl::test
