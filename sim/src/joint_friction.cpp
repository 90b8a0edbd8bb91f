#include "wbl/sim/joint_friction.hpp"

#include <cmath>

namespace wbl::sim {

JointFriction JointFriction::gaz2019() noexcept {
  JointFriction f;
  f.phi1 << 0.54615, 0.87224, 0.64068, 1.2794, 0.83904, 0.30301, 0.56489;
  f.phi2 << 5.1181, 9.0657, 10.136, 5.5903, 8.3469, 17.133, 10.336;
  f.phi3 << 0.039533, 0.025882, -0.04607, 0.036194, 0.026226, -0.021047, 0.0035526;
  return f;
}

bool JointFriction::valid() const noexcept {
  return phi1.allFinite() && phi2.allFinite() && phi3.allFinite() && viscous.allFinite() && (phi1.array() >= 0).all() &&
         (phi2.array() >= 0).all() && (viscous.array() >= 0).all();
}

ArmVec friction_at_rest(const JointFriction& f) noexcept {
  ArmVec r;
  for (int j = 0; j < kArmDof; ++j) r[j] = f.phi1[j] / (1.0 + std::exp(-f.phi2[j] * f.phi3[j]));
  return r;
}

void friction_torque(const JointFriction& f, const ArmVec& at_rest, const ArmVec& dq, ArmVec& tau_f) noexcept {
  for (int j = 0; j < kArmDof; ++j) {
    tau_f[j] = f.phi1[j] / (1.0 + std::exp(-f.phi2[j] * (dq[j] + f.phi3[j]))) - at_rest[j] + f.viscous[j] * dq[j];
  }
}

void friction_torque(const JointFriction& f, const ArmVec& dq, ArmVec& tau_f) noexcept {
  friction_torque(f, friction_at_rest(f), dq, tau_f);
}

}  // namespace wbl::sim
