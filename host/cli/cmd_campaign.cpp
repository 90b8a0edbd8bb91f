// `wbl campaign --seed S --n N [--family F] [--jobs J] [--out DIR] [--model FILE] [--quiet]`: N seeded random
// scenarios (host/campaign), each run exactly as `wbl run` runs one, tallied against the campaign's acceptance.
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "commands.hpp"
#include "wbl/campaign/campaign_report.hpp"
#include "wbl/campaign/case_runner.hpp"
#include "wbl/campaign/generator.hpp"
#include "wbl/campaign/tally.hpp"
#include "wbl/sim/run/model_files.hpp"

namespace wbl::cli {
namespace {

void campaign_usage(std::FILE* f) {
  std::fprintf(f,
               "usage: wbl campaign --seed S --n N [--family all|pick|reach|edge] [--jobs J] [--out DIR]\n"
               "                    [--model FILE] [--quiet]\n\n"
               "  --seed S       the campaign's seed (unsigned 64-bit); the same seed gives the same scenarios on\n"
               "                 every platform\n"
               "  --n N          number of cases, 1-100000\n"
               "  --family F     all (default: pick, reach, edge in turn), pick (pick-and-place, the object moved\n"
               "                 1-2 times on the table), reach (grasp off, 1-4 targets left of, right of and behind\n"
               "                 the robot's path, 0.4-1.4 m high) or edge (50 ms apart, during the grasp, after the\n"
               "                 place, the same spot twice, above reach, 3 m high, beyond the wall, inside the table)\n"
               "  --jobs J       runs in parallel, 1-256 (default 1); the results do not depend on it\n"
               "  --out DIR      writes campaign.json, campaign.md and every case as case_NNNN.scn (rerun one with\n"
               "                 `wbl run DIR/case_NNNN.scn`)\n"
               "  --model FILE   learned model file (default %s) and its skill file\n"
               "  --quiet, -q    no line per run; the table only\n\n"
               "Each case is expected to PASS (reachable targets: every check of the run report) or to be refused\n"
               "up front (unreachable targets: the scenario check rejects the file or the skill refuses each one),\n"
               "with no unsafe event (base contact, hand below a table top, EE speed over 1.7 m/s) in any run.\n"
               "exit status: 0 = the acceptance holds (>= 99 %% of the reachable runs pass, every unreachable one is\n"
               "refused up front, no unsafe event), 1 = it does not, 2 = usage error or an unreadable model\n",
               sim::run::default_model_path().c_str());
}

/// Whole number in [lo, hi]; false for anything else.
bool parse_count(const char* s, unsigned long long lo, unsigned long long hi, unsigned long long& out) {
  if (s == nullptr || *s < '0' || *s > '9') return false;
  char* end = nullptr;
  errno = 0;
  const unsigned long long v = std::strtoull(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) return false;
  out = v;
  return true;
}

struct RunLines {
  bool quiet = false;
};

void print_case(const campaign::CaseResult& r, int done, int total, void* user) {
  if (static_cast<const RunLines*>(user)->quiet) return;
  std::printf("  [%*d/%d] %s %-5s %-28s expected %-7s -> %-8s %s%s (%.1f s)\n", total >= 1000 ? 4 : 3, done, total,
              r.file_name.c_str(), campaign::to_string(r.family), r.kind.c_str(), r.reachable ? "pass" : "refused",
              r.ran ? (r.pass ? "PASS" : "FAIL") : "rejected", r.as_expected() ? "as expected" : "NOT as expected",
              r.unsafe() ? ", UNSAFE" : "", r.wall_seconds);
  std::fflush(stdout);
}

}  // namespace

int cmd_campaign(int argc, char** argv) {
  unsigned long long seed = 0, n = 0, jobs = 1;
  bool have_seed = false, have_n = false, quiet = false;
  std::string family_word = "all", out_dir, model_path;
  campaign::FamilySelection families = campaign::FamilySelection::kAll;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : nullptr;
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      campaign_usage(stdout);
      return kExitPass;
    } else if (std::strcmp(a, "--quiet") == 0 || std::strcmp(a, "-q") == 0) {
      quiet = true;
    } else if (std::strcmp(a, "--seed") == 0 && parse_count(v, 0, ~0ull, seed)) {
      have_seed = true, ++i;
    } else if (std::strcmp(a, "--n") == 0 && parse_count(v, 1, 100000, n)) {
      have_n = true, ++i;
    } else if (std::strcmp(a, "--jobs") == 0 && parse_count(v, 1, 256, jobs)) {
      ++i;
    } else if (std::strcmp(a, "--family") == 0 && v != nullptr && campaign::parse_family_selection(v, families)) {
      family_word = argv[++i];
    } else if ((std::strcmp(a, "--out") == 0 || std::strcmp(a, "--model") == 0) && v != nullptr) {
      (a[2] == 'o' ? out_dir : model_path) = argv[++i];
    } else {
      std::fprintf(stderr, "wbl campaign: unknown, incomplete or invalid option '%s'%s%s\n\n", a, v ? " " : "",
                   v ? v : "");
      campaign_usage(stderr);
      return kExitUsage;
    }
  }
  if (!have_seed || !have_n) {
    std::fprintf(stderr, "wbl campaign: --seed and --n are required\n\n");
    campaign_usage(stderr);
    return kExitUsage;
  }
  if (model_path.empty()) model_path = sim::run::default_model_path();
  auto model = std::make_unique<model::ModelImage>();
  std::string err;
  // The skill file beside the model is checked here too, so that a bad one stops the campaign before its first
  // case (each case's runner reads it again at setup).
  skill::SkillConfig model_skill;
  if (!sim::run::load_model_file(model_path, *model, &err) ||
      !sim::run::load_model_skill(model_path, model_skill, nullptr, &err)) {
    std::fprintf(stderr, "wbl campaign: %s\n", err.c_str());
    return kExitUsage;
  }

  campaign::GeneratorOptions gen;
  gen.seed = seed;
  gen.count = static_cast<int>(n);
  gen.families = families;
  const std::vector<campaign::CampaignCase> cases = campaign::generate_campaign(gen);
  if (!out_dir.empty() && !campaign::write_case_files(cases, out_dir, &err)) {
    std::fprintf(stderr, "wbl campaign: %s\n", err.c_str());
    return kExitUsage;
  }
  if (!quiet) {
    std::printf("wbl campaign: seed %llu, %llu cases, family %s, %llu job(s), model %s%s%s\n", seed, n,
                family_word.c_str(), jobs, model_path.c_str(), out_dir.empty() ? "" : ", cases in ",
                out_dir.c_str());
    std::fflush(stdout);
  }
  RunLines lines{quiet};
  const auto wall0 = std::chrono::steady_clock::now();
  const std::vector<campaign::CaseResult> results =
      campaign::run_cases(cases, *model, model_path, static_cast<int>(jobs), &print_case, &lines);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const campaign::CampaignTally t = campaign::tally(results);

  const campaign::CampaignInfo info{seed, static_cast<int>(n), family_word, model_path};
  if (!out_dir.empty() && !campaign::write_campaign_report(info, results, t, out_dir, &err)) {
    std::fprintf(stderr, "wbl campaign: %s\n", err.c_str());
    return kExitUsage;
  }
  std::printf("\n%s", campaign::tally_table(t).c_str());
  std::printf("\n%llu runs in %.1f s wall (%.2f s per run, %llu job(s))%s%s\n", n, wall,
              n > 0 ? wall / static_cast<double>(n) : 0.0, jobs, out_dir.empty() ? "" : "; report in ",
              out_dir.empty() ? "" : (out_dir + "/campaign.md").c_str());
  return t.accepted ? kExitPass : kExitChecksFailed;
}

}  // namespace wbl::cli
