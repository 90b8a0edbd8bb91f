// The message for a skill that would not initialise names the controller configuration's field at fault and does
// not blame the model file.
#include <gtest/gtest.h>

#include <string>

#include "wbl/sim/run/init_text.hpp"

namespace wbl::sim::run {
namespace {

TEST(InitText, AControllerConfigurationErrorNamesTheFieldAndTheCheckNotTheModel) {
  skill::InitError e;
  e.stage = skill::InitStage::kController;
  e.status = Status::kInvalidConfig;
  e.controller = control::ControllerConfigError{control::ControllerConfigProblem::kOutOfRange, "impedance_kp"};
  const std::string m = describe(e, "model.wblm");
  EXPECT_EQ(m, "controller configuration: invalid config, field impedance_kp (out of range)");
}

TEST(InitText, ALaterStageNamesTheModelItRead) {
  skill::InitError e;
  e.stage = skill::InitStage::kTkmp;
  e.status = Status::kNotPositiveDefinite;
  EXPECT_EQ(describe(e, "model.wblm"), "T-KMP init (model.wblm): not positive definite");
}

}  // namespace
}  // namespace wbl::sim::run
