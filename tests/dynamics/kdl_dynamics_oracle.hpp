#pragma once
/// @file kdl_dynamics_oracle.hpp
/// Test oracle: the Panda with its inertial parameters as an Orocos KDL chain (KDL 1.5.1, Debian liborocos-kdl-dev),
/// for ChainDynParam (mass matrix, Coriolis, gravity) and ChainIdSolver_RNE. The kinematic chain is the project's
/// KDL oracle (tests/kinematics/kdl_panda_oracle.hpp: each MDH joint segment's tip is MDH frame i). The inertias are
/// built from the raw parameter tables with KDL's own types and composition (KDL::RigidBodyInertia(m, c, Ic): Ic about
/// the centre of mass, stored about the segment's tip-frame origin; operator+ for the hand plus the payload), so
/// the plant's parameter assembly is checked too, not only its algorithms.
#include <kdl/chain.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>

#include "kdl_panda_oracle.hpp"
#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/sim/panda_inertial.hpp"

namespace wbl::test {

/// Link i (0..6) from the tables: row [xx, xy, xz, yy, yz, zz] -> KDL::RotationalInertia(xx, yy, zz, xy, xz, yz).
inline KDL::RigidBodyInertia kdl_gaz_link(int i) {
  const auto k = static_cast<std::size_t>(i);
  const auto& r = sim::kGazInertia[k];
  const auto& c = dynamics::kGazCom[k];
  return KDL::RigidBodyInertia(dynamics::kGazMass[k], KDL::Vector(c[0], c[1], c[2]),
                               KDL::RotationalInertia(r[0], r[3], r[5], r[1], r[2], r[4]));
}

/// The flange load: the Franka Hand, plus a point-mass payload if `payload_mass` > 0 (flange frame).
inline KDL::RigidBodyInertia kdl_flange_load(double payload_mass, const Vec3& payload_offset) {
  const dynamics::BodyMass hand = dynamics::GravityModel::hand_load();
  KDL::RigidBodyInertia load(hand.mass, KDL::Vector(hand.com.x(), hand.com.y(), hand.com.z()),
                             KDL::RotationalInertia(sim::kHandInertia[0], sim::kHandInertia[1], sim::kHandInertia[2]));
  if (payload_mass > 0.0) {
    load = load + KDL::RigidBodyInertia(payload_mass,
                                        KDL::Vector(payload_offset.x(), payload_offset.y(), payload_offset.z()));
  }
  return load;
}

/// Appends the Panda with inertias (link0 -> flange) to `chain`.
inline void append_kdl_panda_dynamics(KDL::Chain& chain, double payload_mass, const Vec3& payload_offset) {
  KDL::RigidBodyInertia links[7];
  for (int i = 0; i < 7; ++i) links[i] = kdl_gaz_link(i);
  const KDL::RigidBodyInertia load = kdl_flange_load(payload_mass, payload_offset);
  append_kdl_panda(chain, KdlTip::kFlange, links, &load);
}

/// The arm alone (fixed base, 7 joints).
inline KDL::Chain make_kdl_panda_dynamics(double payload_mass, const Vec3& payload_offset) {
  KDL::Chain chain;
  append_kdl_panda_dynamics(chain, payload_mass, payload_offset);
  return chain;
}

/// The mobile base (prismatic x, prismatic y, revolute z, massless) with the arm mounted at `mount`: 10 joints
/// [x, y, yaw, q1..q7].
inline KDL::Chain make_kdl_mobile_panda_dynamics(const Vec3& mount, double payload_mass, const Vec3& payload_offset) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::TransX)));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::TransY)));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ)));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame(KDL::Vector(mount.x(), mount.y(), mount.z()))));
  append_kdl_panda_dynamics(chain, payload_mass, payload_offset);
  return chain;
}

}  // namespace wbl::test
