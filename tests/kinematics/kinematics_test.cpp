// Kinematics of the mobile Panda against independent oracles: Orocos KDL (10,000+ seeded random configurations),
// central finite differences of the FK, and FK reference values computed once with this project's FK and with Orocos
// KDL.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "alloc_guard.hpp"
#include "kdl_panda_oracle.hpp"
#include "wbl/kinematics/mobile_base.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"

namespace {

using wbl::ArmVec;
using wbl::JointVec;
using wbl::Mat3;
using wbl::Vec3;
using wbl::WholeBodyJacobian;
namespace kin = wbl::kinematics;
namespace panda = wbl::kinematics::panda;

constexpr std::uint64_t kSeed = 0x5EED'C7A1'0001ULL;
constexpr int kKdlConfigs = 10000;

ArmVec random_arm(std::mt19937_64& rng) {
  ArmVec q;
  for (int i = 0; i < wbl::kArmDof; ++i) {
    std::uniform_real_distribution<double> u(panda::kQMin[static_cast<std::size_t>(i)],
                                             panda::kQMax[static_cast<std::size_t>(i)]);
    q[i] = u(rng);
  }
  return q;
}

JointVec random_whole_body(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-10.0, 10.0);
  std::uniform_real_distribution<double> yaw(-4.0 * M_PI, 4.0 * M_PI);  // unwrapped yaw, as odometry reports it
  JointVec q;
  q << pos(rng), pos(rng), yaw(rng), random_arm(rng);
  return q;
}

Vec3 to_eigen(const KDL::Vector& v) { return Vec3(v.x(), v.y(), v.z()); }
Mat3 to_eigen(const KDL::Rotation& r) {
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = r(i, j);
  return m;
}

