// A small campaign end to end: `wbl campaign --seed 1 --n 3 --family reach --out DIR` writes valid JSON whose counts
// add up, one .scn a case, exits with the acceptance it reports, and gives the same report on 1 and 2 threads.
// And the runner's reading of a run: a shipped scenario that passes every check counts as passed and safe, a file
// the world check rejects as refused up front, a target the skill refuses as refused with its reason.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "json_check.hpp"
#include "wbl/campaign/campaign_report.hpp"
#include "wbl/campaign/case_runner.hpp"
#include "wbl/campaign/generator.hpp"
#include "wbl/campaign/tally.hpp"
#include "wbl/sim/run/model_files.hpp"

namespace wbl::campaign {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream o;
  o << f.rdbuf();
  return o.str();
}

const std::string& model_path() {
  static const std::string path = sim::run::default_model_path();
  return path;
}

const model::ModelImage& model() {
  static const auto m = [] {
    auto d = std::make_unique<model::ModelImage>();
    std::string err;
    EXPECT_TRUE(sim::run::load_model_file(model_path(), *d, &err)) << err;
    return d;
  }();
  return *m;
}

std::vector<CampaignCase> reach_cases() {
  GeneratorOptions o;
  o.seed = 1;
  o.count = 3;
  o.families = FamilySelection::kReach;
  return generate_campaign(o);
}

TEST(CampaignEndToEnd, ProgramWritesValidJsonWhoseCountsAddUpAndExitsWithItsAcceptance) {
  const fs::path dir = fs::temp_directory_path() / ("wbl_campaign_e2e_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string cmd = std::string(WBL_CLI_PROGRAM) + " campaign --seed 1 --n 3 --family reach --jobs 2 --quiet --out " +
                          dir.string() + " > " + (dir.string() + ".stdout") + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status)) << cmd;
  const int code = WEXITSTATUS(status);
  const std::string text = read_text(dir / "campaign.json");
  test::Json j;
  std::string err;
  ASSERT_TRUE(test::parse_json(text, j, &err)) << err << "\n" << text;
  EXPECT_EQ(code, j["accepted"].boolean ? 0 : 1) << "exit status follows the reported acceptance";
  EXPECT_EQ(j["count"].number, 3.0);
  ASSERT_EQ(j["cases"].array.size(), 3u);
  ASSERT_EQ(j["tally"].array.size(), 2u);  // reach, all
  const test::Json& all = j["tally"].array.back();
  EXPECT_EQ(all["family"].string, "all");
  EXPECT_EQ(all["runs"].number, 3.0);
  EXPECT_EQ(all["reachable"].number + all["unreachable"].number, all["runs"].number);
  double reachable = 0, passed = 0, refused = 0, unreachable = 0, base = 0, speed = 0;
  for (std::size_t i = 0; i < j["cases"].array.size(); ++i) {
    const test::Json& c = j["cases"].array[i];
    EXPECT_EQ(c["index"].number, double(i)) << "sorted by case index";
    EXPECT_EQ(c["family"].string, "reach");
    EXPECT_TRUE(fs::exists(dir / c["file"].string)) << c["file"].string;
    EXPECT_EQ(c["failed_checks"].array.empty(), c["verdict"].string == "pass");
    const bool r = c["reachable"].boolean;
    reachable += r;
    unreachable += !r;
    passed += r && c["verdict"].string == "pass";
    refused += !r && c["refused_up_front"].boolean;
    base += c["unsafe"]["base_contact"].boolean;
    speed += c["unsafe"]["ee_speed"].boolean;
    EXPECT_EQ(c["unsafe"]["ee_speed"].boolean, c["max_ee_speed_mps"].number > 1.7);
    EXPECT_EQ(c["unsafe"]["base_contact"].boolean, c["base_contact_ticks"].number > 0);
  }
  EXPECT_EQ(all["reachable"].number, reachable);
  EXPECT_EQ(all["reachable_passed"].number, passed);
  EXPECT_EQ(all["unreachable"].number, unreachable);
  EXPECT_EQ(all["refused_up_front"].number, refused);
  EXPECT_EQ(all["base_contact_runs"].number, base);
  EXPECT_EQ(all["ee_speed_runs"].number, speed);
  EXPECT_NE(read_text(dir / "campaign.md").find(j["verdict"].string), std::string::npos);

  // The same campaign in this process on one thread gives the program's file (two threads) byte for byte.
  const std::vector<CaseResult> one = run_cases(reach_cases(), model(), model_path(), 1);
  const CampaignInfo info{1, 3, "reach", sim::run::default_model_path()};
  EXPECT_EQ(campaign_json(info, one, tally(one)), text);
  for (const auto& c : reach_cases()) EXPECT_EQ(read_text(dir / c.file_name), c.text);
  fs::remove_all(dir);
  fs::remove(dir.string() + ".stdout");
}

