#include "wbl/campaign/case_runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <thread>

#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/runner.hpp"

namespace wbl::campaign {
namespace {

/// The report's check of that name; a missing one counts as failed, so that a renamed check shows up as unsafe
/// rather than silently as safe.
bool check_failed(const sim::run::Summary& s, const char* name) {
  for (const auto& c : s.checks) {
    if (c.name == name) return !c.pass;
  }
  return true;
}

std::string refusal_reason(const sim::run::RunEvent& e) {
  std::string r = e.move_index >= 0 ? std::string("move ").append(std::to_string(e.move_index + 1)) : std::string("start object");
  r += ": ";
  r += skill::to_string(e.goal.refusal);
  if (e.goal.placement != world::PlacementReason::kNone) {
    r += " (";
    r += world::to_string(e.goal.placement);
    r += ")";
  }
  return r;
}

void take_summary(const CampaignCase& c, const sim::run::Summary& s, const sim::run::Runner& runner, CaseResult& r) {
  r.ran = true;
  r.pass = s.success();
  for (const auto& check : s.checks) {
    if (!check.pass) r.failed_checks.push_back(check.name);
  }
  std::vector<bool> refused(c.moves.size(), false);
  for (const auto& e : runner.events()) {
    if (e.goal.role != hal::TargetRole::kObject || ok(e.goal.status)) continue;
    ++r.refusals;
    r.refusal_reasons.push_back(refusal_reason(e));
    if (e.move_index >= 0 && static_cast<std::size_t>(e.move_index) < refused.size()) {
      refused[static_cast<std::size_t>(e.move_index)] = true;
    }
  }
  r.refused_up_front = true;
  for (std::size_t m = 0; m < c.moves.size(); ++m) {
    if (!c.moves[m].reachable && !refused[m]) r.refused_up_front = false;
  }
  r.unsafe_base_contact = check_failed(s, kBaseContactCheck);
  r.unsafe_hand_below_table = check_failed(s, kHandTableCheck);
  r.unsafe_ee_speed = check_failed(s, kEeSpeedCheck);
  r.max_ee_speed = s.max_ee_speed;
  r.base_contact_ticks = s.touching_ticks;
  r.min_hand_table_height = s.min_hand_table_height > 1e8 ? std::nan("") : s.min_hand_table_height;
  for (const auto& t : s.targets) {
    if (t.required) r.worst_target_error = std::max(r.worst_target_error, t.min_distance);
  }
  r.log_hash = s.log_hash;
}

}  // namespace

CaseResult run_case(const CampaignCase& c, const model::ModelImage& model, const std::string& model_path) {
  const auto wall0 = std::chrono::steady_clock::now();
  CaseResult r;
  r.index = c.index;
  r.family = c.family;
  r.kind = c.kind;
  r.file_name = c.file_name;
  r.reachable = c.reachable;
  r.duration = c.scenario.duration;
  if (!c.parsed) {
    r.rejected = true;
    r.rejection = c.parse_error;
  } else {
    auto runner = std::make_unique<sim::run::Runner>();
    sim::run::RunOptions options{};
    options.keep_log = true;  // the report's checks read the whole log
    std::string error;
    if (!runner->setup(c.scenario, model, model_path, options, &error)) {
      r.rejected = true;
      r.rejection = error;
    } else {
      runner->run();
      take_summary(c, sim::run::summarize(*runner), *runner, r);
    }
  }
  if (r.rejected) r.refused_up_front = true;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

std::vector<CaseResult> run_cases(const std::vector<CampaignCase>& cases, const model::ModelImage& model,
                                  const std::string& model_path, int jobs, CaseDone on_done, void* user) {
  std::vector<CaseResult> results(cases.size());
  std::atomic<std::size_t> next{0};
  std::mutex report_mutex;
  int done = 0;
  auto worker = [&] {
    for (std::size_t i = next++; i < cases.size(); i = next++) {
      results[i] = run_case(cases[i], model, model_path);
      const std::lock_guard<std::mutex> lock(report_mutex);
      ++done;
      if (on_done != nullptr) on_done(results[i], done, static_cast<int>(cases.size()), user);
    }
  };
  const int n_threads = std::clamp(jobs, 1, std::max(1, static_cast<int>(cases.size())));
  std::vector<std::thread> threads;
  for (int k = 1; k < n_threads; ++k) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return results;
}

}  // namespace wbl::campaign
