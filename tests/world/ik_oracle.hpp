#pragma once
// Test oracle: can the Panda put its hand TCP at a target with a given orientation, from a fixed base pose, with
// every joint inside its limits? Damped-least-squares IK (Wampler 1986; Nakamura & Hanafusa 1986) on the 6-D pose
// error with the project's own FK and Jacobian; a joint at a limit whose step points outward is locked (its column
// dropped) and the step recomputed, then joints are clamped into their limits; restarted from a fixed list of seeds
// (the ready pose turned toward the target, joint-7 variants, then seeded random postures).
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"

namespace wbl::test {

struct IkAnswer {
  bool reached = false;
  double position_error = 1e300;     ///< [m]
  double orientation_error = 1e300;  ///< [rad]
  ArmVec q = ArmVec::Zero();
  int seeds_tried = 0;
};

inline Vec3 rotation_error(const Mat3& desired, const Mat3& actual) {
  const Eigen::AngleAxisd aa(Mat3(desired * actual.transpose()));
  return aa.axis() * aa.angle();
}

/// Tolerances: 1 mm and 1 mrad at the end; iterations stop at 1e-9 m / rad.
inline IkAnswer solve_ik(const kinematics::MountConfig& mount, const BaseVec& base, const Vec3& target_w,
                         const Mat3& rotation_w, int seeds = 12, std::uint64_t seed = 1) {
  namespace panda = kinematics::panda;
  kinematics::Pose r_in_w;
  kinematics::arm_base_pose(mount, base, r_in_w);
  const Vec3 p = r_in_w.rotation.transpose() * (target_w - r_in_w.position);  // target in R
  const Mat3 rd = r_in_w.rotation.transpose() * rotation_w;
  const ArmVec ready = Eigen::Map<const ArmVec>(panda::kQReady.data());
  const double bearing = std::atan2(p.y(), p.x());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  IkAnswer best;
  for (int s = 0; s < seeds; ++s) {
    ArmVec q = ready;
    q[0] = bearing;
    if (s == 1) q[6] = std::remainder(ready[6] + (std::atan2(rd(1, 0), rd(0, 0)) - bearing), 2 * M_PI);
    if (s == 2) q[6] = std::remainder(ready[6] - (std::atan2(rd(1, 0), rd(0, 0)) - bearing), 2 * M_PI);
    if (s >= 3) {
      for (int i = 0; i < kArmDof; ++i) q[i] = panda::kQMin[i] + u(rng) * (panda::kQMax[i] - panda::kQMin[i]);
    }
    for (int i = 0; i < kArmDof; ++i) q[i] = std::clamp(q[i], panda::kQMin[i], panda::kQMax[i]);
    double pe = 1e300, re = 1e300;
    for (int it = 0; it < 400; ++it) {
      kinematics::Pose tip;
      kinematics::ArmJacobian j;
      kinematics::arm_pose_jacobian(q, kinematics::Tip::kHandTcp, tip, j);
      Vec6 e;
      e.head<3>() = p - tip.position;
      e.tail<3>() = rotation_error(rd, tip.rotation);
      pe = e.head<3>().norm();
      re = e.tail<3>().norm();
      if (pe < 1e-9 && re < 1e-9) break;
      const double lambda = std::min(0.05, 10 * e.norm());  // damping fades near the solution (quadratic tail)
      ArmVec dq = ArmVec::Zero();
      for (int pass = 0; pass < kArmDof; ++pass) {
        const Mat6 a = j * j.transpose() + lambda * lambda * Mat6::Identity();
        dq = j.transpose() * a.ldlt().solve(e);
        bool locked = false;
        for (int i = 0; i < kArmDof; ++i) {
          const bool at_min = q[i] <= panda::kQMin[i] && dq[i] < 0, at_max = q[i] >= panda::kQMax[i] && dq[i] > 0;
          if ((at_min || at_max) && j.col(i).squaredNorm() > 0) {
            j.col(i).setZero();
            locked = true;
          }
        }
        if (!locked) break;
      }
      const double n = dq.norm();
      if (n > 0.3) dq *= 0.3 / n;
      q += dq;
      for (int i = 0; i < kArmDof; ++i) q[i] = std::clamp(q[i], panda::kQMin[i], panda::kQMax[i]);
    }
    best.seeds_tried = s + 1;
    if (pe < best.position_error) {
      best.position_error = pe;
      best.orientation_error = re;
      best.q = q;
    }
    if (pe < 1e-3 && re < 1e-3) {
      best.reached = true;
      best.position_error = pe;
      best.orientation_error = re;
      best.q = q;
      return best;
    }
  }
  return best;
}

inline bool within_limits(const ArmVec& q) {
  namespace panda = kinematics::panda;
  for (int i = 0; i < kArmDof; ++i) {
    if (q[i] < panda::kQMin[i] || q[i] > panda::kQMax[i]) return false;
  }
  return true;
}

}  // namespace wbl::test
