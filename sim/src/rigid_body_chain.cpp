#include "wbl/sim/rigid_body_chain.hpp"

#include <cmath>

#include <Eigen/Geometry>

namespace wbl::sim {
namespace {

// Joint motion subspace S = e_z (angular), so S^T x = x[2] and S a = a e_2.
constexpr int kAxis = 2;

Mat3 skew(const Vec3& v) noexcept {
  Mat3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// m * RotZ(q): only the first two columns change.
Mat3 times_rot_z(const Mat3& m, double q) noexcept {
  const double c = std::cos(q), s = std::sin(q);
  Mat3 out;
  out.col(0) = c * m.col(0) + s * m.col(1);
  out.col(1) = c * m.col(1) - s * m.col(0);
  out.col(2) = m.col(2);
  return out;
}

/// Rotation of frame i in frame i-1: tree_rotation * RotZ(q).
Mat3 joint_rotation(const Mat3& tree, double q) noexcept { return times_rot_z(tree, q); }

// Plücker transform X = ^iX_{i-1} given by E (frame i-1 -> frame i coordinates) and r (frame i's origin in frame
// i-1 coordinates), RBDA eq. 2.24: X m = [E w; E (v - r x w)], X^T f = [E^T n + r x E^T f; E^T f].
Vec6 motion_to_child(const Mat3& e, const Vec3& r, const Vec6& m) noexcept {
  Vec6 out;
  const Vec3 w = m.head<3>();
  out.head<3>() = e * w;
  out.tail<3>() = e * (m.tail<3>() - r.cross(w));
  return out;
}

Vec6 force_to_parent(const Mat3& e, const Vec3& r, const Vec6& f) noexcept {
  Vec6 out;
  const Vec3 fp = e.transpose() * f.tail<3>();
  out.head<3>() = e.transpose() * f.head<3>() + r.cross(fp);
  out.tail<3>() = fp;
  return out;
}

/// e^T m e for 3x3 matrices (coefficient-wise products, inlined: these are the ABA's hot path).
Mat3 rotate_back(const Mat3& e, const Mat3& m) noexcept {
  const Mat3 t = e.transpose().lazyProduct(m);
  return t.lazyProduct(e);
}

/// m [r]x, column by column (col k of [r]x has at most two entries).
Mat3 times_skew(const Mat3& m, const Vec3& r) noexcept {
  Mat3 out;
  out.col(0) = r.z() * m.col(1) - r.y() * m.col(2);
  out.col(1) = r.x() * m.col(2) - r.z() * m.col(0);
  out.col(2) = r.y() * m.col(0) - r.x() * m.col(1);
  return out;
}

/// [r]x m, row by row.
Mat3 skew_times(const Vec3& r, const Mat3& m) noexcept {
  Mat3 out;
  out.row(0) = r.y() * m.row(2) - r.z() * m.row(1);
  out.row(1) = r.z() * m.row(0) - r.x() * m.row(2);
  out.row(2) = r.x() * m.row(1) - r.y() * m.row(0);
  return out;
}

/// X^T I X for a symmetric 6x6 inertia I = [[A, B], [B^T, C]] in frame i, in blocks: rotate to frame i-1's axes
/// (A' = E^T A E, ...), then move the reference point from r to the origin:
/// A'' = A' - B' rx + rx B'^T - rx C' rx (= A' - B' rx - (B' rx)^T - rx C' rx), B'' = B' + rx C', C'' = C'.
/// Added to `acc` (the parent's articulated inertia).
void add_inertia_to_parent(const Mat3& e, const Vec3& r, const Mat6& in, Mat6& acc) noexcept {
  const Mat3 a = rotate_back(e, in.topLeftCorner<3, 3>());
  const Mat3 b = rotate_back(e, in.topRightCorner<3, 3>());
  const Mat3 c = rotate_back(e, in.bottomRightCorner<3, 3>());
  const Mat3 rxc = skew_times(r, c);
  const Mat3 brx = times_skew(b, r);
  const Mat3 b_new = b + rxc;
  acc.topLeftCorner<3, 3>() += a - brx - brx.transpose() - times_skew(rxc, r);
  acc.topRightCorner<3, 3>() += b_new;
  acc.bottomLeftCorner<3, 3>() += b_new.transpose();
  acc.bottomRightCorner<3, 3>() += c;
}

/// Motion cross product v x (S qd) = [w x (0,0,qd); v x (0,0,qd)] (RBDA eq. 2.31 with m = S qd).
Vec6 cross_joint_rate(const Vec6& v, double qd) noexcept {
  Vec6 out;
  out << v[1] * qd, -v[0] * qd, 0.0, v[4] * qd, -v[3] * qd, 0.0;
  return out;
}

/// Force cross product v x* f = [w x n + v x f; w x f] (RBDA eq. 2.32).
Vec6 cross_force(const Vec6& v, const Vec6& f) noexcept {
  const Vec3 w = v.head<3>(), lin = v.tail<3>();
  Vec6 out;
  out.head<3>() = w.cross(f.head<3>()) + lin.cross(f.tail<3>());
  out.tail<3>() = w.cross(f.tail<3>());
  return out;
}

/// Forward pass shared by the algorithms: E_i and the link velocities.
void velocities(const ChainModel& model, const ArmVec& q, const ArmVec& dq, const Vec6& v0,
                ChainWorkspace& ws) noexcept {
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ws.rotation[k] = joint_rotation(model.tree_rotation[k], q[i]).transpose();
    Vec6 v = motion_to_child(ws.rotation[k], model.tree_position[k], i == 0 ? v0 : ws.velocity[k - 1]);
    v[kAxis] += dq[i];
    ws.velocity[k] = v;
  }
}

Vec6 base_acceleration_with_gravity(const BaseMotion& base, const Vec3& gravity) noexcept {
  // RBDA §5.3: gravity enters as a fictitious base acceleration a_0 = -a_g.
  Vec6 a0 = base.acceleration;
  a0.tail<3>() -= gravity;
  return a0;
}

}  // namespace

Mat6 spatial_inertia(const RigidBodyInertia& body) noexcept {
  // cx cx^T = |c|^2 1 - c c^T.
  const double m = body.mass;
  const Vec3& c = body.com;
  const Mat3 mcx = m * skew(c);
  Mat6 out;
  out.topLeftCorner<3, 3>() = body.inertia_com - m * c.lazyProduct(c.transpose());
  out.topLeftCorner<3, 3>().diagonal().array() += m * c.squaredNorm();
  out.topRightCorner<3, 3>() = mcx;
  out.bottomLeftCorner<3, 3>() = mcx.transpose();
  out.bottomRightCorner<3, 3>() = m * Mat3::Identity();
  return out;
}

RigidBodyInertia transform_inertia(const RigidBodyInertia& body, const Mat3& rotation, const Vec3& position) noexcept {
  RigidBodyInertia out;
  out.mass = body.mass;
  out.com = rotation * body.com + position;
  out.inertia_com = rotation * body.inertia_com * rotation.transpose();
  return out;
}

RigidBodyInertia combine_inertia(const RigidBodyInertia& a, const RigidBodyInertia& b) noexcept {
  RigidBodyInertia out;
  out.mass = a.mass + b.mass;
  if (out.mass <= 0.0) return out;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  // Parallel-axis theorem: each body's inertia about the common centre of mass.
  const Vec3 da = a.com - out.com, db = b.com - out.com;
  const Mat3 sa = skew(da), sb = skew(db);
  out.inertia_com = a.inertia_com + a.mass * sa * sa.transpose() + b.inertia_com + b.mass * sb * sb.transpose();
  return out;
}

void set_body(ChainModel& model, int link, const RigidBodyInertia& body) noexcept {
  const auto k = static_cast<std::size_t>(link);
  model.body[k] = body;
  model.inertia[k] = spatial_inertia(body);
}

void forward_dynamics(const ChainModel& model, const ArmVec& q, const ArmVec& dq, const ArmVec& tau,
                      const BaseMotion& base, const Vec3& gravity, ChainWorkspace& ws, ArmVec& ddq) noexcept {
  // RBDA Table 7.1 with every spatial quantity in frame R coordinates (not link coordinates): the articulated
  // inertias then pass to the parent without a coordinate transform (the costly step of the link-coordinate form);
  // instead each link's rigid-body inertia is moved to R once, and the joint axes S_i = [z_i; p_i x z_i] vary with q.
  // Since S_i is fixed in link i, dS_i/dt = v_i x S_i and the velocity-product term is still c_i = v_i x S_i dq_i.
  // Pass 1: link poses, joint axes, velocities, c_i, inertias and bias forces.
  Mat3 rot = Mat3::Identity();
  Vec3 pos = Vec3::Zero();
  Vec6 v = base.velocity;
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    pos += rot * model.tree_position[k];
    rot = times_rot_z(rot.lazyProduct(model.tree_rotation[k]), q[i]);
    Vec6& s_i = ws.axis[k];
    s_i.head<3>() = rot.col(2);
    s_i.tail<3>() = pos.cross(rot.col(2));
    const Vec6 v_joint = s_i * dq[i];
    v += v_joint;
    ws.velocity[k] = v;
    // c_i = v_i x (S_i dq_i), motion cross product (RBDA eq. 2.31).
    Vec6& c = ws.bias_acceleration[k];
    c.head<3>() = v.head<3>().cross(v_joint.head<3>());
    c.tail<3>() = v.head<3>().cross(v_joint.tail<3>()) + v.tail<3>().cross(v_joint.head<3>());
    const RigidBodyInertia& b = model.body[k];
    RigidBodyInertia in_r;
    in_r.mass = b.mass;
    in_r.com = pos + rot * b.com;
    in_r.inertia_com = rotate_back(rot.transpose(), b.inertia_com);
    ws.articulated[k] = spatial_inertia(in_r);
    ws.bias_force[k] = cross_force(v, ws.articulated[k] * v);
  }
  // Pass 2 (tip to base): articulated inertias and bias forces.
  for (int i = kArmDof - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec6 u_col = ws.articulated[k] * ws.axis[k];
    const double d_inv = 1.0 / ws.axis[k].dot(u_col);
    const double u = tau[i] - ws.axis[k].dot(ws.bias_force[k]);
    ws.u_column[k] = u_col;
    ws.d_inv[i] = d_inv;
    ws.u_scalar[i] = u;
    if (i == 0) break;
    ws.articulated[k].noalias() -= d_inv * u_col * u_col.transpose();
    ws.bias_force[k - 1] += ws.bias_force[k] + ws.articulated[k] * ws.bias_acceleration[k] + (u * d_inv) * u_col;
    ws.articulated[k - 1] += ws.articulated[k];
  }
  // Pass 3 (base to tip): accelerations.
  Vec6 a = base_acceleration_with_gravity(base, gravity);
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    a += ws.bias_acceleration[k];
    ddq[i] = (ws.u_scalar[i] - ws.u_column[k].dot(a)) * ws.d_inv[i];
    a += ws.axis[k] * ddq[i];
  }
}

