#pragma once
/// @file campaign_report.hpp
/// The campaign's report: the per-family table (stdout and campaign.md), campaign.json (RFC 8259, non-finite
/// numbers as null) with every case, and the folder that holds them with every generated `.scn` file. Nothing in
/// them depends on the number of threads or on this machine's speed (no wall times), so two runs of one campaign
/// give the same files.
#include <cstdint>
#include <string>
#include <vector>

#include "wbl/campaign/campaign_case.hpp"
#include "wbl/campaign/case_runner.hpp"
#include "wbl/campaign/tally.hpp"

namespace wbl::campaign {

/// How the campaign was asked for (stated in both files).
struct CampaignInfo {
  std::uint64_t seed = 1;
  int count = 0;
  std::string families = "all";
  std::string model;  ///< model file path
};

/// The per-family table and the most frequent failed checks (at most `top_checks`), plain text.
[[nodiscard]] std::string tally_table(const CampaignTally& t, int top_checks = 10);
[[nodiscard]] std::string campaign_json(const CampaignInfo& info, const std::vector<CaseResult>& results,
                                        const CampaignTally& t);
[[nodiscard]] std::string campaign_markdown(const CampaignInfo& info, const std::vector<CaseResult>& results,
                                            const CampaignTally& t);

/// Writes every case's `.scn` into `dir` (created). false + *error on a file error.
[[nodiscard]] bool write_case_files(const std::vector<CampaignCase>& cases, const std::string& dir,
                                    std::string* error);
/// Writes campaign.json and campaign.md into `dir` (created).
[[nodiscard]] bool write_campaign_report(const CampaignInfo& info, const std::vector<CaseResult>& results,
                                         const CampaignTally& t, const std::string& dir, std::string* error);

}  // namespace wbl::campaign
