#pragma once
/// @file case_runner.hpp
/// Runs generated cases exactly as `wbl run` runs a scenario (sim::run::Runner with the model and its skill file,
/// then sim::run::summarize) and keeps what the campaign tallies. The verdict and every figure come from the run
/// report's checks (wbl/sim/run/report.hpp); nothing is judged here that the report does not judge.
#include <cstdint>
#include <string>
#include <vector>

#include "wbl/campaign/campaign_case.hpp"
#include "wbl/model/model.hpp"

namespace wbl::campaign {

/// Names of the report's safety checks the campaign counts as unsafe events.
inline constexpr const char* kBaseContactCheck = "base footprint touching an obstacle";
inline constexpr const char* kHandTableCheck = "hand height over a table top";
inline constexpr const char* kEeSpeedCheck = "EE speed";

struct CaseResult {
  int index = 0;
  Family family = Family::kPick;
  std::string kind;
  std::string file_name;
  bool reachable = true;       ///< the generator's expectation (CampaignCase::reachable)
  /// Rejected before the run: the parser or the world check (`wbl run` would exit 2); `rejection` says why.
  bool rejected = false;
  std::string rejection;
  bool ran = false;            ///< the simulation ran (not rejected)
  bool pass = false;           ///< the report's verdict: every check passed
  std::vector<std::string> failed_checks;  ///< names of the checks that failed, in report order
  int refusals = 0;                        ///< targets the skill refused
  std::vector<std::string> refusal_reasons;  ///< "move 2: unreachable (target too high for the arm)"
  /// Every move the generator marked unreachable was refused by the skill when it arrived, or the file rejected.
  bool refused_up_front = false;
  bool unsafe_base_contact = false;  ///< the base-contact check failed
  bool unsafe_hand_below_table = false;  ///< the hand-over-table check failed
  bool unsafe_ee_speed = false;      ///< the EE speed check failed (> 1.7 m/s)
  double max_ee_speed = 0.0;         ///< [m/s]
  std::uint32_t base_contact_ticks = 0;
  double min_hand_table_height = 0.0;  ///< [m] lowest hand point over a table top (NaN: never over a table)
  double worst_target_error = 0.0;     ///< [m] largest min |EE - target| over the required targets (0: none)
  double duration = 0.0;               ///< [s] simulated
  std::string log_hash;                ///< FNV-1a of the run's log (determinism)
  double wall_seconds = 0.0;           ///< [s] this machine, not part of the report files

  [[nodiscard]] bool unsafe() const noexcept {
    return unsafe_base_contact || unsafe_hand_below_table || unsafe_ee_speed;
  }
  /// The expected outcome: a reachable case passes; an unreachable one is refused up front with nothing unsafe.
  [[nodiscard]] bool as_expected() const noexcept {
    return reachable ? pass : (refused_up_front && !unsafe());
  }
};

/// One case (thread-safe: its own runner; the model is only read) with `model`, parsed from the file `model_path`
/// (its skill file is the one beside that file).
[[nodiscard]] CaseResult run_case(const CampaignCase& c, const model::ModelImage& model, const std::string& model_path);

/// Every case on `jobs` threads (at least 1); results in case order, whatever the number of threads. `on_done` (if
/// given) is called once per finished case, from the worker threads, one call at a time.
/// Each run owns its simulator, skill and log; what runs share is only read (the model). One exception outside this
/// project: Box2D 2.4.1 counts b2Distance / b2TimeOfImpact calls in unsynchronised global statistics (b2_gjkCalls,
/// b2_toiCalls, ...), which concurrent runs update together. The solver never reads them, so no result depends on
/// them (campaign_end_to_end_test compares the log hashes of 1 and 3 threads), but a thread sanitizer reports them.
using CaseDone = void (*)(const CaseResult& result, int done, int total, void* user);
[[nodiscard]] std::vector<CaseResult> run_cases(const std::vector<CampaignCase>& cases,
                                                const model::ModelImage& model, const std::string& model_path,
                                                int jobs,
                                                CaseDone on_done = nullptr, void* user = nullptr);

}  // namespace wbl::campaign
