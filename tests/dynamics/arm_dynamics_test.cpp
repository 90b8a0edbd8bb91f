// The torque-driven arm plant: energy conservation of the unactuated frictionless chain (energy from KDL's mass
// matrix and forward kinematics), the hold, the torque limits, the hard stops, the Gaz friction law, the payload
// the controller does not know, the simulator's dynamic mode driven by the firmware's gravity compensation, zero
// allocations per step and determinism.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "alloc_guard.hpp"
#include "kdl_dynamics_oracle.hpp"
#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/kinematics/panda.hpp"
#include "wbl/sim/arm_dynamics.hpp"
#include "wbl/sim/simulator.hpp"

namespace {

using wbl::ArmVec;
using wbl::Vec3;
using wbl::Status;
namespace sim = wbl::sim;
namespace panda = wbl::kinematics::panda;

constexpr std::uint64_t kDynamicsSeed = 0x5EED'A7D1'0017ULL;
constexpr double kDt = 1e-3;  // the simulator's step

ArmVec ready() { return Eigen::Map<const ArmVec>(panda::kQReady.data()); }

/// E = 1/2 dq' M dq + sum_s m_s g z_s with KDL's mass matrix and forward kinematics of each segment's centre of mass.
struct KdlEnergy {
  explicit KdlEnergy(double gravity)
      : chain(wbl::test::make_kdl_panda_dynamics(0.0, Vec3::Zero())),
        dyn(chain, KDL::Vector(0.0, 0.0, -gravity)),
        fk(chain),
        g(gravity),
        qk(7),
        m(7) {}
  double operator()(const ArmVec& q, const ArmVec& dq) {
    qk.data = q;
    (void)dyn.JntToMass(qk, m);
    const sim::ArmMat mass = m.data;  // fixed size (GCC 12 warns falsely on the dynamic product's temporary)
    double e = 0.5 * dq.dot(mass * dq);
    for (unsigned s = 0; s < chain.getNrOfSegments(); ++s) {
      const KDL::RigidBodyInertia& in = chain.getSegment(s).getInertia();
      if (in.getMass() == 0.0) continue;
      KDL::Frame f;
      (void)fk.JntToCart(qk, f, static_cast<int>(s) + 1);
      e += in.getMass() * g * (f * in.getCOG()).z();
    }
    return e;
  }
  KDL::Chain chain;
  KDL::ChainDynParam dyn;
  KDL::ChainFkSolverPos_recursive fk;
  double g;
  KDL::JntArray qk;
  KDL::JntSpaceInertiaMatrix m;
};

sim::ArmDynamicsConfig conservative(double gravity, int substeps) {
  sim::ArmDynamicsConfig c;
  c.friction = sim::JointFriction::none();
  c.position_limits = false;
  c.gravity = gravity;
  c.substeps = substeps;
  return c;
}

struct Drift {
  double max_abs = 0.0;      ///< [J] max |E(t) - E(0)|
  double max_kinetic = 0.0;  ///< [J]
  double max_speed = 0.0;    ///< [rad/s]
  [[nodiscard]] double relative() const { return max_abs / max_kinetic; }
};

Drift energy_drift(double gravity, int substeps, const ArmVec& q0, const ArmVec& dq0, double seconds) {
  sim::ArmDynamics arm;
  EXPECT_EQ(arm.configure(conservative(gravity, substeps)), Status::kOk);
  EXPECT_EQ(arm.reset(q0, dq0), Status::kOk);
  KdlEnergy energy(gravity);
  const double e0 = energy(q0, dq0);
  Drift d;
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int k = 0; k < steps; ++k) {
    arm.step(ArmVec::Zero(), false, sim::BaseMotion{}, kDt);
    if (k % 5 != 4) continue;  // sampled every 5 ms (the KDL energy is the test's cost)
    const double e = energy(arm.q(), arm.dq());
    d.max_abs = std::max(d.max_abs, std::fabs(e - e0));
    d.max_kinetic = std::max(d.max_kinetic, e - energy(arm.q(), ArmVec::Zero()));
    d.max_speed = std::max(d.max_speed, arm.dq().cwiseAbs().maxCoeff());
  }
  return d;
}

ArmVec random_velocity(std::uint64_t seed, double bound) {
  std::mt19937_64 rng(seed);
  ArmVec dq;
  for (int j = 0; j < 7; ++j) dq[j] = std::uniform_real_distribution<double>(-bound, bound)(rng);
  return dq;
}