// Rotation vector of R (axis * angle), used for the angular finite differences. Small angles only.
Vec3 small_rotation_vector(const Mat3& r) {
  return 0.5 * Vec3(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
}

TEST(PandaLimits, TablesAreConsistentAndReadyPoseIsInside) {
  for (std::size_t i = 0; i < panda::kQMin.size(); ++i) {
    EXPECT_LT(panda::kQMin[i], panda::kQMax[i]) << "joint " << i;
    EXPECT_GT(panda::kDqMax[i], 0.0);
    EXPECT_GT(panda::kDdqMax[i], 0.0);
    EXPECT_GT(panda::kTauMax[i], 0.0);
    EXPECT_GT(panda::kQReady[i], panda::kQMin[i]);
    EXPECT_LT(panda::kQReady[i], panda::kQMax[i]);
  }
  for (double v : kin::mobile_base::kVelMax) EXPECT_GT(v, 0.0);
  for (double a : kin::mobile_base::kAccMax) EXPECT_GT(a, 0.0);
}

// reference values computed with this project's FK and with Orocos KDL (hand-rolled MDH and KDL, 6 significant digits).
TEST(PandaFk, FlangeAndHandTcpMatchResearchReferenceValues) {
  struct Case {
    const char* name;
    ArmVec q;
    Vec3 flange;
    Vec3 tcp;
  };
  ArmVec zero = ArmVec::Zero();
  ArmVec ready = Eigen::Map<const ArmVec>(panda::kQReady.data());
  ArmVec qr;
  qr << 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, M_PI / 4;
  const Case cases[] = {{"q=0", zero, Vec3(0.088, 0.0, 0.926), Vec3(0.088, 0.0, 0.8226)},
                        {"ready", ready, Vec3(0.306891, 0.0, 0.590282), Vec3(0.306891, 0.0, 0.486882)},
                        {"qr", qr, Vec3(0.473724, 0.0, 0.515513), Vec3(0.484047, 0.0, 0.412630)}};
  for (const Case& c : cases) {
    kin::Pose flange, tcp;
    kin::arm_pose(c.q, kin::Tip::kFlange, flange);
    kin::arm_pose(c.q, kin::Tip::kHandTcp, tcp);
    EXPECT_LT((flange.position - c.flange).cwiseAbs().maxCoeff(), 6e-7) << c.name << " flange " << flange.position.transpose();
    EXPECT_LT((tcp.position - c.tcp).cwiseAbs().maxCoeff(), 6e-7) << c.name << " tcp " << tcp.position.transpose();
  }
  // q = 0 is exact in closed form: flange (a7, 0, d1 + d3 + d5 - d_flange), TCP 0.1034 m lower.
  kin::Pose tcp0;
  kin::arm_pose(zero, kin::Tip::kHandTcp, tcp0);
  EXPECT_NEAR(tcp0.position.z(), 0.333 + 0.316 + 0.384 - 0.107 - 0.1034, 1e-15);
}

TEST(PandaFk, HandTcpAtReadyPosePointsDownWithYawedFingers) {
  kin::Pose tcp;
  kin::arm_pose(Eigen::Map<const ArmVec>(panda::kQReady.data()), kin::Tip::kHandTcp, tcp);
  EXPECT_NEAR(tcp.rotation.col(2).z(), -1.0, 1e-12);  // approach axis = -z of W: gripper pointing down
  EXPECT_NEAR((tcp.rotation.transpose() * tcp.rotation - Mat3::Identity()).norm(), 0.0, 1e-15);
}

TEST(PandaFk, ArmPoseAndJacobianMatchKdlOn10000RandomConfigs) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kSeed));
  std::mt19937_64 rng(kSeed);
  for (kin::Tip tip : {kin::Tip::kFlange, kin::Tip::kHandTcp}) {
    KDL::Chain chain;
    wbl::test::append_kdl_panda(chain, tip == kin::Tip::kFlange ? wbl::test::KdlTip::kFlange
                                                                 : wbl::test::KdlTip::kHandTcp);
    ASSERT_EQ(chain.getNrOfJoints(), 7u);
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac_solver(chain);
    KDL::JntArray q_kdl(7);
    KDL::Jacobian jac_kdl(7);
    double max_pos = 0.0, max_rot = 0.0, max_jac = 0.0;
    for (int n = 0; n < kKdlConfigs; ++n) {
      const ArmVec q = random_arm(rng);
      q_kdl.data = q;
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(q_kdl, f), 0);
      ASSERT_GE(jac_solver.JntToJac(q_kdl, jac_kdl), 0);
      kin::Pose p;
      kin::ArmJacobian j;
      kin::arm_pose_jacobian(q, tip, p, j);
      kin::Pose p_only;
      kin::arm_pose(q, tip, p_only);
      max_pos = std::max(max_pos, (p.position - to_eigen(f.p)).cwiseAbs().maxCoeff());
      max_pos = std::max(max_pos, (p_only.position - to_eigen(f.p)).cwiseAbs().maxCoeff());
      max_rot = std::max(max_rot, (p.rotation - to_eigen(f.M)).cwiseAbs().maxCoeff());
      max_jac = std::max(max_jac, (j - jac_kdl.data).cwiseAbs().maxCoeff());
    }
    std::printf("arm tip %d: max |dp| %.2e m, max |dR| %.2e, max |dJ| %.2e\n", static_cast<int>(tip), max_pos,
                max_rot, max_jac);
    EXPECT_LE(max_pos, 1e-12);
    EXPECT_LE(max_rot, 1e-12);
    EXPECT_LE(max_jac, 1e-12);
  }
}

