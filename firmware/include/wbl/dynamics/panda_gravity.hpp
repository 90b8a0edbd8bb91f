#pragma once
/// @file panda_gravity.hpp
/// Gravity torques g_a(q) of the Franka Panda for the joint impedance law (paper eq. 8).
///
/// Link masses and centres of mass: the feasible parameters identified by
///   C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic Identification of the Franka Emika
///   Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 4(4):4147-4154,
///   2019 (Supplementary material, tables VIII and IX), as published in the authors' repository
///   marcocognetti/FrankaEmikaPandaDynModel, matlab/ConvertDynPars2VREP/DynPars2VREP.m (variables m, CoM_l).
/// Centres of mass are given in the modified-DH link frames i (the same frames as wbl/kinematics/panda.hpp,
/// Load_Franka_DH.m of that repository). Link 7 is the bare flange (no gripper): the Franka Hand is added as a load.
///
/// Default load = Franka Hand as configured in Franka Desk's end-effector settings: 0.73 kg, CoM (-0.01, 0, 0.03) m
/// in the flange frame (Desk system-status "endEffectorConfiguration"; MuJoCo Menagerie panda hand inertial).
#include <array>

#include "wbl/kinematics/whole_body.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::dynamics {

/// Mass and centre of mass of one body.
struct BodyMass {
  double mass = 0.0;        ///< [kg]
  Vec3 com = Vec3::Zero();  ///< [m] in the body's frame (MDH link frame i; the flange frame for the load)
};

/// Gaz et al. 2019 masses [kg] and centres of mass [m] (MDH link frames 1..7).
inline constexpr std::array<double, kArmDof> kGazMass{4.970684, 0.646926, 3.228604,   3.587895,
                                                      1.225946, 1.666555, 7.35522e-01};
inline constexpr std::array<std::array<double, 3>, kArmDof> kGazCom{{{3.875e-03, 2.081e-03, 0.0},
                                                                     {-3.141e-03, -2.872e-02, 3.495e-03},
                                                                     {2.7518e-02, 3.9252e-02, -6.6502e-02},
                                                                     {-5.317e-02, 1.04419e-01, 2.7454e-02},
                                                                     {-1.1953e-02, 4.1065e-02, -3.8437e-02},
                                                                     {6.0149e-02, -1.4117e-02, -1.0517e-02},
                                                                     {1.0517e-02, -4.252e-03, 6.1597e-02}}};

/// Franka Hand load (flange frame).
inline constexpr double kHandMass = 0.73;                           ///< [kg]
inline constexpr std::array<double, 3> kHandCom{-0.01, 0.0, 0.03};  ///< [m] flange frame

/// The gravity model: link masses, the load on the flange and the gravity magnitude.
/// Gravity acts along -z of W; the base is planar so the arm's link0 z axis is W's z axis and g_a depends on q_a only.
struct GravityModel {
  std::array<BodyMass, kArmDof> links = gaz_links();
  BodyMass load = hand_load();  ///< payload at the flange (com in the flange frame); mass 0 for none
  double gravity = 9.81;        ///< [m/s^2] magnitude, > 0

  [[nodiscard]] static std::array<BodyMass, kArmDof> gaz_links() noexcept {
    std::array<BodyMass, kArmDof> l{};
    for (std::size_t i = 0; i < l.size(); ++i) {
      l[i].mass = kGazMass[i];
      l[i].com = Vec3(kGazCom[i][0], kGazCom[i][1], kGazCom[i][2]);
    }
    return l;
  }
  [[nodiscard]] static BodyMass hand_load() noexcept {
    return BodyMass{kHandMass, Vec3(kHandCom[0], kHandCom[1], kHandCom[2])};
  }
};

/// Masses in [0, 50] kg (load in [0, 10] kg), |com| <= 1 m, gravity in (0, 20], all finite; else kInvalidConfig.
[[nodiscard]] Status validate(const GravityModel& model) noexcept;

/// tau_g = dV/dq [Nm]: the joint torques that hold the arm still against gravity at q_a (link side).
void gravity_torque(const GravityModel& model, const ArmVec& q_arm, ArmVec& tau) noexcept;

/// Same from already computed arm frames (kinematics::arm_frames() or the frames output of pose_jacobian()).
void gravity_torque(const GravityModel& model, const kinematics::ArmFrames& frames, ArmVec& tau) noexcept;

}  // namespace wbl::dynamics
