#pragma once
/// @file panda_inertial.hpp
/// Inertial parameters of the simulated Franka Panda (the plant), and the chain model built from them.
///
/// Links 1-7: the feasible parameters identified by
///   C. Gaz, M. Cognetti, A. Oliva, P. Robuffo Giordano, A. De Luca, "Dynamic Identification of the Franka Emika
///   Panda Robot With Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 4(4):4147-4154,
///   2019, Supplementary material tables VIII (masses, centres of mass) and IX (inertia tensors), as published in the
///   authors' repository marcocognetti/FrankaEmikaPandaDynModel, matlab/ConvertDynPars2VREP/DynPars2VREP.m
///   (variables m, CoM_l, Il; Il rows are [xx, xy, xz, yy, yz, zz] about the centre of mass, axes of the MDH link
///   frame: that script applies GeneralizedSteiner() with an identity rotation to move them to the link frame).
/// Masses and centres of mass are taken from the firmware's gravity model (wbl/dynamics/panda_gravity.hpp, the same
/// source), so the controller's gravity compensation and the plant cannot drift apart by a typing error; only the
/// inertia tensors are added here. Link 1's centre-of-mass z is not identifiable (it moves nothing: joint 1 is
/// vertical and fixed-base) and is 0 in that source.
///
/// The Franka Hand is a load on the flange: mass and centre of mass as the firmware's gravity model (0.73 kg,
/// (-0.01, 0, 0.03) m, flange frame), rotational inertia diag(0.001, 0.0025, 0.0017) kg m^2 about its centre of mass
/// (frankaemika/franka_description robots/fer/inertials.yaml `hand`; google-deepmind/mujoco_menagerie
/// franka_emika_panda/panda.xml body `hand`), taken in the flange axes like the centre of mass.
#include <array>

#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/sim/rigid_body_chain.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::sim {

/// Gaz et al. 2019 table IX: [xx, xy, xz, yy, yz, zz] [kg m^2] about each link's centre of mass, link frame axes.
inline constexpr std::array<std::array<double, 6>, kArmDof> kGazInertia{{
    {7.0337e-01, -1.3900e-04, 6.7720e-03, 7.0661e-01, 1.9169e-02, 9.1170e-03},
    {7.9620e-03, -3.9250e-03, 1.0254e-02, 2.8110e-02, 7.0400e-04, 2.5995e-02},
    {3.7242e-02, -4.7610e-03, -1.1396e-02, 3.6155e-02, -1.2805e-02, 1.0830e-02},
    {2.5853e-02, 7.7960e-03, -1.3320e-03, 1.9552e-02, 8.6410e-03, 2.8323e-02},
    {3.5549e-02, -2.1170e-03, -4.0370e-03, 2.9474e-02, 2.2900e-04, 8.6270e-03},
    {1.9640e-03, 1.0900e-04, -1.1580e-03, 4.3540e-03, 3.4100e-04, 5.4330e-03},
    {1.2516e-02, -4.2800e-04, -1.1960e-03, 1.0027e-02, -7.4100e-04, 4.8150e-03},
}};

/// Franka Hand principal inertia [kg m^2] about its centre of mass (sources above).
inline constexpr std::array<double, 3> kHandInertia{0.001, 0.0025, 0.0017};

/// A payload held by the hand (e.g. the bottle while grasped): a point mass.
struct Payload {
  double mass = 0.5;                        ///< [kg] in [0, 3] (the Panda's rated payload is 3 kg)
  Vec3 offset{0.0, 0.0, 0.1034};            ///< [m] flange frame; default: the hand TCP (between the fingers)
  [[nodiscard]] Status validate() const noexcept;  ///< kInvalidConfig if out of range or non-finite
};

/// Link i's rigid body from the tables above (i = 0..6 for links 1..7).
[[nodiscard]] RigidBodyInertia gaz_link(int i) noexcept;

/// The hand as a rigid body in the flange frame.
[[nodiscard]] RigidBodyInertia franka_hand(const dynamics::BodyMass& hand = dynamics::GravityModel::hand_load()) noexcept;

/// The Panda chain (MDH placements of wbl/kinematics/panda.hpp) with Gaz links 1-7; link 7 also carries `flange_load`
/// (given in the flange frame: the hand, plus the payload when held).
[[nodiscard]] ChainModel panda_chain(const RigidBodyInertia& flange_load) noexcept;

/// flange_load for the hand alone, or the hand plus `payload`.
[[nodiscard]] RigidBodyInertia flange_load(const RigidBodyInertia& hand, const Payload* payload) noexcept;

}  // namespace wbl::sim