/// Energy error of semi-implicit Euler at the plant's sub-step and at an 8x finer one: bounded, and shrinking with the
/// step like a first-order method (1/8; an error in the dynamics would not shrink).
void expect_bounded_first_order_drift(double gravity, const ArmVec& q0, const ArmVec& dq0, double seconds,
                                      double bound) {
  const int n = sim::ArmDynamicsConfig{}.substeps;
  const Drift d = energy_drift(gravity, n, q0, dq0, seconds);
  const Drift d8 = energy_drift(gravity, 8 * n, q0, dq0, seconds);
  std::printf("g = %.2f, %.0f s at %.0f us sub-steps: max |E - E0| = %.3e J, peak kinetic %.3f J (%.2e relative), peak "
              "speed %.1f rad/s; at h/8: %.2e relative\n",
              gravity, seconds, 1e6 * kDt / n, d.max_abs, d.max_kinetic, d.relative(), d.max_speed, d8.relative());
  EXPECT_LT(d.relative(), bound);
  EXPECT_LT(d8.max_abs, 0.3 * d.max_abs);
}

TEST(ArmDynamics, UnactuatedFrictionlessChainConservesEnergyWithoutGravity) {
  const ArmVec dq0 = random_velocity(kDynamicsSeed, 1.5);
  expect_bounded_first_order_drift(0.0, ready(), dq0, 5.0, 4e-3);
}

TEST(ArmDynamics, UnactuatedFrictionlessChainConservesEnergyUnderGravity) {
  // No limits: the arm hangs down from the shoulder (near its stable equilibrium) and swings with random rates, so
  // energy moves between kinetic and potential all the time.
  ArmVec q0;
  q0 << 0.0, 2.6, 0.0, -0.4, 0.0, 1.0, 0.0;
  expect_bounded_first_order_drift(9.81, q0, random_velocity(kDynamicsSeed + 1, 1.0), 5.0, 1.5e-2);
}

