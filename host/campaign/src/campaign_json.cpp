// campaign.json: the request, the tally and every case, written by hand (the project has no JSON library); strings
// escaped per RFC 8259 §7, numbers with %.9g, non-finite ones as null.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "wbl/campaign/campaign_report.hpp"

namespace wbl::campaign {
namespace {

std::string quoted(const std::string& s) {
  std::string o = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      o += '\\';
      o += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
    } else {
      o += ch;
    }
  }
  o += '"';
  return o;
}

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

const char* boolean(bool b) { return b ? "true" : "false"; }

std::string string_list(const std::vector<std::string>& v) {
  std::string o = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) o += ", ";
    o += quoted(v[i]);
  }
  o += "]";
  return o;
}

void family_object(std::ostringstream& o, const FamilyTally& f) {
  o << "{\"family\": " << quoted(f.family) << ", \"runs\": " << f.runs << ", \"reachable\": " << f.reachable
    << ", \"reachable_passed\": " << f.reachable_passed << ", \"reachable_passed_percent\": "
    << num(f.reachable > 0 ? f.pass_percent() : std::nan("")) << ", \"unreachable\": " << f.unreachable
    << ", \"refused_up_front\": " << f.refused_up_front << ", \"rejected_by_scenario_check\": " << f.rejected
    << ", \"base_contact_runs\": " << f.base_contact_runs << ", \"hand_below_table_runs\": "
    << f.hand_below_table_runs << ", \"ee_speed_runs\": " << f.ee_speed_runs << "}";
}

void case_object(std::ostringstream& o, const CaseResult& r) {
  o << "{\"index\": " << r.index << ", \"file\": " << quoted(r.file_name) << ", \"family\": "
    << quoted(to_string(r.family)) << ", \"kind\": " << quoted(r.kind) << ", \"reachable\": " << boolean(r.reachable)
    << ", \"rejected\": " << boolean(r.rejected) << ", \"rejection\": " << quoted(r.rejection)
    << ", \"ran\": " << boolean(r.ran) << ", \"verdict\": " << quoted(r.ran ? (r.pass ? "pass" : "fail") : "rejected")
    << ", \"as_expected\": " << boolean(r.as_expected()) << ", \"failed_checks\": " << string_list(r.failed_checks)
    << ", \"refusals\": " << r.refusals << ", \"refusal_reasons\": " << string_list(r.refusal_reasons)
    << ", \"refused_up_front\": " << boolean(r.refused_up_front) << ", \"unsafe\": {\"base_contact\": "
    << boolean(r.unsafe_base_contact) << ", \"hand_below_table\": " << boolean(r.unsafe_hand_below_table)
    << ", \"ee_speed\": " << boolean(r.unsafe_ee_speed) << "}, \"max_ee_speed_mps\": " << num(r.max_ee_speed)
    << ", \"base_contact_ticks\": " << r.base_contact_ticks << ", \"min_hand_table_height_m\": "
    << num(r.min_hand_table_height) << ", \"worst_target_error_m\": " << num(r.worst_target_error)
    << ", \"duration_s\": " << num(r.duration) << ", \"log_hash\": " << quoted(r.log_hash) << "}";
}

}  // namespace

std::string campaign_json(const CampaignInfo& info, const std::vector<CaseResult>& results, const CampaignTally& t) {
  std::ostringstream o;
  o << "{\n  \"seed\": " << info.seed << ",\n  \"count\": " << info.count << ",\n  \"families\": "
    << quoted(info.families) << ",\n  \"model\": " << quoted(info.model) << ",\n  \"accepted\": "
    << boolean(t.accepted) << ",\n  \"verdict\": " << quoted(t.verdict) << ",\n  \"unsafe_runs\": " << t.unsafe_runs
    << ",\n  \"tally\": [";
  for (std::size_t i = 0; i < t.families.size(); ++i) {
    o << (i > 0 ? ",\n    " : "\n    ");
    family_object(o, t.families[i]);
  }
  o << "\n  ],\n  \"failed_checks\": [";
  for (std::size_t i = 0; i < t.failed_checks.size(); ++i) {
    o << (i > 0 ? ", " : "") << "{\"check\": " << quoted(t.failed_checks[i].first)
      << ", \"runs\": " << t.failed_checks[i].second << "}";
  }
  o << "],\n  \"cases\": [";
  for (std::size_t i = 0; i < results.size(); ++i) {
    o << (i > 0 ? ",\n    " : "\n    ");
    case_object(o, results[i]);
  }
  o << "\n  ]\n}\n";
  return o.str();
}

}  // namespace wbl::campaign