TEST(CampaignEndToEnd, ResultsDoNotDependOnTheNumberOfThreads) {
  const auto cases = reach_cases();
  const auto a = run_cases(cases, model(), model_path(), 1), b = run_cases(cases, model(), model_path(), 3);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i].index, static_cast<int>(i));
    EXPECT_EQ(a[i].log_hash, b[i].log_hash);
    EXPECT_FALSE(a[i].log_hash.empty());
    EXPECT_EQ(a[i].failed_checks, b[i].failed_checks);
  }
}

TEST(CampaignEndToEnd, AShippedScenarioThatPassesCountsAsPassedAndSafe) {
  // ablation_with passes every check (README); the runner must see that through the report's check names.
  CampaignCase c;
  c.file_name = "ablation_with.scn";
  c.text = read_text(fs::path(WBL_SOURCE_DIR) / "host/data/scenarios/ablation_with.scn");
  const sim::ScenarioResult r = sim::parse_scenario(c.text, c.file_name);
  ASSERT_TRUE(r.ok) << r.error;
  c.parsed = true;
  c.scenario = r.scenario;
  const CaseResult res = run_case(c, model(), model_path());
  ASSERT_TRUE(res.ran);
  EXPECT_TRUE(res.pass);
  EXPECT_TRUE(res.failed_checks.empty());
  EXPECT_FALSE(res.unsafe());
  EXPECT_TRUE(res.as_expected());
  EXPECT_LT(res.max_ee_speed, 1.7);
  EXPECT_EQ(res.base_contact_ticks, 0u);
}

TEST(CampaignEndToEnd, UnreachableTargetsAreCountedAsRefusedUpFront) {
  GeneratorOptions o;
  o.seed = 1;
  o.count = kEdgeKindCount;
  o.families = FamilySelection::kEdge;
  const auto cases = generate_campaign(o);
  const CaseResult inside = run_case(cases[static_cast<int>(EdgeKind::kInsideTable)], model(), model_path());
  EXPECT_TRUE(inside.rejected);
  EXPECT_FALSE(inside.ran);
  EXPECT_NE(inside.rejection.find("inside table"), std::string::npos) << inside.rejection;
  EXPECT_TRUE(inside.refused_up_front);
  EXPECT_TRUE(inside.as_expected());
  const CaseResult high = run_case(cases[static_cast<int>(EdgeKind::kThreeMetresHigh)], model(), model_path());
  ASSERT_TRUE(high.ran);
  EXPECT_FALSE(high.pass);
  EXPECT_EQ(high.refusals, 1);
  ASSERT_EQ(high.refusal_reasons.size(), 1u);
  // 3 m is above the lab's 2.5 m walls, the top of the skill's workspace (skill_workspace, skill_config.hpp): the
  // goal policy refuses it before the reach check.
  EXPECT_NE(high.refusal_reasons[0].find("move 1: target outside the workspace"), std::string::npos)
      << high.refusal_reasons[0];
  EXPECT_TRUE(high.refused_up_front);
}

TEST(CampaignEndToEnd, AnObjectTakenFromTheHandIsPickedAgainWhereItIsAndStillPlaced) {
  // Edge family "move during the grasp" (seed 2026 case 5): the person takes the bottle out of the closing gripper
  // and puts it 21 cm away. The skill picks it again there (timed like a reach, the demonstrated pick time being
  // past) and moves the place via-point by the demonstrated pick-to-place interval; the run passes every check.
  CampaignCase c;
  c.file_name = "taken_from_the_hand.scn";
  c.text = "name = taken_from_the_hand\nduration = 27\nobject_start = 3.687 0.423 0.930\n"
           "place = 3.730 0.970 0.930\nbase_start = 0 0 0\nmove = 20.002 3.495 0.279 0.930\n";
  const sim::ScenarioResult r = sim::parse_scenario(c.text, c.file_name);
  ASSERT_TRUE(r.ok) << r.error;
  c.parsed = true;
  c.scenario = r.scenario;
  const CaseResult res = run_case(c, model(), model_path());
  ASSERT_TRUE(res.ran);
  std::string failed;
  for (const std::string& f : res.failed_checks) failed += f + "; ";
  EXPECT_TRUE(res.pass) << failed;
  EXPECT_FALSE(res.unsafe());
  EXPECT_EQ(res.refusals, 0);
}

}  // namespace
}  // namespace wbl::campaign