TEST(ArmDynamics, HoldKeepsTheLatchedPoseWithPayloadAndStopsAMovingArm) {
  sim::ArmDynamics arm;
  ASSERT_EQ(arm.configure(sim::ArmDynamicsConfig{}), Status::kOk);
  ArmVec dq0 = ArmVec::Constant(0.3);
  ASSERT_EQ(arm.reset(ready(), dq0), Status::kOk);
  arm.set_payload_attached(true);
  // 50 ms unheld with zero torque (the arm falls and moves on), then hold: the pose at that instant is kept.
  for (int k = 0; k < 50; ++k) arm.step(ArmVec::Zero(), false, sim::BaseMotion{}, kDt);
  const ArmVec latched = arm.q();
  EXPECT_GT((latched - ready()).cwiseAbs().maxCoeff(), 0.01);
  double max_dev = 0.0;
  for (int k = 0; k < 2000; ++k) {
    arm.step(ArmVec::Constant(50.0), true, sim::BaseMotion{}, kDt);  // the torque command is ignored in hold
    max_dev = std::max(max_dev, (arm.q() - latched).cwiseAbs().maxCoeff());
  }
  std::printf("hold: max deviation %.4f rad while stopping, final %.2e rad, |dq| %.2e rad/s\n", max_dev,
              (arm.q() - latched).cwiseAbs().maxCoeff(), arm.dq().cwiseAbs().maxCoeff());
  EXPECT_LT((arm.q() - latched).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_LT(arm.dq().cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(max_dev, 0.05);
}

TEST(ArmDynamics, AppliedTorqueIsClampedToThePandaLimits) {
  sim::ArmDynamics arm;
  ASSERT_EQ(arm.configure(sim::ArmDynamicsConfig{}), Status::kOk);
  ASSERT_EQ(arm.reset(ready(), ArmVec::Zero()), Status::kOk);
  ArmVec tau;
  tau << 200, -200, 100, -100, 20, -20, 15;
  arm.step(tau, false, sim::BaseMotion{}, kDt);
  EXPECT_TRUE(arm.events().torque_saturated);
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(std::fabs(arm.applied_tau()[j]), panda::kTauMax[j]) << j;
    EXPECT_EQ(std::signbit(arm.applied_tau()[j]), std::signbit(tau[j])) << j;
  }
  arm.step(ArmVec::Constant(1.0), false, sim::BaseMotion{}, kDt);
  EXPECT_FALSE(arm.events().torque_saturated);
}

TEST(ArmDynamics, HardStopHoldsTheJointAtItsLimit) {
  sim::ArmDynamics arm;
  ASSERT_EQ(arm.configure(sim::ArmDynamicsConfig{}), Status::kOk);
  ASSERT_EQ(arm.reset(ready(), ArmVec::Zero()), Status::kOk);
  const wbl::dynamics::GravityModel fw;
  bool stopped = false;
  for (int k = 0; k < 1000; ++k) {
    ArmVec tau;
    wbl::dynamics::gravity_torque(fw, arm.q(), tau);
    tau[6] += 12.0;  // joint 7 driven at its full torque into its upper limit
    arm.step(tau, false, sim::BaseMotion{}, kDt);
    stopped = stopped || arm.events().position_stop;
    EXPECT_LE(arm.q()[6], panda::kQMax[6]);
  }
  EXPECT_TRUE(stopped);
  EXPECT_DOUBLE_EQ(arm.q()[6], panda::kQMax[6]);
  EXPECT_EQ(arm.dq()[6], 0.0);
}

TEST(ArmDynamics, HardStopsNeverAddEnergy) {
  // Frictionless, no gravity: the spinning arm hits several stops; each stop is a plastic impact, so the energy can
  // only fall there (between stops it is conserved up to the integration error of the energy tests).
  sim::ArmDynamicsConfig c = conservative(0.0, sim::ArmDynamicsConfig{}.substeps);
  c.position_limits = true;
  sim::ArmDynamics arm;
  ASSERT_EQ(arm.configure(c), Status::kOk);
  ASSERT_EQ(arm.reset(ready(), random_velocity(kDynamicsSeed + 2, 2.0)), Status::kOk);
  const double e0 = arm.energy();
  int stops = 0;
  double max_rise = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double before = arm.energy();
    arm.step(ArmVec::Zero(), false, sim::BaseMotion{}, kDt);
    if (arm.events().position_stop) {
      ++stops;
      max_rise = std::max(max_rise, arm.energy() - before);
    }
  }
  std::printf("%d steps at a stop; energy %.3f -> %.3f J, max rise over a stop step %.2e J\n", stops, e0, arm.energy(),
              max_rise);
  EXPECT_GT(stops, 10);
  EXPECT_LT(max_rise, 1e-4 * e0);
  EXPECT_LT(arm.energy(), 0.9 * e0);
}

TEST(JointFriction, GazModelIsZeroAtRestOpposesMotionAndSaturatesAtTheIdentifiedLevels) {
  const sim::JointFriction f = sim::JointFriction::gaz2019();
  ArmVec tf;
  sim::friction_torque(f, ArmVec::Zero(), tf);
  EXPECT_LT(tf.cwiseAbs().maxCoeff(), 1e-15);
  sim::friction_torque(f, ArmVec::Constant(2.0), tf);
  for (int j = 0; j < 7; ++j) {
    // The authors' expression (FrictionTorque.cpp): phi1 / (1 + exp(-phi2 (dq + phi3))) - phi1 / (1 + exp(-phi2 phi3)).
    const double expected = f.phi1[j] / (1 + std::exp(-f.phi2[j] * (2.0 + f.phi3[j]))) -
                            f.phi1[j] / (1 + std::exp(-f.phi2[j] * f.phi3[j]));
    EXPECT_NEAR(tf[j], expected, 1e-15);
    EXPECT_GT(tf[j], 0.1) << j;
    EXPECT_LT(tf[j], f.phi1[j]) << j;
  }
  sim::friction_torque(f, ArmVec::Constant(-2.0), tf);
  EXPECT_TRUE((tf.array() < -0.1).all());
}

