// The shipped reactive pick-and-place closed loop (Algorithm 1 + HQP + eq. 8) on the torque-driven arm: eq. 8's torques
// drive the plant, the 0.5 kg bottle is unknown to the controller. The numbers are printed so the test output
// documents them (README "Dynamic arm").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/runner.hpp"
#include "shipped_sim_model.hpp"

namespace wbl::sim::run {
namespace {

const std::string& model_path() { return test::shipped_sim_model_path(); }
const model::ModelImage& model() { return test::shipped_sim_model(); }

Scenario dynamic_pick_and_place() {
  auto r = load_scenario(std::string(WBL_SOURCE_DIR) + "/host/data/scenarios/reactive_pick_and_place.scn");
  EXPECT_TRUE(r.ok) << r.error;
  r.scenario.dynamic_arm = true;
  return r.scenario;
}

struct Result {
  Summary summary;
  std::uint64_t hash = 0;
  double max_lag = 0.0;  ///< [rad] max over joints and ticks of |q_a* - q_a|
};

Result run(const Scenario& sc) {
  Runner r;
  std::string err;
  EXPECT_TRUE(r.setup(sc, model(), model_path(), RunOptions{}, &err)) << err;
  r.run();
  Result out;
  out.summary = summarize(r);
  out.hash = r.hash().value();
  for (std::size_t i = 0; i < r.log().size(); ++i) {
    const TickRow row = r.log()[i];
    for (int j = 0; j < kArmDof; ++j) out.max_lag = std::max(out.max_lag, std::fabs(row[k_qc1 + j] - row[k_q1 + j]));
  }
  const Summary& s = out.summary;
  std::printf("RMSE EE (%.4f, %.4f, %.4f) m; grasp at %.2f s, velocity error %.4f m/s; placed %d, error %.4f m; "
              "max |q* - q| %.3f rad; torque-saturated ticks %llu; hash %s\n",
              s.rmse_ee_position[0], s.rmse_ee_position[1], s.rmse_ee_position[2], s.t_grasp, s.pick_velocity_error,
              s.placed ? 1 : 0, s.place_error_xy, out.max_lag,
              static_cast<unsigned long long>(s.counters.torque_saturated_ticks), s.log_hash.c_str());
  return out;
}

TEST(DynamicArm, PapersGainsGraspAtTheContactVelocityAndPlaceTheUnknownPayload) {
  const Result a = run(dynamic_pick_and_place());
  const Summary& s = a.summary;
  EXPECT_TRUE(s.grasped);
  EXPECT_LT(s.pick_velocity_error, 0.03);
  EXPECT_TRUE(s.placed);
  EXPECT_LT(s.place_error_xy, 0.03);
  EXPECT_EQ(s.counters.torque_saturated_ticks, 0u);
  EXPECT_GT(a.max_lag, 0.05);  // the joints really lag q* (the kinematic arm: < 0.001 rad)
  EXPECT_LT(a.max_lag, 0.2);   // but stay below the controller's resynchronisation threshold

  const Result b = run(dynamic_pick_and_place());
  EXPECT_EQ(a.hash, b.hash);  // deterministic
}

TEST(DynamicArm, StifferGainsCarryAndPlaceAOneKilogramPayload) {
  Scenario sc = dynamic_pick_and_place();
  sc.payload = 1.0;
  sc.overrides.push_back(SkillOverride{"impedance_kp", "200 200 200 200 100 100 50", 0});
  sc.overrides.push_back(SkillOverride{"impedance_kd", "20 20 20 20 8 8 4", 0});
  const Result a = run(sc);
  EXPECT_TRUE(a.summary.placed);
  EXPECT_LT(a.summary.place_error_xy, 0.03);
  EXPECT_LT(a.max_lag, 0.05);
  EXPECT_EQ(a.summary.counters.resync_ticks, 0u);
}

}  // namespace
}  // namespace wbl::sim::run
