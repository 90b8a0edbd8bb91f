#include "wbl/campaign/tally.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

namespace wbl::campaign {
namespace {

void add(FamilyTally& t, const CaseResult& r) {
  ++t.runs;
  if (r.reachable) {
    ++t.reachable;
    if (r.pass) ++t.reachable_passed;
  } else {
    ++t.unreachable;
    if (r.refused_up_front) ++t.refused_up_front;
  }
  if (r.rejected) ++t.rejected;
  if (r.unsafe_base_contact) ++t.base_contact_runs;
  if (r.unsafe_hand_below_table) ++t.hand_below_table_runs;
  if (r.unsafe_ee_speed) ++t.ee_speed_runs;
}

}  // namespace

CampaignTally tally(const std::vector<CaseResult>& results) {
  CampaignTally out;
  FamilyTally all{"all"};
  for (const Family f : {Family::kPick, Family::kReach, Family::kEdge}) {
    FamilyTally t{to_string(f)};
    for (const auto& r : results) {
      if (r.family == f) add(t, r);
    }
    if (t.runs > 0) out.families.push_back(t);
  }
  std::map<std::string, int> checks;
  for (const auto& r : results) {
    add(all, r);
    if (r.unsafe()) ++out.unsafe_runs;
    for (const auto& c : r.failed_checks) ++checks[c];
  }
  out.families.push_back(all);
  out.failed_checks.assign(checks.begin(), checks.end());
  std::stable_sort(out.failed_checks.begin(), out.failed_checks.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  const bool passes = all.reachable_passed >= kRequiredPassFraction * all.reachable;
  const bool refuses = all.refused_up_front == all.unreachable;
  out.accepted = passes && refuses && out.unsafe_runs == 0;
  char line[256];
  std::snprintf(line, sizeof line,
                "acceptance %s: reachable passed %d/%d (%.1f %%, need >= %.0f %%), unreachable refused up front %d/%d, "
                "runs with an unsafe event %d (need 0)",
                out.accepted ? "HOLDS" : "DOES NOT HOLD", all.reachable_passed, all.reachable, all.pass_percent(),
                100.0 * kRequiredPassFraction, all.refused_up_front, all.unreachable, out.unsafe_runs);
  out.verdict = line;
  return out;
}

}  // namespace wbl::campaign