TEST(ArmDynamics, PayloadUnknownToTheControllerShowsAsTheImpedanceOffsetThatCarriesIt) {
  // Eq. 8 with the firmware's gravity (no payload) around a fixed q*: at rest the plant settles where the spring
  // carries exactly the payload's gravity, Kp (q* - q) = g_payload(q); the firmware and plant links are identical.
  sim::ArmDynamics arm;
  ASSERT_EQ(arm.configure(sim::ArmDynamicsConfig{}), Status::kOk);
  ASSERT_EQ(arm.reset(ready(), ArmVec::Zero()), Status::kOk);
  arm.set_payload_attached(true);
  const wbl::dynamics::GravityModel fw;
  const double kp = 20.0, kd = 8.0;
  const ArmVec q_star = ready();
  for (int k = 0; k < 8000; ++k) {
    ArmVec g;
    wbl::dynamics::gravity_torque(fw, arm.q(), g);
    arm.step(kp * (q_star - arm.q()) - kd * arm.dq() + g, false, sim::BaseMotion{}, kDt);
  }
  sim::ChainWorkspace ws;
  ArmVec g_with, g_without;
  sim::inverse_dynamics(arm.model(), arm.q(), ArmVec::Zero(), ArmVec::Zero(), sim::BaseMotion{}, Vec3(0, 0, -9.81), ws,
                        g_with);
  wbl::dynamics::gravity_torque(fw, arm.q(), g_without);
  const ArmVec spring = kp * (q_star - arm.q());
  std::printf("0.5 kg payload, Kp = 20: droop %.4f rad, spring %.3f Nm vs payload gravity %.3f Nm\n",
              (q_star - arm.q()).cwiseAbs().maxCoeff(), spring.cwiseAbs().maxCoeff(),
              (g_with - g_without).cwiseAbs().maxCoeff());
  EXPECT_LT(arm.dq().cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((spring - (g_with - g_without)).cwiseAbs().maxCoeff(), 1e-5);
  EXPECT_GT((q_star - arm.q()).cwiseAbs().maxCoeff(), 0.05);  // a visible droop at the paper's stiffness
}

// ---- The simulator in dynamic mode ------------------------------------------------------------------------------

sim::SimConfig dynamic_config() {
  sim::SimConfig c = sim::SimConfig::defaults();
  c.arm_model = sim::ArmModel::kDynamic;
  return c;
}

wbl::hal::ArmCommand torque_command(wbl::hal::TimeUs t, const ArmVec& q, const ArmVec& tau) {
  wbl::hal::ArmCommand a{};
  a.timestamp = t;
  for (int j = 0; j < 7; ++j) {
    a.q[j] = q[j];
    a.tau[j] = tau[j];
  }
  return a;
}

double drift_under(double gravity_sign, int steps) {
  sim::Simulator s;
  EXPECT_EQ(s.configure(dynamic_config()), Status::kOk);
  const wbl::dynamics::GravityModel fw;
  const ArmVec q0 = s.arm_q();
  for (int k = 0; k < steps; ++k) {
    ArmVec g;
    wbl::dynamics::gravity_torque(fw, s.arm_q(), g);
    EXPECT_EQ(s.arm_io().write(torque_command(s.clock().now_us(), s.arm_q(), gravity_sign * g)), Status::kOk);
    s.step();
  }
  wbl::hal::ArmState st{};
  EXPECT_EQ(s.arm_io().read(st), Status::kOk);
  for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(st.tau[j], s.arm_dynamics().applied_tau()[j]);  // torque "sensor"
  return (s.arm_q() - q0).cwiseAbs().maxCoeff();
}

TEST(SimulatorDynamicArm, FirmwareGravityCompensationHoldsTheArmAndItsNegationDoesNot) {
  const double held = drift_under(1.0, 1000), none = drift_under(0.0, 100), negated = drift_under(-1.0, 100);
  std::printf("at the ready pose: tau = g -> %.2e rad after 1 s; after 0.1 s tau = 0 -> %.3f rad, tau = -g -> %.3f rad\n",
              held, none, negated);
  EXPECT_LT(held, 1e-9);
  EXPECT_GT(none, 0.02);
  EXPECT_GT(negated, 1.5 * none);
}

TEST(SimulatorDynamicArm, WithoutCommandsTheArmHoldsItsStartPose) {
  sim::Simulator s;
  ASSERT_EQ(s.configure(dynamic_config()), Status::kOk);
  const ArmVec q0 = s.arm_q();
  for (int k = 0; k < 1000; ++k) s.step();
  EXPECT_TRUE(s.arm_holding());
  EXPECT_LT((s.arm_q() - q0).cwiseAbs().maxCoeff(), 1e-9);
}

std::uint64_t run_dynamic_hash() {
  sim::Simulator s;
  EXPECT_EQ(s.configure(dynamic_config()), Status::kOk);
  const wbl::dynamics::GravityModel fw;
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](double d) {
    std::uint64_t b;
    std::memcpy(&b, &d, 8);
    h = (h ^ b) * 1099511628211ull;
  };
  const ArmVec q_ref = s.arm_q();
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    wbl::hal::BaseCommand bc{};
    bc.timestamp = s.clock().now_us();
    bc.vx = 0.8 * std::sin(t);
    bc.wz = 0.5 * std::cos(t);
    (void)s.base_io().write(bc);
    ArmVec q_star = q_ref;
    q_star[0] += 0.3 * std::sin(2 * t);
    q_star[3] += 0.2 * std::sin(3 * t);
    ArmVec g;
    wbl::dynamics::gravity_torque(fw, s.arm_q(), g);
    (void)s.arm_io().write(torque_command(s.clock().now_us(), q_star, 20.0 * (q_star - s.arm_q()) - 8.0 * s.arm_dq() + g));
    s.step();
    for (int j = 0; j < 7; ++j) mix(s.arm_q()[j]), mix(s.arm_dq()[j]);
    for (int i = 0; i < 3; ++i) mix(s.ee_position()[i]);
  }
  return h;
}

