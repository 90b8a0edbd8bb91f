#include "wbl/sim/arm_dynamics.hpp"

#include <algorithm>
#include <cmath>

#include "wbl/kinematics/panda.hpp"

namespace wbl::sim {
namespace panda = kinematics::panda;

ArmVec ArmDynamicsConfig::default_tau_max() noexcept { return Eigen::Map<const ArmVec>(panda::kTauMax.data()); }
ArmVec ArmDynamicsConfig::default_hold_kp() noexcept {
  ArmVec k;
  k << 600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0;
  return k;
}
ArmVec ArmDynamicsConfig::default_hold_kd() noexcept {
  ArmVec k;
  k << 50.0, 50.0, 50.0, 50.0, 30.0, 25.0, 15.0;
  return k;
}

BaseMotion arm_base_motion(const kinematics::MountConfig& mount, const BaseVec& pose, const BaseVec& rates,
                           const BaseVec& accelerations) noexcept {
  const double c = std::cos(pose[2]), s = std::sin(pose[2]);
  const double rx = c * mount.x - s * mount.y, ry = s * mount.x + c * mount.y;  // R's origin from B's, W axes
  const double w = rates[2], dw = accelerations[2];
  // Velocity and classical acceleration of R's origin (a rigid-body point of the base), W axes.
  const Vec3 v_w(rates[0] - w * ry, rates[1] + w * rx, 0.0);
  const Vec3 a_w(accelerations[0] - dw * ry - w * w * rx, accelerations[1] + dw * rx - w * w * ry, 0.0);
  Mat3 w_to_r;  // R's axes are B's: rotation by -yaw
  w_to_r << c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0;
  const Vec3 omega(0.0, 0.0, w);
  const Vec3 v = w_to_r * v_w;
  BaseMotion m;
  m.velocity.head<3>() = omega;
  m.velocity.tail<3>() = v;
  // Spatial acceleration (Featherstone RBDA §2.11): [domega/dt; a_origin - omega x v_origin].
  m.acceleration.head<3>() = Vec3(0.0, 0.0, dw);
  m.acceleration.tail<3>() = w_to_r * a_w - omega.cross(v);
  return m;
}

Status ArmDynamicsConfig::validate() const noexcept {
  const dynamics::BodyMass& h = hand;
  if (!(std::isfinite(h.mass) && h.mass >= 0.0 && h.mass <= 5.0 && h.com.allFinite() && h.com.norm() <= 0.5)) {
    return Status::kInvalidConfig;
  }
  if (!ok(payload.validate()) || !friction.valid()) return Status::kInvalidConfig;
  if (!tau_max.allFinite() || (tau_max.array() <= 0.0).any()) return Status::kInvalidConfig;
  if (!hold_kp.allFinite() || !hold_kd.allFinite() || (hold_kp.array() < 0.0).any() || (hold_kd.array() < 0.0).any()) {
    return Status::kInvalidConfig;
  }
  if (!(std::isfinite(gravity) && gravity >= 0.0 && gravity <= 20.0)) return Status::kInvalidConfig;
  if (substeps < 1 || substeps > 64) return Status::kInvalidConfig;
  return Status::kOk;
}

Status ArmDynamics::configure(const ArmDynamicsConfig& cfg) noexcept {
  if (!ok(cfg.validate())) return Status::kInvalidConfig;
  cfg_ = cfg;
  const RigidBodyInertia hand = franka_hand(cfg.hand);
  without_payload_ = panda_chain(flange_load(hand, nullptr));
  with_payload_ = panda_chain(flange_load(hand, &cfg.payload));
  friction_at_rest_ = friction_at_rest(cfg.friction);
  q_min_ = Eigen::Map<const ArmVec>(panda::kQMin.data());
  q_max_ = Eigen::Map<const ArmVec>(panda::kQMax.data());
  configured_ = true;
  return reset(q_, ArmVec::Zero());
}

Status ArmDynamics::reset(const ArmVec& q, const ArmVec& dq) noexcept {
  if (!q.allFinite() || !dq.allFinite()) return Status::kInvalidArgument;
  q_ = q;
  dq_ = dq;
  ddq_.setZero();
  q_hold_ = q;
  holding_ = false;
  payload_attached_ = false;
  tau_applied_.setZero();
  tau_friction_.setZero();
  events_ = ArmDynamicsEvents{};
  return Status::kOk;
}

void ArmDynamics::set_payload_attached(bool attached) noexcept { payload_attached_ = attached; }

void ArmDynamics::step(const ArmVec& tau, bool hold, const BaseMotion& base, double dt) noexcept {
  events_ = ArmDynamicsEvents{};
  if (!configured_) return;
  if (hold && !holding_) q_hold_ = q_;
  holding_ = hold;
  const ChainModel& m = model();
  const Vec3 g(0.0, 0.0, -cfg_.gravity);
  const BaseMotion still{};
  const BaseMotion& bm = cfg_.base_coupling ? base : still;
  const double h = dt / double(cfg_.substeps);
  for (int s = 0; s < cfg_.substeps; ++s) {
    ArmVec motor;
    if (holding_) {
      // The robot's own hold: PD to the latched pose plus its exact gravity (the plant's model, payload included).
      ArmVec grav;
      inverse_dynamics(m, q_, ArmVec::Zero(), ArmVec::Zero(), BaseMotion{}, g, ws_, grav);
      motor = cfg_.hold_kp.cwiseProduct(q_hold_ - q_) - cfg_.hold_kd.cwiseProduct(dq_) + grav;
    } else {
      motor = tau;
    }
    const ArmVec clamped = motor.cwiseMax(-cfg_.tau_max).cwiseMin(cfg_.tau_max);
    events_.torque_saturated = events_.torque_saturated || (clamped.array() != motor.array()).any();
    tau_applied_ = clamped;
    friction_torque(cfg_.friction, friction_at_rest_, dq_, tau_friction_);
    forward_dynamics(m, q_, dq_, clamped - tau_friction_, bm, g, ws_, ddq_);
    dq_ += h * ddq_;
    q_ += h * dq_;
    if (cfg_.position_limits) stop_at_limits(m);
  }
}

void ArmDynamics::stop_at_limits(const ChainModel& m) noexcept {
  // A joint that passed its limit is put back on it and its velocity into the stop is removed by a plastic impact at
  // the stop: the joint impulse lambda e_j changes the velocities by M^-1 e_j lambda (all joints, through the inertia
  // coupling), with lambda such that dq_j becomes 0. This never adds kinetic energy (zeroing dq_j alone can).
  // M^-1 e_j is the ABA's answer to a unit torque at rest without gravity. A second pass catches a joint that an
  // impulse at another stop pushed back into its own; what is left after that is zeroed.
  for (int pass = 0; pass < 3; ++pass) {
    bool any = false;
    for (int j = 0; j < kArmDof; ++j) {
      const bool above = q_[j] >= q_max_[j] && dq_[j] > 0.0;
      const bool below = q_[j] <= q_min_[j] && dq_[j] < 0.0;
      if (q_[j] > q_max_[j]) q_[j] = q_max_[j];
      if (q_[j] < q_min_[j]) q_[j] = q_min_[j];
      if (!above && !below) continue;
      events_.position_stop = true;
      any = true;
      if (pass == 2) {
        dq_[j] = 0.0;
        continue;
      }
      ArmVec unit = ArmVec::Zero(), response;
      unit[j] = 1.0;
      forward_dynamics(m, q_, ArmVec::Zero(), unit, BaseMotion{}, Vec3::Zero(), ws_, response);
      dq_ -= response * (dq_[j] / response[j]);
      dq_[j] = 0.0;  // exactly (the line above gives it up to rounding)
    }
    if (!any) break;
  }
}

double ArmDynamics::energy() noexcept {
  const ChainModel& m = model();
  return kinetic_energy(m, q_, dq_, ws_) + potential_energy(m, q_, Vec3(0.0, 0.0, -cfg_.gravity));
}

}  // namespace wbl::sim
