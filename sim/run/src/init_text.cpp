#include "wbl/sim/run/init_text.hpp"

#include <cstdio>

namespace wbl::sim::run {

std::string describe(const skill::InitError& e, const std::string& model_path, const Scenario* scenario) {
  if (e.stage == skill::InitStage::kController) {  // built from the skill configuration, not from the model
    return std::string(skill::to_string(e.stage)) + ": " + to_string(e.status) + ", field " + e.controller.field +
           " (" + control::to_string(e.controller.problem) + ")";
  }
  if (e.stage != skill::InitStage::kConfig) {
    return std::string(skill::to_string(e.stage)) + " (" + model_path + "): " + to_string(e.status);
  }
  std::string m;
  if (scenario != nullptr) {
    for (const SkillOverride& o : scenario->overrides) {
      if (o.key == e.config.field) m = scenario->file + ":" + std::to_string(o.line) + ": ";
    }
  }
  m += std::string(skill::to_string(e.stage)) + ": " + skill::to_string(e.config.problem) + ", field " +
       e.config.field;
  if (e.config.problem == skill::SkillProblem::kOutOfRange ||
      e.config.problem == skill::SkillProblem::kKernelLengthForModel) {
    char b[160];
    std::snprintf(b, sizeof b, " = %.6g (allowed [%.6g, %.6g])", e.config.found, e.config.min, e.config.max);
    m += b;
  }
  return m;
}

}  // namespace wbl::sim::run
