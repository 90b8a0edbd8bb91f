#include "wbl/sim/run/row_writer.hpp"

#include <cmath>

namespace wbl::sim::run {
namespace {

/// ControllerFaults as the log's ctrl_faults bits, bit i = v[i]; the names in this order are log_mcap.cpp's
/// kControllerFaultNames. New flags are appended, so a bit keeps its meaning across releases.
std::uint32_t fault_bits(const control::ControllerFaults& f) {
  std::uint32_t b = 0;
  const bool v[] = {f.not_ready,       f.state_invalid,       f.state_non_finite, f.reference_non_finite,
                    f.hqp_failed,      f.limits_conflict,     f.hqp_iteration_limit, f.resynchronized,
                    f.torque_saturated, f.eigen_assert,       f.obstacle_braking_short,
                    f.reference_outside_workspace};
  constexpr int kBits = static_cast<int>(sizeof v / sizeof v[0]);
  static_assert(kBits <= 32, "ctrl_faults is a 32-bit field");
  for (int i = 0; i < kBits; ++i) b |= v[i] ? (1u << i) : 0u;
  return b;
}

/// EE position p (W) expressed in the arm frame R of base pose `base` (R = B shifted by the mount, axes parallel).
Vec3 in_arm_frame(const Vec3& p, const BaseVec& base, const kinematics::MountConfig& m) {
  const double c = std::cos(base[2]), s = std::sin(base[2]);
  const double dx = p[0] - base[0], dy = p[1] - base[1];
  return Vec3(c * dx + s * dy - m.x, -s * dx + c * dy - m.y, p[2] - m.z);
}

}  // namespace

PlantView measured_view(const kinematics::MountConfig& mount, const skill::SkillInput& in, const Vec3& object,
                        std::uint32_t object_sequence, bool holding) noexcept {
  PlantView v;
  JointVec q, dq;
  q << in.base.x, in.base.y, in.base.yaw, Eigen::Map<const ArmVec>(in.arm.q.data());
  v.base_pose = q.head<kBaseDof>();
  v.base_rates = kinematics::base_rates_from_twist(in.base.yaw, BaseVec(in.base.vx, in.base.vy, in.base.wz));
  dq << v.base_rates, Eigen::Map<const ArmVec>(in.arm.dq.data());
  kinematics::Pose pose;
  WholeBodyJacobian jac;
  kinematics::pose_jacobian(mount, q, kinematics::Tip::kHandTcp, pose, jac);
  v.ee = pose.position;
  v.ee_velocity = jac.topRows<3>() * dq;
  v.object = object;
  v.object_sequence = object_sequence;
  v.grasped = holding;
  v.clearance = std::nan("");
  return v;
}

void fill_row(TickRow& r, double t, const kinematics::MountConfig& mount, const skill::SkillInput& in,
              const skill::SkillOutput& out, const PlantView& p) noexcept {
  const control::ControllerOutput& co = out.control;
  const ReferenceSample& ref = out.reference;
  const Vec3 ee_r = in_arm_frame(p.ee, p.base_pose, mount);
  const Vec3 ref_r = in_arm_frame(ref.ee_position, ref.base_pose, mount);
  r[k_t] = t;
  r[k_tau] = out.tau;
  for (int i = 0; i < 3; ++i) {
    r[k_ref_px + i] = ref.ee_position[i];
    r[k_ref_vx + i] = ref.ee_velocity[i];
    r[k_ref_bx + i] = ref.base_pose[i];
    r[k_ee_px + i] = p.ee[i];
    r[k_ee_vx + i] = p.ee_velocity[i];
    r[k_ee_rx + i] = ee_r[i];
    r[k_refr_x + i] = ref_r[i];
    r[k_base_x + i] = p.base_pose[i];
    r[k_base_dx + i] = p.base_rates[i];
    r[k_obj_x + i] = p.object[i];
  }
  r[k_cmd_vx] = out.base.vx;
  r[k_cmd_vy] = out.base.vy;
  r[k_cmd_wz] = out.base.wz;
  r[k_shaped_vx] = p.shaped_vx;
  r[k_shaped_vy] = p.shaped_vy;
  r[k_shaped_wz] = p.shaped_wz;
  for (int j = 0; j < kArmDof; ++j) {
    const auto k = static_cast<std::size_t>(j);
    r[k_q1 + j] = in.arm.q[k];
    r[k_dq1 + j] = in.arm.dq[k];
    r[k_qc1 + j] = out.arm.q[k];
    r[k_dqc1 + j] = out.arm.dq[k];
    r[k_tau1 + j] = out.arm.tau[k];
  }
  r[k_obj_grasped] = p.grasped ? 1.0 : 0.0;
  r[k_obj_seq] = double(p.object_sequence);
  r[k_goal_update] = out.goal_event && out.event.changed && ok(out.event.status) ? 1.0 : 0.0;
  r[k_goal_status] = out.goal_event ? double(static_cast<int>(out.event.status)) : 0.0;
  r[k_ctrl_mode] = double(static_cast<int>(co.mode));
  r[k_ctrl_faults] = double(fault_bits(co.faults));
  r[k_hqp_iters] = double(co.hqp_iterations);
  r[k_hqp_outcome] = double(static_cast<int>(co.hqp_outcome));
  r[k_shaper_faults] = double(p.shaper_faults);
  r[k_clearance] = p.clearance;
  r[k_touching] = 0.0;
  r[k_gripper] = out.arm.gripper != 0 ? 1.0 : 0.0;
  r[k_time_rate] = out.time_rate;
}

}  // namespace wbl::sim::run