void inverse_dynamics(const ChainModel& model, const ArmVec& q, const ArmVec& dq, const ArmVec& ddq,
                      const BaseMotion& base, const Vec3& gravity, ChainWorkspace& ws, ArmVec& tau) noexcept {
  // RBDA Table 5.1: accelerations and net forces base to tip, joint torques tip to base.
  velocities(model, q, dq, base.velocity, ws);
  Vec6 a = base_acceleration_with_gravity(base, gravity);
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    a = motion_to_child(ws.rotation[k], model.tree_position[k], a) + cross_joint_rate(ws.velocity[k], dq[i]);
    a[kAxis] += ddq[i];
    ws.bias_force[k] = model.inertia[k] * a + cross_force(ws.velocity[k], model.inertia[k] * ws.velocity[k]);
  }
  for (int i = kArmDof - 1; i >= 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    tau[i] = ws.bias_force[k][kAxis];
    if (i > 0) ws.bias_force[k - 1] += force_to_parent(ws.rotation[k], model.tree_position[k], ws.bias_force[k]);
  }
}

void mass_matrix(const ChainModel& model, const ArmVec& q, ChainWorkspace& ws, ArmMat& mass) noexcept {
  // RBDA Table 6.2: composite inertias tip to base, then one column walk per joint.
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    ws.rotation[k] = joint_rotation(model.tree_rotation[k], q[i]).transpose();
    ws.articulated[k] = model.inertia[k];
  }
  for (int i = kArmDof - 1; i > 0; --i) {
    const auto k = static_cast<std::size_t>(i);
    add_inertia_to_parent(ws.rotation[k], model.tree_position[k], ws.articulated[k], ws.articulated[k - 1]);
  }
  for (int i = 0; i < kArmDof; ++i) {
    Vec6 f = ws.articulated[static_cast<std::size_t>(i)].col(kAxis);
    mass(i, i) = f[kAxis];
    for (int j = i; j > 0; --j) {
      const auto k = static_cast<std::size_t>(j);
      f = force_to_parent(ws.rotation[k], model.tree_position[k], f);
      mass(i, j - 1) = f[kAxis];
      mass(j - 1, i) = f[kAxis];
    }
  }
}

double kinetic_energy(const ChainModel& model, const ArmVec& q, const ArmVec& dq, ChainWorkspace& ws) noexcept {
  velocities(model, q, dq, Vec6::Zero(), ws);
  double t = 0.0;
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    t += 0.5 * ws.velocity[k].dot(model.inertia[k] * ws.velocity[k]);
  }
  return t;
}

double potential_energy(const ChainModel& model, const ArmVec& q, const Vec3& gravity) noexcept {
  Mat3 rot = Mat3::Identity();
  Vec3 pos = Vec3::Zero();
  double v = 0.0;
  for (int i = 0; i < kArmDof; ++i) {
    const auto k = static_cast<std::size_t>(i);
    pos += rot * model.tree_position[k];
    rot = rot * joint_rotation(model.tree_rotation[k], q[i]);
    const RigidBodyInertia& b = model.body[k];
    v -= b.mass * gravity.dot(pos + rot * b.com);
  }
  return v;
}

}  // namespace wbl::sim
