#pragma once
/// @file tally.hpp
/// The campaign's counts per family and its acceptance: at least 99 % of the reachable runs pass, every unreachable
/// one is refused up front, and no run has an unsafe event (base contact, hand below a table top, EE over 1.7 m/s).
#include <string>
#include <utility>
#include <vector>

#include "wbl/campaign/case_runner.hpp"

namespace wbl::campaign {

inline constexpr double kRequiredPassFraction = 0.99;

struct FamilyTally {
  std::string family;            ///< "pick", "reach", "edge" or "all"
  int runs = 0;
  int reachable = 0;
  int reachable_passed = 0;
  int unreachable = 0;
  int refused_up_front = 0;      ///< of the unreachable ones
  int rejected = 0;              ///< of all: parser or world check (subset of refused up front when unreachable)
  int base_contact_runs = 0;
  int hand_below_table_runs = 0;
  int ee_speed_runs = 0;
  [[nodiscard]] double pass_percent() const noexcept {
    return reachable > 0 ? 100.0 * reachable_passed / reachable : 0.0;
  }
};

struct CampaignTally {
  std::vector<FamilyTally> families;  ///< the families present, in Family order, then "all"
  /// Failed check names over every run, most frequent first (ties by name), with their run counts.
  std::vector<std::pair<std::string, int>> failed_checks;
  int unsafe_runs = 0;                ///< runs with at least one unsafe event
  bool accepted = false;              ///< the acceptance (file comment)
  std::string verdict;                ///< one line: why it holds or not
};

[[nodiscard]] CampaignTally tally(const std::vector<CaseResult>& results);

}  // namespace wbl::campaign
