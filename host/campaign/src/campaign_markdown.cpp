// The campaign's table (stdout and campaign.md), campaign.md, and the files of the report folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "wbl/campaign/campaign_report.hpp"

namespace wbl::campaign {
namespace {

std::string fmt(const char* f, double v) {
  if (!std::isfinite(v)) return "-";
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string o;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) o += sep;
    o += v[i];
  }
  return o;
}

bool write_file(const std::filesystem::path& path, const std::string& text, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  f << text;
  f.close();
  if (!f) {
    if (error) *error = "cannot write " + path.string();
    return false;
  }
  return true;
}

bool make_dir(const std::string& dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    if (error) *error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  return true;
}

}  // namespace

std::string tally_table(const CampaignTally& t, int top_checks) {
  std::ostringstream o;
  o << "| family | runs | reachable | reachable passed | % | unreachable | refused up front | base-contact runs | "
       "hand-below-table runs | EE > 1.7 m/s runs |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : t.families) {
    o << "| " << f.family << " | " << f.runs << " | " << f.reachable << " | " << f.reachable_passed << " | "
      << (f.reachable > 0 ? fmt("%.1f", f.pass_percent()) : std::string("-")) << " | " << f.unreachable << " | "
      << f.refused_up_front << " | " << f.base_contact_runs << " | " << f.hand_below_table_runs << " | "
      << f.ee_speed_runs << " |\n";
  }
  o << "\nmost frequent failed checks (runs):\n";
  if (t.failed_checks.empty()) o << "  none\n";
  for (std::size_t i = 0; i < t.failed_checks.size() && static_cast<int>(i) < top_checks; ++i) {
    o << "  " << t.failed_checks[i].second << "  " << t.failed_checks[i].first << "\n";
  }
  o << "\n" << t.verdict << "\n";
  return o.str();
}

std::string campaign_markdown(const CampaignInfo& info, const std::vector<CaseResult>& results,
                              const CampaignTally& t) {
  std::ostringstream o;
  o << "# Scenario campaign: seed " << info.seed << ", " << info.count << " cases, family " << info.families
    << "\n\nModel `" << info.model << "`. Rerun one case with `wbl run <case file>` (the files are next to this one).\n"
    << "A reachable case is expected to PASS (every check of the run report); an unreachable one to be refused up "
       "front (the scenario check rejects the file, or the skill refuses each unreachable target) with nothing "
       "unsafe.\n\n**"
    << t.verdict << "**\n\n"
    << tally_table(t, 1000) << "\n## Cases\n\n"
    << "| case | family | kind | expected | verdict | as expected | failed checks | refusals | max EE speed (m/s) | "
       "base contact ticks | min hand height over table (m) | worst target error (m) |\n"
    << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    o << "| `" << r.file_name << "` | " << to_string(r.family) << " | " << r.kind << " | "
      << (r.reachable ? "pass" : "refused") << " | "
      << (r.ran ? std::string(r.pass ? "PASS" : "FAIL") : std::string("rejected: ").append(r.rejection)) << " | "
      << (r.as_expected() ? "yes" : "**no**") << " | " << joined(r.failed_checks, "; ") << " | "
      << joined(r.refusal_reasons, "; ") << " | " << (r.ran ? fmt("%.3f", r.max_ee_speed) : "-") << " | "
      << (r.ran ? std::to_string(r.base_contact_ticks) : "-") << " | "
      << (r.ran ? fmt("%.4f", r.min_hand_table_height) : "-") << " | "
      << (r.ran ? fmt("%.4f", r.worst_target_error) : "-") << " |\n";
  }
  return o.str();
}

bool write_case_files(const std::vector<CampaignCase>& cases, const std::string& dir, std::string* error) {
  if (!make_dir(dir, error)) return false;
  for (const auto& c : cases) {
    if (!write_file(std::filesystem::path(dir) / c.file_name, c.text, error)) return false;
  }
  return true;
}

bool write_campaign_report(const CampaignInfo& info, const std::vector<CaseResult>& results, const CampaignTally& t,
                           const std::string& dir, std::string* error) {
  if (!make_dir(dir, error)) return false;
  const std::filesystem::path d(dir);
  return write_file(d / "campaign.json", campaign_json(info, results, t), error) &&
         write_file(d / "campaign.md", campaign_markdown(info, results, t), error);
}

}  // namespace wbl::campaign
