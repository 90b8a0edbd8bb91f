// The plant's rigid-body dynamics (ABA, RNEA, CRBA on the Gaz et al. 2019 Panda with the Franka Hand and a payload)
// against Orocos KDL 1.5.1 on seeded random states: ChainDynParam's mass matrix, Coriolis and gravity vectors,
// M^-1 (tau - C - g) for the forward dynamics, ChainIdSolver_RNE on the mobile base for the base-motion coupling; and
// the plant's gravity against the firmware's gravity model (the controller's compensation).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <random>

#include "kdl_dynamics_oracle.hpp"
#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/sim/arm_dynamics.hpp"
#include "wbl/sim/panda_inertial.hpp"
#include "wbl/sim/rigid_body_chain.hpp"

namespace {

using wbl::ArmVec;
using wbl::Vec3;
namespace sim = wbl::sim;
namespace panda = wbl::kinematics::panda;

constexpr std::uint64_t kKdlSeed = 0x5EED'D1A0'0017ULL;
constexpr int kStates = 2000;
const Vec3 kGravity(0.0, 0.0, -9.81);
const Vec3 kPayloadOffset(0.02, -0.01, 0.12);  // off the axes on purpose (every inertia term matters)
constexpr double kPayloadMass = 0.5;

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

ArmVec random_q(std::mt19937_64& rng) {
  ArmVec q;
  for (int j = 0; j < 7; ++j) q[j] = uniform(rng, panda::kQMin[j], panda::kQMax[j]);
  return q;
}

ArmVec random_symmetric(std::mt19937_64& rng, const std::array<double, 7>& bound) {
  ArmVec v;
  for (int j = 0; j < 7; ++j) v[j] = uniform(rng, -bound[j], bound[j]);
  return v;
}

sim::ChainModel plant_chain(bool payload) {
  sim::Payload p;
  p.mass = kPayloadMass;
  p.offset = kPayloadOffset;
  return sim::panda_chain(sim::flange_load(sim::franka_hand(), payload ? &p : nullptr));
}

TEST(KdlConvention, RigidBodyInertiaTakesTheCentroidalInertiaAndStoresItAboutTheFrameOrigin) {
  // KDL::RigidBodyInertia(m, c, Ic): Ic about the centre of mass; getRotationalInertia() returns
  // Ic + m (|c|^2 1 - c c^T), the inertia about the segment frame's origin (the top-left block of the plant's
  // spatial inertia).
  for (int i = 0; i < 7; ++i) {
    const KDL::RigidBodyInertia k = wbl::test::kdl_gaz_link(i);
    const sim::RigidBodyInertia b = sim::gaz_link(i);
    const KDL::RotationalInertia rotational = k.getRotationalInertia();  // a value: keep it alive for the map
    const Eigen::Map<const Eigen::Matrix3d> about_origin(rotational.data);
    const wbl::Mat3 expected =
        b.inertia_com + b.mass * (b.com.squaredNorm() * wbl::Mat3::Identity() - b.com * b.com.transpose());
    EXPECT_LT((about_origin - expected).cwiseAbs().maxCoeff(), 1e-15) << "link " << i + 1;
    EXPECT_LT((sim::spatial_inertia(b).topLeftCorner<3, 3>() - expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(k.getCOG().z(), b.com.z(), 1e-15);
  }
}

// One fixture per payload case: KDL chain, solvers and preallocated KDL arrays.
struct KdlArm {
  explicit KdlArm(bool payload)
      : chain(wbl::test::make_kdl_panda_dynamics(payload ? kPayloadMass : 0.0, kPayloadOffset)),
        dyn(chain, KDL::Vector(kGravity.x(), kGravity.y(), kGravity.z())),
        q(7), dq(7), c(7), g(7), m(7) {}
  KDL::Chain chain;
  KDL::ChainDynParam dyn;
  KDL::JntArray q, dq, c, g;
  KDL::JntSpaceInertiaMatrix m;
};

void compare_with_kdl(bool payload) {
  std::printf("seed = 0x%llx, payload %s\n", static_cast<unsigned long long>(kKdlSeed), payload ? "on" : "off");
  std::mt19937_64 rng(kKdlSeed + (payload ? 1 : 0));
  KdlArm kdl(payload);
  const sim::ChainModel model = plant_chain(payload);
  sim::ChainWorkspace ws;
  double err_m = 0.0, err_c = 0.0, err_g = 0.0, err_fd = 0.0, err_fd_rel = 0.0, max_c = 0.0;
  for (int n = 0; n < kStates; ++n) {
    const ArmVec q = random_q(rng);
    const ArmVec dq = random_symmetric(rng, panda::kDqMax);
    const ArmVec tau = random_symmetric(rng, panda::kTauMax);
    kdl.q.data = q;
    kdl.dq.data = dq;
    ASSERT_GE(kdl.dyn.JntToMass(kdl.q, kdl.m), 0);
    ASSERT_GE(kdl.dyn.JntToCoriolis(kdl.q, kdl.dq, kdl.c), 0);
    ASSERT_GE(kdl.dyn.JntToGravity(kdl.q, kdl.g), 0);

    sim::ArmMat mass;
    sim::mass_matrix(model, q, ws, mass);
    ArmVec coriolis, gravity, ddq;
    sim::inverse_dynamics(model, q, dq, ArmVec::Zero(), sim::BaseMotion{}, Vec3::Zero(), ws, coriolis);
    sim::inverse_dynamics(model, q, ArmVec::Zero(), ArmVec::Zero(), sim::BaseMotion{}, kGravity, ws, gravity);
    sim::forward_dynamics(model, q, dq, tau, sim::BaseMotion{}, kGravity, ws, ddq);

    const Eigen::MatrixXd mk = kdl.m.data;
    const Eigen::VectorXd ddq_kdl = mk.ldlt().solve(tau - kdl.c.data - kdl.g.data);
    err_m = std::max(err_m, (mass - mk).cwiseAbs().maxCoeff());
    err_c = std::max(err_c, (coriolis - kdl.c.data).cwiseAbs().maxCoeff());
    err_g = std::max(err_g, (gravity - kdl.g.data).cwiseAbs().maxCoeff());
    const double e = (ddq - ddq_kdl).cwiseAbs().maxCoeff();
    err_fd = std::max(err_fd, e);
    err_fd_rel = std::max(err_fd_rel, e / std::max(1.0, ddq_kdl.cwiseAbs().maxCoeff()));
    max_c = std::max(max_c, kdl.c.data.cwiseAbs().maxCoeff());
  }
  std::printf("max |M - M_kdl| = %.2e kg m^2, |C dq - C_kdl| = %.2e Nm (max |C dq| %.1f Nm), |g - g_kdl| = %.2e Nm\n"
              "max |ddq_ABA - M^-1 (tau - C - g)|_kdl = %.2e rad/s^2 (relative %.2e)\n",
              err_m, err_c, max_c, err_g, err_fd, err_fd_rel);
  EXPECT_LT(err_m, 1e-9);
  EXPECT_LT(err_c, 1e-9);
  EXPECT_LT(err_g, 1e-9);
  EXPECT_LT(err_fd_rel, 1e-9);
  EXPECT_GT(max_c, 1.0);  // the velocities are large enough for the Coriolis terms to matter
}

TEST(RigidBodyChain, MassMatrixCoriolisGravityAndAbaMatchKdlWithTheHand) { compare_with_kdl(false); }
TEST(RigidBodyChain, MassMatrixCoriolisGravityAndAbaMatchKdlWithHandAndPayload) { compare_with_kdl(true); }

TEST(RigidBodyChain, InverseDynamicsMatchesKdlNewtonEulerAndInvertsTheAba) {
  std::mt19937_64 rng(kKdlSeed + 2);
  const KDL::Chain chain = wbl::test::make_kdl_panda_dynamics(kPayloadMass, kPayloadOffset);
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(kGravity.x(), kGravity.y(), kGravity.z()));
  KDL::JntArray q(7), dq(7), ddq(7), tau(7);
  KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
  const sim::ChainModel model = plant_chain(true);
  sim::ChainWorkspace ws;
  double err_id = 0.0, err_round = 0.0;
  for (int n = 0; n < kStates; ++n) {
    q.data = random_q(rng);
    dq.data = random_symmetric(rng, panda::kDqMax);
    ddq.data = random_symmetric(rng, panda::kDdqMax);
    ASSERT_GE(rne.CartToJnt(q, dq, ddq, f_ext, tau), 0);
    ArmVec t, back;
    sim::inverse_dynamics(model, q.data, dq.data, ddq.data, sim::BaseMotion{}, kGravity, ws, t);
    sim::forward_dynamics(model, q.data, dq.data, t, sim::BaseMotion{}, kGravity, ws, back);
    err_id = std::max(err_id, (t - tau.data).cwiseAbs().maxCoeff());
    err_round = std::max(err_round, (back - ddq.data).cwiseAbs().maxCoeff());
  }
  std::printf("max |tau_RNEA - tau_kdl| = %.2e Nm, |ABA(RNEA(ddq)) - ddq| = %.2e rad/s^2\n", err_id, err_round);
  EXPECT_LT(err_id, 1e-9);
  EXPECT_LT(err_round, 1e-9);
}

TEST(RigidBodyChain, MovingBaseMatchesKdlNewtonEulerOfTheMobileManipulator) {
  // The base's x, y, yaw as KDL joints with prescribed rates and accelerations: the arm torques of KDL's RNE for the
  // plant's ABA accelerations (under that base motion) must be the torques the ABA was given.
  std::mt19937_64 rng(kKdlSeed + 3);
  const wbl::kinematics::MountConfig mount{};
  const KDL::Chain chain =
      wbl::test::make_kdl_mobile_panda_dynamics(Vec3(mount.x, mount.y, mount.z), kPayloadMass, kPayloadOffset);
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(kGravity.x(), kGravity.y(), kGravity.z()));
  KDL::JntArray q(10), dq(10), ddq(10), tau(10);
  KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
  const sim::ChainModel model = plant_chain(true);
  sim::ChainWorkspace ws;
  double err = 0.0, max_coupling = 0.0;
  for (int n = 0; n < kStates; ++n) {
    const wbl::BaseVec pose(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -M_PI, M_PI));
    const wbl::BaseVec rates(uniform(rng, -1.5, 1.5), uniform(rng, -1.5, 1.5), uniform(rng, -3, 3));
    const wbl::BaseVec acc(uniform(rng, -3, 3), uniform(rng, -3, 3), uniform(rng, -3, 3));
    const ArmVec qa = random_q(rng), dqa = random_symmetric(rng, panda::kDqMax);
    const ArmVec ta = random_symmetric(rng, panda::kTauMax);
    ArmVec dda, dda_fixed;
    sim::forward_dynamics(model, qa, dqa, ta, sim::arm_base_motion(mount, pose, rates, acc), kGravity, ws, dda);
    sim::forward_dynamics(model, qa, dqa, ta, sim::BaseMotion{}, kGravity, ws, dda_fixed);
    q.data << pose, qa;
    dq.data << rates, dqa;
    ddq.data << acc, dda;
    ASSERT_GE(rne.CartToJnt(q, dq, ddq, f_ext, tau), 0);
    err = std::max(err, (tau.data.tail<7>() - ta).cwiseAbs().maxCoeff());
    max_coupling = std::max(max_coupling, (dda - dda_fixed).cwiseAbs().maxCoeff());
  }
  std::printf("moving base: max |tau_kdl - tau| = %.2e Nm; the base motion changes ddq by up to %.1f rad/s^2\n", err,
              max_coupling);
  EXPECT_LT(err, 1e-9);
  EXPECT_GT(max_coupling, 1.0);
}

