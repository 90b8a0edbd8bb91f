#include "wbl/kinematics/whole_body.hpp"

#include <cmath>

#include "wbl/index.hpp"
#include "wbl/kinematics/panda.hpp"

namespace wbl::kinematics {
namespace {

// Local transform of one MDH row: rotation RotX(alpha) * RotZ(theta), translation (a, -sin(alpha) d, cos(alpha) d).
// Written out because alpha's cos/sin are exact table entries (0, +-1): this avoids cos(pi/2) = 6e-17 residues.
inline void mdh_step(const panda::MdhRow& row, double theta, Pose& frame) noexcept {
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  const double ca = row.cos_alpha;
  const double sa = row.sin_alpha;
  Mat3 local;
  local << ct, -st, 0.0,      //
      ca * st, ca * ct, -sa,  //
      sa * st, sa * ct, ca;
  const Vec3 offset(row.a, -sa * row.d, ca * row.d);
  frame.position += frame.rotation * offset;
  frame.rotation = (frame.rotation * local).eval();
}

inline void flange_from_link7(const Pose& link7, Pose& flange) noexcept {
  flange.rotation = link7.rotation;
  flange.position = link7.position + link7.rotation.col(2) * panda::kFlangeD;
}

// cos/sin of the hand yaw (-pi/4), exact to the last bit of the double nearest to sqrt(2)/2.
constexpr double kHandCos = 0.70710678118654752440;
constexpr double kHandSin = -0.70710678118654752440;
static_assert(panda::kHandYaw == -panda::kPi / 4, "kHandCos/kHandSin assume a -pi/4 hand yaw");

inline void tcp_from_flange(const Pose& flange, Pose& tcp) noexcept {
  Mat3 rz;
  rz << kHandCos, -kHandSin, 0.0, kHandSin, kHandCos, 0.0, 0.0, 0.0, 1.0;
  tcp.rotation = flange.rotation * rz;
  tcp.position = flange.position + flange.rotation.col(2) * panda::kHandTcpZ;
}

inline bool finite_within(double v, double bound) noexcept { return std::isfinite(v) && std::fabs(v) <= bound; }

}  // namespace

Status validate(const MountConfig& mount) noexcept {
  constexpr double kBound = 5.0;  // [m] anything beyond is a unit or sign mistake, not a robot
  if (!finite_within(mount.x, kBound) || !finite_within(mount.y, kBound) || !finite_within(mount.z, kBound)) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

void arm_frames(const ArmVec& q_arm, ArmFrames& frames) noexcept {
  Pose frame;  // R itself
  for (int i = 0; i < kArmDof; ++i) {
    mdh_step(panda::kMdh[to_index(i)], q_arm.coeff(i), frame);
    frames[to_index(i)] = frame;
  }
  flange_from_link7(frames[kArmDof - 1], frames[kArmDof]);
  tcp_from_flange(frames[kArmDof], frames[kArmDof + 1]);
}

void arm_pose(const ArmVec& q_arm, Tip tip, Pose& tip_in_r) noexcept {
  Pose frame;
  for (int i = 0; i < kArmDof; ++i) {
    mdh_step(panda::kMdh[to_index(i)], q_arm.coeff(i), frame);
  }
  Pose flange;
  flange_from_link7(frame, flange);
  if (tip == Tip::kFlange) {
    tip_in_r = flange;
  } else {
    tcp_from_flange(flange, tip_in_r);
  }
}

namespace {
void arm_pose_jacobian_frames(const ArmVec& q_arm, Tip tip, Pose& tip_in_r, ArmJacobian& jac_r,
                              ArmFrames& frames) noexcept {
  arm_frames(q_arm, frames);
  tip_in_r = (tip == Tip::kFlange) ? frames[kArmDof] : frames[kArmDof + 1];
  // Joint i turns about z_i of MDH frame i through that frame's origin: column = [z_i x (p_tip - p_i); z_i].
  for (int i = 0; i < kArmDof; ++i) {
    const Pose& f = frames[to_index(i)];
    const Vec3 z = f.rotation.col(2);
    jac_r.col(i).head<3>() = z.cross(tip_in_r.position - f.position);
    jac_r.col(i).tail<3>() = z;
  }
}
}  // namespace

void arm_pose_jacobian(const ArmVec& q_arm, Tip tip, Pose& tip_in_r, ArmJacobian& jac_r) noexcept {
  ArmFrames frames;
  arm_pose_jacobian_frames(q_arm, tip, tip_in_r, jac_r, frames);
}

void arm_base_pose(const MountConfig& mount, const BaseVec& q_base, Pose& r_in_w) noexcept {
  const double c = std::cos(q_base.coeff(2));
  const double s = std::sin(q_base.coeff(2));
  r_in_w.rotation << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  r_in_w.position << q_base.coeff(0) + c * mount.x - s * mount.y, q_base.coeff(1) + s * mount.x + c * mount.y, mount.z;
}

void pose(const MountConfig& mount, const JointVec& q, Tip tip, Pose& tip_in_w) noexcept {
  Pose r_in_w;
  arm_base_pose(mount, q.head<kBaseDof>(), r_in_w);
  Pose tip_in_r;
  arm_pose(q.tail<kArmDof>(), tip, tip_in_r);
  tip_in_w.rotation = r_in_w.rotation * tip_in_r.rotation;
  tip_in_w.position = r_in_w.position + r_in_w.rotation * tip_in_r.position;
}

void pose_jacobian(const MountConfig& mount, const JointVec& q, Tip tip, Pose& tip_in_w,
                   WholeBodyJacobian& jac_w) noexcept {
  ArmFrames frames;
  pose_jacobian(mount, q, tip, tip_in_w, jac_w, frames);
}

void pose_jacobian(const MountConfig& mount, const JointVec& q, Tip tip, Pose& tip_in_w, WholeBodyJacobian& jac_w,
                   ArmFrames& arm_frames_r) noexcept {
  Pose r_in_w;
  arm_base_pose(mount, q.head<kBaseDof>(), r_in_w);
  Pose tip_in_r;
  ArmJacobian jac_r;
  arm_pose_jacobian_frames(q.tail<kArmDof>(), tip, tip_in_r, jac_r, arm_frames_r);
  tip_in_w.rotation = r_in_w.rotation * tip_in_r.rotation;
  tip_in_w.position = r_in_w.position + r_in_w.rotation * tip_in_r.position;

  // Base columns: translation along world x and y; yaw about world z through the base origin (x, y, 0).
  jac_w.setZero();
  jac_w.coeffRef(0, 0) = 1.0;
  jac_w.coeffRef(1, 1) = 1.0;
  jac_w.coeffRef(0, 2) = -(tip_in_w.position.coeff(1) - q.coeff(1));  // z x r = (-r_y, r_x, 0)
  jac_w.coeffRef(1, 2) = tip_in_w.position.coeff(0) - q.coeff(0);
  jac_w.coeffRef(5, 2) = 1.0;
  // Arm columns: R's axes are the base axes, so both halves rotate by Rz(yaw) into W.
  jac_w.block<3, kArmDof>(0, kBaseDof).noalias() = r_in_w.rotation * jac_r.topRows<3>();
  jac_w.block<3, kArmDof>(3, kBaseDof).noalias() = r_in_w.rotation * jac_r.bottomRows<3>();
}

BaseVec base_rates_from_twist(double yaw, const BaseVec& twist_b) noexcept {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return BaseVec(c * twist_b.coeff(0) - s * twist_b.coeff(1), s * twist_b.coeff(0) + c * twist_b.coeff(1),
                 twist_b.coeff(2));
}

BaseVec base_twist_from_rates(double yaw, const BaseVec& rates_w) noexcept {
  const double c = std::cos(yaw);
  const double s = std::sin(yaw);
  return BaseVec(c * rates_w.coeff(0) + s * rates_w.coeff(1), -s * rates_w.coeff(0) + c * rates_w.coeff(1),
                 rates_w.coeff(2));
}

}  // namespace wbl::kinematics