TEST(WholeBody, EePoseAndJacobianMatchKdlOn10000RandomConfigs) {
  std::mt19937_64 rng(kSeed + 1);
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kSeed + 1));
  std::uniform_real_distribution<double> mount(-0.5, 0.8);
  for (int trial = 0; trial < 2; ++trial) {
    kin::MountConfig m;  // default (paper) mount first, then a random one
    if (trial == 1) m = kin::MountConfig{mount(rng), mount(rng), mount(rng)};
    const KDL::Chain chain = wbl::test::make_kdl_whole_body(m.x, m.y, m.z, wbl::test::KdlTip::kHandTcp);
    ASSERT_EQ(chain.getNrOfJoints(), 10u);
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac_solver(chain);
    KDL::JntArray q_kdl(10);
    KDL::Jacobian jac_kdl(10);
    double max_pos = 0.0, max_rot = 0.0, max_jac = 0.0;
    for (int n = 0; n < kKdlConfigs; ++n) {
      const JointVec q = random_whole_body(rng);
      q_kdl.data = q;
      KDL::Frame f;
      ASSERT_GE(fk.JntToCart(q_kdl, f), 0);
      ASSERT_GE(jac_solver.JntToJac(q_kdl, jac_kdl), 0);
      kin::Pose p;
      WholeBodyJacobian j;
      kin::pose_jacobian(m, q, kin::Tip::kHandTcp, p, j);
      kin::Pose p_only;
      kin::pose(m, q, kin::Tip::kHandTcp, p_only);
      max_pos = std::max(max_pos, (p.position - to_eigen(f.p)).cwiseAbs().maxCoeff());
      max_pos = std::max(max_pos, (p_only.position - to_eigen(f.p)).cwiseAbs().maxCoeff());
      max_rot = std::max(max_rot, (p.rotation - to_eigen(f.M)).cwiseAbs().maxCoeff());
      max_jac = std::max(max_jac, (j - jac_kdl.data).cwiseAbs().maxCoeff());
    }
    std::printf("whole body mount (%.3f %.3f %.3f): max |dp| %.2e m, max |dR| %.2e, max |dJ| %.2e\n", m.x, m.y,
                m.z, max_pos, max_rot, max_jac);
    EXPECT_LE(max_pos, 1e-12);
    EXPECT_LE(max_rot, 1e-12);
    EXPECT_LE(max_jac, 1e-12);
  }
}

TEST(WholeBody, JacobianMatchesCentralDifferencesOfFk) {
  std::mt19937_64 rng(kSeed + 2);
  const kin::MountConfig m;
  constexpr double h = 1e-6;
  double max_err = 0.0;
  for (int n = 0; n < 2000; ++n) {
    const JointVec q = random_whole_body(rng);
    kin::Pose p;
    WholeBodyJacobian j;
    kin::pose_jacobian(m, q, kin::Tip::kHandTcp, p, j);
    for (int c = 0; c < wbl::kDof; ++c) {
      JointVec qp = q, qm = q;
      qp[c] += h;
      qm[c] -= h;
      kin::Pose pp, pm;
      kin::pose(m, qp, kin::Tip::kHandTcp, pp);
      kin::pose(m, qm, kin::Tip::kHandTcp, pm);
      const Vec3 lin = (pp.position - pm.position) / (2 * h);
      const Vec3 ang = small_rotation_vector(pp.rotation * pm.rotation.transpose()) / (2 * h);
      max_err = std::max(max_err, (lin - j.col(c).head<3>()).cwiseAbs().maxCoeff());
      max_err = std::max(max_err, (ang - j.col(c).tail<3>()).cwiseAbs().maxCoeff());
    }
  }
  std::printf("max |J - J_fd| = %.2e\n", max_err);
  EXPECT_LT(max_err, 1e-8);
}

