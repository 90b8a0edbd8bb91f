#include "wbl/sim/panda_inertial.hpp"

#include <cmath>

#include "wbl/kinematics/panda.hpp"

namespace wbl::sim {
namespace panda = kinematics::panda;

Status Payload::validate() const noexcept {
  if (!(std::isfinite(mass) && mass >= 0.0 && mass <= 3.0)) return Status::kInvalidConfig;
  if (!offset.allFinite() || offset.norm() > 0.5) return Status::kInvalidConfig;
  return Status::kOk;
}

RigidBodyInertia gaz_link(int i) noexcept {
  const auto k = static_cast<std::size_t>(i);
  const auto& in = kGazInertia[k];
  RigidBodyInertia b;
  b.mass = dynamics::kGazMass[k];
  b.com = Vec3(dynamics::kGazCom[k][0], dynamics::kGazCom[k][1], dynamics::kGazCom[k][2]);
  b.inertia_com << in[0], in[1], in[2], in[1], in[3], in[4], in[2], in[4], in[5];
  return b;
}

RigidBodyInertia franka_hand(const dynamics::BodyMass& hand) noexcept {
  RigidBodyInertia b;
  b.mass = hand.mass;
  b.com = hand.com;
  b.inertia_com = Vec3(kHandInertia[0], kHandInertia[1], kHandInertia[2]).asDiagonal();
  return b;
}

RigidBodyInertia flange_load(const RigidBodyInertia& hand, const Payload* payload) noexcept {
  if (payload == nullptr || payload->mass <= 0.0) return hand;
  RigidBodyInertia point;
  point.mass = payload->mass;
  point.com = payload->offset;
  return combine_inertia(hand, point);
}

ChainModel panda_chain(const RigidBodyInertia& load) noexcept {
  ChainModel m;
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const panda::MdhRow& r = panda::kMdh[k];
    // RotX(alpha) TransX(a) TransZ(d): rotation RotX(alpha), origin (a, 0, 0) + RotX(alpha) (0, 0, d).
    m.tree_rotation[k] << 1.0, 0.0, 0.0, 0.0, r.cos_alpha, -r.sin_alpha, 0.0, r.sin_alpha, r.cos_alpha;
    m.tree_position[k] = Vec3(r.a, -r.sin_alpha * r.d, r.cos_alpha * r.d);
    RigidBodyInertia body = gaz_link(i);
    if (i == kArmDof - 1) {
      // The flange is frame 7 shifted by kFlangeD along z, same axes.
      body = combine_inertia(body, transform_inertia(load, Mat3::Identity(), Vec3(0.0, 0.0, panda::kFlangeD)));
    }
    set_body(m, i, body);
  }
  return m;
}

}  // namespace wbl::sim
