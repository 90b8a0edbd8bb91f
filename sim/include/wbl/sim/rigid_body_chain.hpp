#pragma once
/// @file rigid_body_chain.hpp
/// Rigid-body dynamics of a serial chain of kArmDof revolute joints (the Panda) in spatial-vector algebra,
/// R. Featherstone, "Rigid Body Dynamics Algorithms", Springer 2008 (RBDA): the articulated-body algorithm (forward
/// dynamics, RBDA Table 7.1), the recursive Newton-Euler algorithm (inverse dynamics, Table 5.1) and the composite-
/// rigid-body algorithm (joint-space mass matrix, Table 6.2). Fixed-size Eigen, no heap, fixed loop counts: the cost
/// of every call is the same for every input.
///
/// Conventions (RBDA §2): spatial motion vectors are [angular; linear] = [omega; v], v the velocity of the body point
/// at the frame origin; force vectors are [moment about the origin; force]. Link i's frame is the modified-DH frame i
/// of wbl/kinematics/panda.hpp; joint i rotates about its z axis, so every joint's motion subspace is S = e_z
/// (angular). The chain's base is link 0 (frame R, the arm base), which may itself move (the mobile base).
#include <array>

#include "wbl/types.hpp"

namespace wbl::sim {

using ArmMat = Eigen::Matrix<double, kArmDof, kArmDof>;

/// Mass, centre of mass and rotational inertia of one rigid body.
struct RigidBodyInertia {
  double mass = 0.0;                  ///< [kg]
  Vec3 com = Vec3::Zero();            ///< [m] centre of mass in the body's frame
  Mat3 inertia_com = Mat3::Zero();    ///< [kg m^2] about the centre of mass, axes of the body's frame
};

/// 6x6 spatial inertia about the frame origin (RBDA eq. 2.63): [[Ic + m cx cx^T, m cx], [m cx^T, m 1]].
[[nodiscard]] Mat6 spatial_inertia(const RigidBodyInertia& body) noexcept;

/// Body b (given in frame F') rigidly attached to frame F at pose (rotation, position) of F' in F, expressed in F.
[[nodiscard]] RigidBodyInertia transform_inertia(const RigidBodyInertia& body, const Mat3& rotation,
                                                 const Vec3& position) noexcept;

/// Sum of two bodies given in the same frame (combined mass, centre of mass and inertia about the new centre).
[[nodiscard]] RigidBodyInertia combine_inertia(const RigidBodyInertia& a, const RigidBodyInertia& b) noexcept;

/// The chain: fixed joint placements and the link inertias.
struct ChainModel {
  /// Pose of joint i's frame before its rotation (the MDH RotX(alpha) TransX(a) TransZ(d) part) in the parent frame
  /// i-1: x_parent = tree_rotation * x + tree_position. RotZ(q_i) follows (it commutes with TransZ(d)).
  std::array<Mat3, kArmDof> tree_rotation{};
  std::array<Vec3, kArmDof> tree_position{};
  /// Link i: everything rigidly attached to it (e.g. the hand and a payload on link 7), in frame i. Set with
  /// set_body() so that `inertia` stays consistent.
  std::array<RigidBodyInertia, kArmDof> body{};
  /// spatial_inertia(body[i]): about the origin of frame i.
  std::array<Mat6, kArmDof> inertia{};
};

/// model.body[link] = body and its spatial inertia.
void set_body(ChainModel& model, int link, const RigidBodyInertia& body) noexcept;

/// Motion of the chain's base (link 0, frame R) in R's own coordinates: spatial velocity [omega; v_origin] and the
/// spatial acceleration [domega/dt; a_origin - omega x v_origin] (RBDA §2.11: a_origin the classical acceleration of
/// R's origin). Gravity is separate. Zero = a fixed base.
struct BaseMotion {
  Vec6 velocity = Vec6::Zero();
  Vec6 acceleration = Vec6::Zero();
};

/// Per-link quantities of one call (kept by the caller so that repeated calls never touch the heap).
struct ChainWorkspace {
  std::array<Mat3, kArmDof> rotation{};  ///< E_i: coordinates of frame i-1 -> frame i (RBDA's ^iX_{i-1} rotation)
  std::array<Vec6, kArmDof> axis{};      ///< forward_dynamics: joint axis S_i in frame R coordinates
  std::array<Vec6, kArmDof> velocity{};
  std::array<Vec6, kArmDof> bias_acceleration{};  ///< c_i = v_i x S_i dq_i
  std::array<Mat6, kArmDof> articulated{};        ///< I^A_i
  std::array<Vec6, kArmDof> bias_force{};         ///< p^A_i
  std::array<Vec6, kArmDof> u_column{};           ///< U_i = I^A_i S_i
  ArmVec d_inv = ArmVec::Zero();                  ///< 1 / D_i
  ArmVec u_scalar = ArmVec::Zero();               ///< u_i
};

/// Articulated-body algorithm: ddq = M(q)^-1 (tau - C(q, dq) dq - g(q)) for the given base motion and gravity vector
/// `gravity` [m/s^2] in frame R (e.g. (0, 0, -9.81)). tau [Nm], link side.
void forward_dynamics(const ChainModel& model, const ArmVec& q, const ArmVec& dq, const ArmVec& tau,
                      const BaseMotion& base, const Vec3& gravity, ChainWorkspace& ws, ArmVec& ddq) noexcept;

/// Recursive Newton-Euler: tau = M(q) ddq + C(q, dq) dq + g(q) for the given base motion and gravity vector.
void inverse_dynamics(const ChainModel& model, const ArmVec& q, const ArmVec& dq, const ArmVec& ddq,
                      const BaseMotion& base, const Vec3& gravity, ChainWorkspace& ws, ArmVec& tau) noexcept;

/// Composite-rigid-body algorithm: the joint-space mass matrix M(q) [kg m^2].
void mass_matrix(const ChainModel& model, const ArmVec& q, ChainWorkspace& ws, ArmMat& mass) noexcept;

/// Kinetic energy 1/2 sum_i v_i' I_i v_i [J] (fixed base).
[[nodiscard]] double kinetic_energy(const ChainModel& model, const ArmVec& q, const ArmVec& dq,
                                    ChainWorkspace& ws) noexcept;

/// Potential energy -sum_i m_i gravity . c_i [J] of the link centres of mass in frame R (zero at R's origin).
[[nodiscard]] double potential_energy(const ChainModel& model, const ArmVec& q, const Vec3& gravity) noexcept;

}  // namespace wbl::sim