TEST(SimulatorDynamicArm, TwoRunsWithTheSameCommandsAreBitIdentical) {
  const std::uint64_t a = run_dynamic_hash(), b = run_dynamic_hash();
  std::printf("hash %016llx\n", static_cast<unsigned long long>(a));
  EXPECT_EQ(a, b);
}

TEST(SimulatorDynamicArm, StepDoesNotAllocate) {
  sim::Simulator s;
  ASSERT_EQ(s.configure(dynamic_config()), Status::kOk);
  const wbl::dynamics::GravityModel fw;
  wbl::hal::BaseCommand bc{};
  bc.vx = 0.5;
  s.step();  // Box2D's first step
  wbl::test::AllocGuard guard;
  for (int k = 0; k < 2000; ++k) {
    bc.timestamp = s.clock().now_us();
    (void)s.base_io().write(bc);
    ArmVec g;
    wbl::dynamics::gravity_torque(fw, s.arm_q(), g);
    (void)s.arm_io().write(torque_command(s.clock().now_us(), s.arm_q(), g + ArmVec::Constant(0.5 * std::sin(k * kDt))));
    s.step();
  }
  sim::ArmDynamics arm;
  guard.disarm();
  ASSERT_EQ(arm.configure(sim::ArmDynamicsConfig{}), Status::kOk);
  ASSERT_EQ(arm.reset(ready(), ArmVec::Zero()), Status::kOk);
  wbl::test::AllocGuard guard2;
  for (int k = 0; k < 2000; ++k) arm.step(ArmVec::Constant(1.0), (k / 100) % 2 == 1, sim::BaseMotion{}, kDt);
  guard2.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
  EXPECT_EQ(guard2.heap_calls(), 0u);
  EXPECT_EQ(guard2.eigen_violations(), 0u);
}

TEST(ArmDynamics, InvalidConfigurationIsRejectedAndLeavesThePlantUnchanged) {
  sim::ArmDynamics arm;
  ASSERT_EQ(arm.configure(sim::ArmDynamicsConfig{}), Status::kOk);
  ASSERT_EQ(arm.reset(ready(), ArmVec::Zero()), Status::kOk);
  sim::ArmDynamicsConfig bad;
  bad.payload.mass = -1.0;
  EXPECT_EQ(arm.configure(bad), Status::kInvalidConfig);
  bad = sim::ArmDynamicsConfig{};
  bad.substeps = 0;
  EXPECT_EQ(arm.configure(bad), Status::kInvalidConfig);
  bad = sim::ArmDynamicsConfig{};
  bad.tau_max[3] = 0.0;
  EXPECT_EQ(arm.configure(bad), Status::kInvalidConfig);
  EXPECT_EQ(arm.reset(ArmVec::Constant(NAN), ArmVec::Zero()), Status::kInvalidArgument);
  EXPECT_EQ(arm.q(), ready());
  EXPECT_DOUBLE_EQ(arm.config().payload.mass, sim::Payload{}.mass);
  sim::SimConfig sc = dynamic_config();
  sc.arm_dynamics.gravity = -1.0;
  EXPECT_EQ(sc.validate(), Status::kInvalidConfig);
}

}  // namespace
