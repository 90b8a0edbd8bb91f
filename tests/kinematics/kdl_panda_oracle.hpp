#pragma once
/// @file kdl_panda_oracle.hpp
/// Test oracle: the mobile Panda as an Orocos KDL chain (KDL 1.5.1, Debian liborocos-kdl-dev), built from the raw
/// DH numbers of Franka FCI docs with KDL's own frame algebra (Frame::DH_Craig1989 etc.), independent of the
/// firmware implementation.
///
/// MDH mapping (Orocos KDL Frame::DH_Craig1989 pitfall): KDL applies a segment's joint motion *before* its f_tip,
/// while Craig's
/// MDH row applies RotX(alpha_{i-1}) TransX(a_{i-1}) *before* RotZ(theta_i). So each MDH row i becomes two segments:
/// a fixed segment with f_tip = DH_Craig1989(a_{i-1}, alpha_{i-1}, 0, 0) = RotX(alpha) TransX(a), then a RotZ joint
/// segment with f_tip = TransZ(d_i). The joint segment's tip is then exactly MDH frame i (so link inertias given in
/// MDH frames, e.g. Gaz et al. 2019, attach to it unchanged).
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>

#include <array>
#include <cmath>

namespace wbl::test {

struct KdlDhRow {
  double a, alpha, d;
};

// Franka FCI docs, typed in again on purpose (not taken from firmware tables).
inline const std::array<KdlDhRow, 7> kKdlPandaDh{{{0.0, 0.0, 0.333},
                                                  {0.0, -M_PI / 2, 0.0},
                                                  {0.0, M_PI / 2, 0.316},
                                                  {0.0825, M_PI / 2, 0.0},
                                                  {-0.0825, -M_PI / 2, 0.384},
                                                  {0.0, M_PI / 2, 0.0},
                                                  {0.088, M_PI / 2, 0.0}}};

enum class KdlTip { kFlange, kHandTcp };

/// Appends the Panda (link0 -> tip) to `chain`. `inertias`, if given, are the 7 link inertias (MDH frames) and
/// `tool_inertia` the load attached to the flange frame.
inline void append_kdl_panda(KDL::Chain& chain, KdlTip tip, const KDL::RigidBodyInertia* inertias = nullptr,
                             const KDL::RigidBodyInertia* tool_inertia = nullptr) {
  for (int i = 0; i < 7; ++i) {
    const KdlDhRow& r = kKdlPandaDh[static_cast<std::size_t>(i)];
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame::DH_Craig1989(r.a, r.alpha, 0.0, 0.0)));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(0.0, 0.0, r.d)),
                                  inertias ? inertias[i] : KDL::RigidBodyInertia::Zero()));
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame(KDL::Vector(0.0, 0.0, 0.107)),
                                tool_inertia ? *tool_inertia : KDL::RigidBodyInertia::Zero()));
  if (tip == KdlTip::kHandTcp) {
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame(KDL::Rotation::RotZ(-M_PI / 4))));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame(KDL::Vector(0.0, 0.0, 0.1034))));
  }
}

/// Whole body: prismatic x, prismatic y, revolute z (world), fixed mount, then the arm. 10 joints, in the order
/// [x, y, yaw, q1..q7].
inline KDL::Chain make_kdl_whole_body(double mount_x, double mount_y, double mount_z, KdlTip tip) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::TransX)));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::TransY)));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ)));
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame(KDL::Vector(mount_x, mount_y, mount_z))));
  append_kdl_panda(chain, tip);
  return chain;
}

}  // namespace wbl::test
