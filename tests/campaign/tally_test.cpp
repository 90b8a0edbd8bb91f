// The campaign's acceptance: >= 99 % of the reachable runs pass, every unreachable one is refused up front, and no
// run has an unsafe event; each condition alone turns it down. And the table counts what it says.
#include <gtest/gtest.h>

#include "wbl/campaign/campaign_report.hpp"
#include "wbl/campaign/tally.hpp"

namespace wbl::campaign {
namespace {

CaseResult reachable_pass(int i, Family f = Family::kPick) {
  CaseResult r;
  r.index = i;
  r.family = f;
  r.reachable = true;
  r.ran = true;
  r.pass = true;
  return r;
}

CaseResult unreachable_refused(int i) {
  CaseResult r;
  r.index = i;
  r.family = Family::kEdge;
  r.reachable = false;
  r.ran = true;
  r.pass = false;
  r.refused_up_front = true;
  r.refusals = 1;
  r.failed_checks = {"targets refused"};
  return r;
}

std::vector<CaseResult> good_campaign(int n_reachable) {
  std::vector<CaseResult> v;
  for (int i = 0; i < n_reachable; ++i) v.push_back(reachable_pass(i, i % 2 ? Family::kReach : Family::kPick));
  v.push_back(unreachable_refused(n_reachable));
  return v;
}

TEST(CampaignTally, HoldsWhenEveryReachableRunPassesAndEveryUnreachableIsRefused) {
  const CampaignTally t = tally(good_campaign(100));
  EXPECT_TRUE(t.accepted) << t.verdict;
  ASSERT_EQ(t.families.size(), 4u);  // pick, reach, edge, all
  EXPECT_EQ(t.families.back().family, "all");
  EXPECT_EQ(t.families.back().runs, 101);
  EXPECT_EQ(t.families.back().reachable_passed, 100);
  EXPECT_EQ(t.families[0].runs + t.families[1].runs + t.families[2].runs, 101);
  EXPECT_EQ(t.families[2].refused_up_front, 1);
  ASSERT_EQ(t.failed_checks.size(), 1u);
  EXPECT_EQ(t.failed_checks[0].first, "targets refused");
}

TEST(CampaignTally, NinetyNinePercentIsEnoughAndLessIsNot) {
  auto v = good_campaign(100);
  v[3].pass = false;
  EXPECT_TRUE(tally(v).accepted) << "99 of 100";
  v[4].pass = false;
  EXPECT_FALSE(tally(v).accepted) << "98 of 100";
}

TEST(CampaignTally, AnUnreachableTargetNotRefusedUpFrontFails) {
  auto v = good_campaign(10);
  v.back().refused_up_front = false;
  EXPECT_FALSE(tally(v).accepted);
}

TEST(CampaignTally, AnyUnsafeEventFailsEvenInAnUnreachableRun) {
  for (int which = 0; which < 3; ++which) {
    auto v = good_campaign(10);
    CaseResult& r = v.back();
    (which == 0 ? r.unsafe_base_contact : which == 1 ? r.unsafe_hand_below_table : r.unsafe_ee_speed) = true;
    const CampaignTally t = tally(v);
    EXPECT_FALSE(t.accepted) << which;
    EXPECT_EQ(t.unsafe_runs, 1);
    const FamilyTally& all = t.families.back();
    EXPECT_EQ(all.base_contact_runs + all.hand_below_table_runs + all.ee_speed_runs, 1);
  }
}

TEST(CampaignTally, FailedChecksAreCountedMostFrequentFirst) {
  auto v = good_campaign(4);
  v[0].pass = v[1].pass = v[2].pass = false;
  v[0].failed_checks = {"EE speed", "base footprint touching an obstacle"};
  v[1].failed_checks = {"EE speed"};
  v[2].failed_checks = {"EE speed", "base footprint touching an obstacle"};
  const CampaignTally t = tally(v);
  ASSERT_GE(t.failed_checks.size(), 3u);
  EXPECT_EQ(t.failed_checks[0], (std::pair<std::string, int>{"EE speed", 3}));
  EXPECT_EQ(t.failed_checks[1], (std::pair<std::string, int>{"base footprint touching an obstacle", 2}));
  const std::string table = tally_table(t);
  EXPECT_NE(table.find("| all | 5 | 4 | 1 | 25.0 | 1 | 1 |"), std::string::npos) << table;
  EXPECT_NE(table.find("DOES NOT HOLD"), std::string::npos);
}

}  // namespace
}  // namespace wbl::campaign