TEST(RigidBodyChain, GravityEqualsTheFirmwareGravityModelOfTheController) {
  // Same parameters on both sides: the controller's compensation (wbl/dynamics) is exact for the plant without
  // payload, and with the payload folded into the firmware's load it is exact again.
  std::mt19937_64 rng(kKdlSeed + 4);
  sim::Payload p;
  p.offset = kPayloadOffset;
  const sim::ChainModel bare = plant_chain(false);
  const sim::ChainModel loaded = plant_chain(true);
  wbl::dynamics::GravityModel fw;  // hand load, g = 9.81
  wbl::dynamics::GravityModel fw_loaded;
  const sim::RigidBodyInertia load = sim::flange_load(sim::franka_hand(), &p);
  fw_loaded.load = wbl::dynamics::BodyMass{load.mass, load.com};
  sim::ChainWorkspace ws;
  double err = 0.0, err_loaded = 0.0, payload_effect = 0.0;
  for (int n = 0; n < 10000; ++n) {
    const ArmVec q = random_q(rng);
    ArmVec g_plant, g_plant_loaded, g_fw, g_fw_loaded;
    sim::inverse_dynamics(bare, q, ArmVec::Zero(), ArmVec::Zero(), sim::BaseMotion{}, kGravity, ws, g_plant);
    sim::inverse_dynamics(loaded, q, ArmVec::Zero(), ArmVec::Zero(), sim::BaseMotion{}, kGravity, ws, g_plant_loaded);
    wbl::dynamics::gravity_torque(fw, q, g_fw);
    wbl::dynamics::gravity_torque(fw_loaded, q, g_fw_loaded);
    err = std::max(err, (g_plant - g_fw).cwiseAbs().maxCoeff());
    err_loaded = std::max(err_loaded, (g_plant_loaded - g_fw_loaded).cwiseAbs().maxCoeff());
    payload_effect = std::max(payload_effect, (g_plant_loaded - g_fw).cwiseAbs().maxCoeff());
  }
  std::printf("max |g_plant - g_firmware| = %.2e Nm (payload folded in: %.2e Nm); the 0.5 kg payload the controller "
              "does not know: up to %.2f Nm\n",
              err, err_loaded, payload_effect);
  EXPECT_LT(err, 1e-9);
  EXPECT_LT(err_loaded, 1e-9);
  EXPECT_GT(payload_effect, 1.0);
}

}  // namespace
