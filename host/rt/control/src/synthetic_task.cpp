#include "wbl/rt/synthetic_task.hpp"

#include <cmath>

#include "wbl/kinematics/panda.hpp"

namespace wbl::rt::synthetic {
namespace {

// Min-jerk blend 0 -> 1 over [0, 1].
double minjerk(double u) noexcept {
  u = u < 0 ? 0 : (u > 1 ? 1 : u);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

JointVec q_init() noexcept {
  JointVec q = JointVec::Zero();
  for (int i = 0; i < kArmDof; ++i) q(kBaseDof + i) = kinematics::panda::kQReady[static_cast<std::size_t>(i)];
  return q;
}

Vec3 ee_in_base() noexcept {
  kinematics::Pose p;
  kinematics::pose(kinematics::MountConfig{}, q_init(), kinematics::Tip::kHandTcp, p);
  return p.position;  // base at the origin: W == B
}

Eigen::Matrix<double, 7, 1> raw_state(double t) noexcept {  // [ee x y z, base x y yaw]
  const double u = minjerk(t / kDuration);
  const double bx = 2.8 * u, by = 0.45 * u, yaw = 0.9 * u;
  const Vec3 off = ee_in_base();
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix<double, 7, 1> x;
  x(0) = bx + c * off.x() - s * off.y();
  x(1) = by + s * off.x() + c * off.y();
  x(2) = off.z() + 0.05 * std::sin(2.0 * 3.141592653589793 * t / kDuration);
  x(3) = bx;
  x(4) = by;
  x(5) = yaw;
  x(6) = 0;
  return x;
}

}  // namespace

Vec3 initial_ee() noexcept { return ee_in_base(); }

TkmpOutput task_state(double t) noexcept {
  t = t < 0 ? 0 : (t > kDuration ? kDuration : t);
  constexpr double h = 1e-4;
  const auto x = raw_state(t);
  const auto xp = raw_state(t + h), xm = raw_state(t - h);
  TkmpOutput out;
  for (int i = 0; i < 3; ++i) {
    out(tkmp_index::kPos + i) = x(i);
    out(tkmp_index::kVel + i) = (xp(i) - xm(i)) / (2 * h);
    out(tkmp_index::kBase + i) = x(3 + i);
  }
  return out;
}

void make_tkmp_reference(kmp::TkmpReference& out) noexcept {
  out.count = kPoints;
  for (int n = 0; n < kPoints; ++n) {
    const double t = kDuration * n / (kPoints - 1);
    auto& p = out.points[static_cast<std::size_t>(n)];
    p.s(0) = t;
    p.mu = task_state(t);
    p.sigma = TkmpCov::Zero();
    for (int i = 0; i < 3; ++i) {
      // GMR-like: position/velocity correlated, base independent; variances ~ (1 cm)^2, (3 cm/s)^2, (1 cm)^2.
      p.sigma(tkmp_index::kPos + i, tkmp_index::kPos + i) = 1e-4;
      p.sigma(tkmp_index::kVel + i, tkmp_index::kVel + i) = 9e-4;
      p.sigma(tkmp_index::kPos + i, tkmp_index::kVel + i) = 1e-4;
      p.sigma(tkmp_index::kVel + i, tkmp_index::kPos + i) = 1e-4;
      p.sigma(tkmp_index::kBase + i, tkmp_index::kBase + i) = 1e-4;
    }
  }
}

void make_mkmp_reference(kmp::MkmpReference& out) noexcept {
  out.count = kPoints;
  for (int n = 0; n < kPoints; ++n) {
    const double t = kDuration * n / (kPoints - 1);
    const TkmpOutput x = task_state(t);
    auto& p = out.points[static_cast<std::size_t>(n)];
    p.s = x.segment<3>(tkmp_index::kPos);
    p.mu = x.segment<3>(tkmp_index::kBase);
    p.sigma = Mat3::Identity() * 1e-4;
  }
}

kmp::KmpConfig tkmp_config() noexcept {
  kmp::KmpConfig c;
  c.hyper.length_scale = 1.0;  // [s] ~4 reference points per length scale
  c.hyper.lambda1 = 1.0;
  c.hyper.lambda2 = 1.0;
  return c;
}

kmp::KmpConfig mkmp_config() noexcept {
  kmp::KmpConfig c;
  c.hyper.length_scale = 0.2;  // [m]
  c.hyper.lambda1 = 1.0;
  c.hyper.lambda2 = 1.0;
  return c;
}

void make_model_image(model::ModelImage& out) noexcept {
  out = model::ModelImage{};
  out.tkmp_hyper = tkmp_config().hyper;
  out.mkmp_hyper = mkmp_config().hyper;
  make_tkmp_reference(out.tkmp);
  make_mkmp_reference(out.mkmp);
  constexpr double kPick = 18.0;
  const TkmpOutput at_pick = task_state(kPick);
  out.task.t_pick = kPick;
  out.task.t_place = 24.0;
  out.task.duration = kDuration;
  out.task.pick_position = at_pick.segment<3>(tkmp_index::kPos);
  out.task.place_position = task_state(24.0).segment<3>(tkmp_index::kPos);
  out.task.contact_velocity = at_pick.segment<3>(tkmp_index::kVel);
  out.task.base_at_pick = at_pick.segment<3>(tkmp_index::kBase);
  out.task.demo_count = 1;
  out.task.gmm_components = 1;
}

skill::SkillConfig skill_config() noexcept {
  skill::SkillConfig c;
  c.grasp = false;
  c.obstacles = world::ObstacleMap{};
  return c;
}

Plant::Plant() noexcept {
  base_io_.p = this;
  arm_io_.p = this;
  base_state.valid = 1;
  arm_state.valid = 1;
  for (int i = 0; i < kArmDof; ++i) {
    arm_state.q[static_cast<std::size_t>(i)] = kinematics::panda::kQReady[static_cast<std::size_t>(i)];
  }
}

void Plant::step(double dt) noexcept {
  now_us += static_cast<hal::TimeUs>(std::llround(dt * 1e6));
  if (!base_cmd.stop) {
    const double c = std::cos(base_state.yaw), s = std::sin(base_state.yaw);
    base_state.x += (c * base_cmd.vx - s * base_cmd.vy) * dt;
    base_state.y += (s * base_cmd.vx + c * base_cmd.vy) * dt;
    base_state.yaw += base_cmd.wz * dt;
    base_state.vx = base_cmd.vx;
    base_state.vy = base_cmd.vy;
    base_state.wz = base_cmd.wz;
  } else {
    base_state.vx = base_state.vy = base_state.wz = 0;
  }
  if (!arm_cmd.hold && arm_writes > 0) {
    arm_state.q = arm_cmd.q;
    arm_state.dq = arm_cmd.dq;
  } else {
    arm_state.dq.fill(0.0);
  }
  base_state.timestamp = arm_state.timestamp = now_us;
}

}  // namespace wbl::rt::synthetic
