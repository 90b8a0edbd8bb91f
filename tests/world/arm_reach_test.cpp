// The reach shell's numbers from the project's own kinematics: the shoulder-to-wrist-centre bound over the joint
// range (it depends on q4 alone), and the shell quantities of reach_geometry() against the FK frames.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "wbl/kinematics/panda.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "ik_oracle.hpp"
#include "wbl/world/arm_reach.hpp"

namespace {

using wbl::ArmVec;
using wbl::BaseVec;
using wbl::Vec3;
namespace kin = wbl::kinematics;
namespace panda = wbl::kinematics::panda;
namespace world = wbl::world;

constexpr std::uint64_t kArmReachSeed = 0x5EED'0B57'0200ULL;

ArmVec random_arm(std::mt19937_64& rng) {
  ArmVec q;
  for (int i = 0; i < wbl::kArmDof; ++i) {
    q[i] = std::uniform_real_distribution<double>(panda::kQMin[i], panda::kQMax[i])(rng);
  }
  return q;
}

// Shoulder (link2's origin, on the joint 1/2 axes) to wrist centre (link5's origin, on the joint 5/6 axes), in R.
double shoulder_to_wrist(const ArmVec& q) {
  kin::ArmFrames f;
  kin::arm_frames(q, f);
  return (f[4].position - f[1].position).norm();
}

TEST(ArmReach, WristBoundIsTheLargestShoulderToWristDistanceOfTheJointRange) {
  EXPECT_NEAR(world::kWristReachBound, std::hypot(0.316, 0.0825) + std::hypot(0.384, 0.0825), 1e-15);
  EXPECT_EQ(world::kShoulderHeight, 0.333);
  EXPECT_EQ(world::kWristOffset, 0.088);
  EXPECT_NEAR(world::kHandLength, 0.2104, 1e-15);
  std::mt19937_64 rng(kArmReachSeed);
  // Depends on q4 only: dense q4 sweep with random other joints; maximum at the elbow-flip angle.
  double best = 0.0, best_q4 = 0.0;
  for (int k = 0; k <= 30000; ++k) {
    ArmVec q = random_arm(rng);
    q[3] = panda::kQMin[3] + (panda::kQMax[3] - panda::kQMin[3]) * k / 30000.0;
    const double d = shoulder_to_wrist(q);
    ArmVec q0 = ArmVec::Zero();
    q0[3] = q[3];
    EXPECT_NEAR(d, shoulder_to_wrist(q0), 1e-12);  // the other joints do not change it
    if (d > best) {
      best = d;
      best_q4 = q[3];
    }
  }
  std::printf("max shoulder-wrist %.7f m at q4 = %.4f rad; bound %.7f m\n", best, best_q4, world::kWristReachBound);
  EXPECT_LE(best, world::kWristReachBound + 1e-12);
  EXPECT_GT(best, world::kWristReachBound - 1e-7);
  EXPECT_NEAR(best_q4, -0.467, 2e-3);  // the FCI's elbow-flip angle (maximum extension)
  // The datasheet reach: the flange at most bound + |(a7, d_flange)| from the shoulder, 0.858 m ~ 855 mm.
  double flange = 0.0;
  for (int k = 0; k < 50000; ++k) {
    const ArmVec q = random_arm(rng);
    kin::ArmFrames f;
    kin::arm_frames(q, f);
    flange = std::max(flange, (f[7].position - f[1].position).norm());
    EXPECT_LE(shoulder_to_wrist(q), world::kWristReachBound + 1e-12);
  }
  std::printf("random flange reach %.4f m (bound %.4f m)\n", flange,
              world::kWristReachBound + std::hypot(panda::kMdh[6].a, panda::kFlangeD));
  EXPECT_LE(flange, world::kWristReachBound + std::hypot(panda::kMdh[6].a, panda::kFlangeD) + 1e-12);
}

// reach_geometry() against the FK of arm configurations with the hand pointing down (found by the IK oracle for
// random targets in front of the arm): the shoulder is link2's origin, link7 is kHandLength above the TCP, the
// bearing is link7's in R, and the wrist distance is at most the configuration's real |S - C| (the real C is some
// point of the circle around link7, the formula takes the nearest).
TEST(ArmReach, GeometryMatchesTheForwardKinematics) {
  std::mt19937_64 rng(kArmReachSeed + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const kin::MountConfig mount{};
  kin::Pose ready;
  kin::arm_pose(Eigen::Map<const ArmVec>(panda::kQReady.data()), kin::Tip::kHandTcp, ready);
  const BaseVec base(1.0, -2.0, 0.7);
  kin::Pose r;
  kin::arm_base_pose(mount, base, r);
  const wbl::Mat3 hand_w = ready.rotation;  // fixed in W, as the controller holds it
  int tested = 0;
  double slack_max = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double rho = 0.3 + 0.4 * u(rng), bearing = -1.3 + 2.6 * u(rng), rise = -0.3 + 0.5 * u(rng);
    const Vec3 link7_r(rho * std::cos(bearing), rho * std::sin(bearing), world::kShoulderHeight + rise);
    const Vec3 target = r.position + r.rotation * link7_r + world::kHandLength * hand_w.col(2);
    const wbl::test::IkAnswer ik = wbl::test::solve_ik(mount, base, target, hand_w);
    if (!ik.reached || ik.position_error > 1e-8) continue;
    ++tested;
    kin::ArmFrames f;
    kin::arm_frames(ik.q, f);
    const world::ReachGeometry g = world::reach_geometry(mount, base, target, hand_w.col(2));
    EXPECT_LT((g.shoulder - (r.position + r.rotation * f[1].position)).norm(), 1e-12);
    EXPECT_LT((g.link7 - (r.position + r.rotation * f[6].position)).norm(), 1e-7);
    EXPECT_NEAR(g.bearing, std::atan2(f[6].position.y(), f[6].position.x()), 1e-7);
    EXPECT_NEAR(g.rise, f[6].position.z() - f[1].position.z(), 1e-7);
    const double real = (f[4].position - f[1].position).norm();
    EXPECT_LE(g.wrist_distance, real + 1e-7);
    slack_max = std::max(slack_max, real - g.wrist_distance);
    EXPECT_NEAR((f[4].position - f[6].position).norm(), world::kWristOffset, 1e-12);  // C on the circle
    EXPECT_NEAR(f[4].position.z(), f[6].position.z(), 1e-7);                          // a horizontal circle
  }
  std::printf("%d down-pointing configurations; real |S - C| exceeds the shell's wrist distance by up to %.3f m\n",
              tested, slack_max);
  EXPECT_GT(tested, 250);
}

TEST(ArmReach, VerdictOrderAndValidation) {
  world::ArmReach a{};
  EXPECT_EQ(world::validate(a), wbl::Status::kOk);
  world::ReachGeometry g{};
  g.rise = 0.1;
  g.horizontal = 0.5;
  g.wrist_distance = 0.5;
  g.bearing = 0.3;
  EXPECT_EQ(world::reach_verdict(a, g), world::ReachVerdict::kInside);
  g.bearing = 1.6;
  EXPECT_EQ(world::reach_verdict(a, g), world::ReachVerdict::kNotInFront);
  g.horizontal = 0.2;
  EXPECT_EQ(world::reach_verdict(a, g), world::ReachVerdict::kTooNear);
  g.wrist_distance = 0.7 + 2e-9;
  EXPECT_EQ(world::reach_verdict(a, g), world::ReachVerdict::kTooFar);
  g.wrist_distance = 0.7 + 0.5e-9;  // within kGeometryTolerance: a boundary pose is inside
  g.horizontal = 0.5;
  g.bearing = 0.0;
  EXPECT_EQ(world::reach_verdict(a, g), world::ReachVerdict::kInside);
  g.rise = -0.41;
  EXPECT_EQ(world::reach_verdict(a, g), world::ReachVerdict::kTooLow);
  a.wrist_max = 0.8;
  EXPECT_EQ(world::validate(a), wbl::Status::kInvalidConfig);
}

}  // namespace
