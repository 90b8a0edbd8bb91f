#include "wbl/dynamics/panda_gravity.hpp"

#include <cmath>

#include "wbl/index.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"

namespace wbl::dynamics {
namespace {

bool body_ok(const BodyMass& b, double max_mass) noexcept {
  return std::isfinite(b.mass) && b.mass >= 0.0 && b.mass <= max_mass && b.com.allFinite() && b.com.norm() <= 1.0;
}

}  // namespace

Status validate(const GravityModel& model) noexcept {
  for (const BodyMass& b : model.links) {
    if (!body_ok(b, 50.0)) return Status::kInvalidConfig;
  }
  if (!body_ok(model.load, 10.0)) return Status::kInvalidConfig;
  if (!std::isfinite(model.gravity) || model.gravity <= 0.0 || model.gravity > 20.0) return Status::kInvalidConfig;
  return Status::kOk;
}

void gravity_torque(const GravityModel& model, const ArmVec& q_arm, ArmVec& tau) noexcept {
  kinematics::ArmFrames frames;
  kinematics::arm_frames(q_arm, frames);
  gravity_torque(model, frames, tau);
}

void gravity_torque(const GravityModel& model, const kinematics::ArmFrames& frames, ArmVec& tau) noexcept {
  // V = g * sum_i m_i c_i,z  =>  tau_j = dV/dq_j = g * [z_j x (S_j - M_j p_j)]_z, with M_j, S_j the mass and first
  // mass moment of everything outboard of joint j (links j..7 and the load), accumulated from the tip inward.
  const kinematics::Pose& flange = frames[kArmDof];
  double mass = model.load.mass;
  Vec3 moment = model.load.mass * (flange.position + flange.rotation * model.load.com);
  for (int j = kArmDof - 1; j >= 0; --j) {
    const kinematics::Pose& f = frames[to_index(j)];
    const BodyMass& link = model.links[to_index(j)];
    mass += link.mass;
    moment += link.mass * (f.position + f.rotation * link.com);
    const Vec3 r = moment - mass * f.position;
    const Vec3 z = f.rotation.col(2);
    tau.coeffRef(j) = model.gravity * (z.coeff(0) * r.coeff(1) - z.coeff(1) * r.coeff(0));
  }
}

}  // namespace wbl::dynamics