TEST(WholeBody, YawColumnRotatesAboutWorldZThroughBaseOriginAndIgnoresMountHeight) {
  const JointVec q = (JointVec() << 1.0, -2.0, 0.7, Eigen::Map<const ArmVec>(panda::kQReady.data())).finished();
  kin::MountConfig low, high;
  high.z = low.z + 0.3;
  kin::Pose p_low, p_high;
  WholeBodyJacobian j_low, j_high;
  kin::pose_jacobian(low, q, kin::Tip::kHandTcp, p_low, j_low);
  kin::pose_jacobian(high, q, kin::Tip::kHandTcp, p_high, j_high);
  EXPECT_NEAR(p_high.position.z() - p_low.position.z(), 0.3, 1e-15);
  EXPECT_LT((j_high - j_low).cwiseAbs().maxCoeff(), 1e-15);
  const Vec3 r = p_low.position - Vec3(q[0], q[1], 0.0);
  EXPECT_LT((j_low.col(2).head<3>() - Vec3::UnitZ().cross(r)).norm(), 1e-15);
  EXPECT_EQ(j_low.col(2).tail<3>(), Vec3::UnitZ());
  EXPECT_EQ(j_low.col(0), (wbl::TaskVec() << 1, 0, 0, 0, 0, 0).finished());
  EXPECT_EQ(j_low.col(1), (wbl::TaskVec() << 0, 1, 0, 0, 0, 0).finished());
}

TEST(WholeBody, ArmFramesAgreeWithPoseAndMountIsAtPaperOffset) {
  std::mt19937_64 rng(kSeed + 3);
  const ArmVec q = random_arm(rng);
  kin::ArmFrames frames;
  kin::arm_frames(q, frames);
  kin::Pose flange, tcp;
  kin::arm_pose(q, kin::Tip::kFlange, flange);
  kin::arm_pose(q, kin::Tip::kHandTcp, tcp);
  EXPECT_LT((frames[wbl::kArmDof].position - flange.position).norm(), 1e-15);
  EXPECT_LT((frames[wbl::kArmDof + 1].position - tcp.position).norm(), 1e-15);
  EXPECT_NEAR(frames[0].position.z(), 0.333, 1e-15);  // link1 origin at d1
  kin::Pose r_in_w;
  kin::arm_base_pose(kin::MountConfig{}, wbl::BaseVec(0.0, 0.0, M_PI / 2), r_in_w);
  EXPECT_LT((r_in_w.position - Vec3(0.0, 0.3875, 0.508)).norm(), 1e-15);
}

TEST(BaseTwist, WorldRatesAndBodyTwistConvertWithYaw) {
  const wbl::BaseVec twist(1.0, 0.5, -0.3);
  const wbl::BaseVec rates = kin::base_rates_from_twist(M_PI / 2, twist);
  EXPECT_LT((rates - wbl::BaseVec(-0.5, 1.0, -0.3)).norm(), 1e-15);
  EXPECT_LT((kin::base_twist_from_rates(M_PI / 2, rates) - twist).norm(), 1e-15);
}

TEST(MountConfig, ValidationRejectsNanInfAndAbsurdValues) {
  EXPECT_EQ(kin::validate(kin::MountConfig{}), wbl::Status::kOk);
  EXPECT_EQ(kin::validate(kin::MountConfig{NAN, 0, 0.5}), wbl::Status::kInvalidConfig);
  EXPECT_EQ(kin::validate(kin::MountConfig{0.3, INFINITY, 0.5}), wbl::Status::kInvalidConfig);
  EXPECT_EQ(kin::validate(kin::MountConfig{0.3, 0.0, 50.0}), wbl::Status::kInvalidConfig);
}

TEST(WholeBody, PoseAndJacobianDoNotAllocate) {
  std::mt19937_64 rng(kSeed + 4);
  const JointVec q = random_whole_body(rng);
  const kin::MountConfig m;
  kin::Pose p;
  WholeBodyJacobian j;
  kin::ArmFrames frames;
  wbl::test::AllocGuard guard;
  for (int n = 0; n < 1000; ++n) {
    kin::pose_jacobian(m, q, kin::Tip::kHandTcp, p, j);
    kin::pose(m, q, kin::Tip::kFlange, p);
    kin::arm_frames(q.tail<wbl::kArmDof>(), frames);
  }
  guard.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

}  // namespace
