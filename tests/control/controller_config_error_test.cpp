// Controller::configure() names the field and the check of a configuration it refuses (ControllerConfigError),
// resets the error on success and keeps working without one.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "wbl/control/controller.hpp"

namespace {

using wbl::Status;
using wbl::control::Controller;
using wbl::control::ControllerConfig;
using wbl::control::ControllerConfigError;
using wbl::control::ControllerConfigProblem;

struct Case {
  const char* what;
  std::function<void(ControllerConfig&)> mutate;
  const char* field;
  ControllerConfigProblem problem;
};

TEST(ControllerConfigError, EachRefusedConfigurationNamesItsFieldAndTheCheckItFailed) {
  using P = ControllerConfigProblem;
  const Case cases[] = {
      {"dt 0", [](ControllerConfig& c) { c.dt = 0.0; }, "dt", P::kOutOfRange},
      {"dt NaN", [](ControllerConfig& c) { c.dt = NAN; }, "dt", P::kNonFinite},
      {"mount NaN", [](ControllerConfig& c) { c.mount.z = NAN; }, "mount", P::kRejected},
      {"unknown tip", [](ControllerConfig& c) { c.ee_tip = static_cast<wbl::kinematics::Tip>(9); }, "ee_tip",
       P::kUnknownValue},
      {"clik kp 0", [](ControllerConfig& c) { c.clik_kp[3] = 0.0; }, "clik_kp", P::kOutOfRange},
      {"clik kv Inf", [](ControllerConfig& c) { c.clik_kv[0] = INFINITY; }, "clik_kv", P::kNonFinite},
      {"filter tau < 0", [](ControllerConfig& c) { c.ee_velocity_filter_tau = -0.01; }, "ee_velocity_filter_tau",
       P::kOutOfRange},
      {"feed-forward < 0", [](ControllerConfig& c) { c.clik_velocity_feedforward = -1.0; },
       "clik_velocity_feedforward", P::kOutOfRange},
      {"reflection", [](ControllerConfig& c) { c.ee_rotation.col(0) *= -1.0; }, "ee_rotation", P::kNotARotation},
      {"EE rotation NaN", [](ControllerConfig& c) { c.ee_rotation(1, 2) = NAN; }, "ee_rotation", P::kNonFinite},
      {"q_min NaN", [](ControllerConfig& c) { c.limits.q_min[0] = NAN; }, "limits.q_min", P::kNonFinite},
      {"ddq_max NaN", [](ControllerConfig& c) { c.limits.ddq_max[9] = NAN; }, "limits.ddq_max", P::kNonFinite},
      {"q_min > q_max", [](ControllerConfig& c) { c.limits.q_min[2] = c.limits.q_max[2] + 0.1; }, "limits.q_min",
       P::kEmptyRange},
      {"dq_min > 0", [](ControllerConfig& c) { c.limits.dq_min[4] = 0.1; }, "limits.dq_min", P::kOutOfRange},
      {"dq_max < 0", [](ControllerConfig& c) { c.limits.dq_max[0] = -0.1; }, "limits.dq_max", P::kOutOfRange},
      {"dq_min = dq_max = 0", [](ControllerConfig& c) { c.limits.dq_min[5] = c.limits.dq_max[5] = 0.0; },
       "limits.dq_min", P::kEmptyRange},
      {"ddq_min >= 0", [](ControllerConfig& c) { c.limits.ddq_min[7] = 30.0; }, "limits.ddq_min", P::kOutOfRange},
      {"ddq_max 0", [](ControllerConfig& c) { c.limits.ddq_max[1] = 0.0; }, "limits.ddq_max", P::kOutOfRange},
      {"margin 0.5", [](ControllerConfig& c) { c.limit_margin = 0.5; }, "limit_margin", P::kOutOfRange},
      {"posture outside", [](ControllerConfig& c) { c.q_posture[3] = 0.5; }, "q_posture", P::kOutsideLimits},
      {"impedance kd Inf", [](ControllerConfig& c) { c.impedance_kd[0] = INFINITY; }, "impedance_kd",
       P::kNonFinite},
      {"tau_max < 0", [](ControllerConfig& c) { c.tau_max[4] = -12.0; }, "tau_max", P::kOutOfRange},
      {"negative link mass", [](ControllerConfig& c) { c.gravity.links[0].mass = -1.0; }, "gravity", P::kRejected},
      {"posture weight NaN", [](ControllerConfig& c) { c.posture_weight = NAN; }, "posture_weight", P::kNonFinite},
      {"unknown level-2 target",
       [](ControllerConfig& c) { c.level2_target = static_cast<wbl::control::Level2Target>(7); }, "level2_target",
       P::kUnknownValue},
      {"level-2 gain above 1/dt", [](ControllerConfig& c) { c.level2_gain = 1.01 / c.dt; }, "level2_gain",
       P::kOutOfRange},
      {"workspace inverted", [](ControllerConfig& c) { c.workspace.ee_z_min = 2.0, c.workspace.ee_z_max = 1.0; },
       "workspace", P::kRejected},
      {"obstacle count -1", [](ControllerConfig& c) { c.obstacles.count = -1; }, "obstacles", P::kRejected},
      {"footprint length 0", [](ControllerConfig& c) { c.collision.footprint.length = 0.0; }, "collision",
       P::kRejected},
      {"resync yaw 0", [](ControllerConfig& c) { c.resync_base_yaw = 0.0; }, "resync_base_yaw", P::kOutOfRange},
      {"hqp max_iterations 0", [](ControllerConfig& c) { c.hqp.max_iterations = 0; }, "hqp", P::kRejected},
  };
  Controller ctrl;
  for (const Case& k : cases) {
    ControllerConfig c;
    k.mutate(c);
    ControllerConfigError e;
    EXPECT_EQ(ctrl.configure(c, &e), Status::kInvalidConfig) << k.what;
    EXPECT_STREQ(e.field, k.field) << k.what;
    EXPECT_EQ(e.problem, k.problem) << k.what << ": " << wbl::control::to_string(e.problem);
    EXPECT_NE(std::string(wbl::control::to_string(e.problem)), "unknown") << k.what;
    EXPECT_FALSE(ctrl.ready()) << k.what;
  }
}

TEST(ControllerConfigError, AnAcceptedConfigurationResetsTheErrorAndNoErrorPointerIsNeeded) {
  Controller ctrl;
  ControllerConfig bad;
  bad.resync_arm = NAN;
  ControllerConfigError e;
  ASSERT_EQ(ctrl.configure(bad, &e), Status::kInvalidConfig);
  EXPECT_STREQ(e.field, "resync_arm");
  EXPECT_EQ(ctrl.configure(bad), Status::kInvalidConfig);  // no error asked for
  EXPECT_EQ(ctrl.configure(ControllerConfig{}, &e), Status::kOk);
  EXPECT_EQ(e.problem, ControllerConfigProblem::kNone);
  EXPECT_STREQ(e.field, "");
}

TEST(ControllerConfigError, TheFirstFailingCheckInConfigureOrderIsNamed) {
  // Both dt and the HQP settings are bad: dt is checked first, the HQP settings (by the solver) last.
  Controller ctrl;
  ControllerConfig c;
  c.dt = -1.0;
  c.hqp.max_iterations = 0;
  ControllerConfigError e;
  EXPECT_EQ(ctrl.configure(c, &e), Status::kInvalidConfig);
  EXPECT_STREQ(e.field, "dt");
}

}  // namespace
