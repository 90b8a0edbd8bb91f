#include "tick_source.hpp"

#if WBL_HAVE_SIM_RUN
#include "wbl/sim/run/runner.hpp"
#include "wbl/sim/scenario.hpp"
#endif

namespace wbl::rt::budget {

#if WBL_HAVE_SIM_RUN
namespace {

class ScenarioSource final : public TickSource {
 public:
  bool init(const std::string& path, const std::string& model_path, std::string* error) {
    sim::ScenarioResult sr = sim::load_scenario(path);
    if (!sr.ok) {
      *error = sr.error;
      return false;
    }
    scenario_ = sr.scenario;
    std::string mp = !model_path.empty() ? model_path
                     : !scenario_.model.empty() ? scenario_.model
                                                : sim::run::default_model_path();
    auto model = std::make_unique<model::ModelImage>();  // read only by the runner's setup
    if (!sim::run::load_model_file(mp, *model, error)) return false;
    sim::run::RunOptions opt;
    opt.keep_log = false;  // hash only: the loop under test, not the logger
    return runner_.setup(scenario_, *model, mp, opt, error);
  }
  std::string name() const override { return scenario_.name; }
  std::size_t tick_count() const override { return runner_.tick_count(); }
  std::size_t index() const override { return runner_.tick_index(); }
  bool done() const override { return runner_.done(); }
  void control_tick() override { runner_.tick(); }
  void after_tick() override {}
  bool last_was_update() const override { return runner_.last_row()[sim::run::k_goal_update] != 0.0; }
  int last_hqp_iterations() const override { return static_cast<int>(runner_.last_row()[sim::run::k_hqp_iters]); }
  int hqp_iteration_bound() const override { return control::ControllerConfig{}.hqp.max_iterations; }

 private:
  sim::Scenario scenario_{};
  sim::run::Runner runner_;
};

}  // namespace

std::unique_ptr<TickSource> make_scenario_source(const std::string& scenario, const std::string& model,
                                                 std::string* error) {
  auto s = std::make_unique<ScenarioSource>();
  if (!s->init(scenario, model, error)) return nullptr;
  return s;
}
#else
std::unique_ptr<TickSource> make_scenario_source(const std::string&, const std::string&, std::string* error) {
  *error = "this build has no scenario runner (wbl::sim_run not built)";
  return nullptr;
}
#endif

}  // namespace wbl::rt::budget
