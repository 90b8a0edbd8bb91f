// The generator is a pure function of (seed, count, families): bit-identical texts for one seed, different ones for
// another, case i independent of the count, an explicit PRNG with known outputs, and every file one `wbl run` reads.
#include <gtest/gtest.h>

#include <cstdint>
#include <set>
#include <string>

#include "wbl/campaign/generator.hpp"
#include "wbl/campaign/prng.hpp"

namespace wbl::campaign {
namespace {

std::vector<CampaignCase> cases(std::uint64_t seed, int n, FamilySelection f = FamilySelection::kAll) {
  GeneratorOptions o;
  o.seed = seed;
  o.count = n;
  o.families = f;
  return generate_campaign(o);
}

/// FNV-1a 64 over every case's text.
std::uint64_t texts_hash(const std::vector<CampaignCase>& cs) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const auto& c : cs) {
    for (const char ch : c.text) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001b3ull;
  }
  return h;
}

TEST(CampaignPrng, SplitMix64GivesTheReferenceImplementationsOutputs) {
  // Vigna's splitmix64.c from state 0: the first two outputs.
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(r.next(), 0x6E789E6AA1B965F4ull);
}

TEST(CampaignPrng, UnitMapsTheTop53BitsExactly) {
  SplitMix64 a(42), b(42);
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t bits = b.next();
    const double u = a.unit();
    EXPECT_EQ(u, static_cast<double>(bits >> 11) / 9007199254740992.0);
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  SplitMix64 c(7);
  for (int i = 0; i < 1000; ++i) {
    const int k = c.integer(1, 4);
    EXPECT_GE(k, 1);
    EXPECT_LE(k, 4);
  }
}

TEST(CampaignGenerator, SameSeedGivesIdenticalScenarioTexts) {
  const auto a = cases(1, 24), b = cases(1, 24);
  ASSERT_EQ(a.size(), 24u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].text, b[i].text) << a[i].file_name;
}

TEST(CampaignGenerator, DifferentSeedsGiveDifferentScenarios) {
  const auto a = cases(1, 24), b = cases(2, 24);
  int same = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // The comment and name lines carry the seed; compare what the person does.
    const auto moves = [](const CampaignCase& c) {
      std::string s;
      for (const auto& m : c.moves) s += std::to_string(m.t) + " " + std::to_string(m.position[0]) + "\n";
      return s;
    };
    if (moves(a[i]) == moves(b[i])) ++same;
  }
  EXPECT_EQ(same, 0);
}

TEST(CampaignGenerator, CaseIDoesNotDependOnTheCampaignSize) {
  const auto small = cases(5, 7), large = cases(5, 40);
  for (std::size_t i = 0; i < small.size(); ++i) EXPECT_EQ(small[i].text, large[i].text) << i;
}

TEST(CampaignGenerator, TextsAreThoseOfTheReferenceBuild) {
  // A generator change that moves any sampled number changes this hash (update it deliberately, with the reason;
  // last: pick-and-place runs last 10 s longer (time to walk around the table and back), and a move after the
  // place counts as in time only if the skill's distance-based reach lead fits in the span);
  // a platform whose build gives another hash is not bit-reproducible.
  EXPECT_EQ(texts_hash(cases(1, 9)), 0xf5c9437b8308a9c4ull) << std::hex << texts_hash(cases(1, 9));
}

TEST(CampaignGenerator, EveryGeneratedFileParsesAndNamesItsCase) {
  for (const FamilySelection f :
       {FamilySelection::kAll, FamilySelection::kPick, FamilySelection::kReach, FamilySelection::kEdge}) {
    const auto cs = cases(11, 40, f);
    std::set<std::string> names;
    for (const auto& c : cs) {
      const sim::ScenarioResult r = sim::parse_scenario(c.text, c.file_name);
      ASSERT_TRUE(r.ok) << r.error << "\n" << c.text;
      EXPECT_TRUE(c.parsed);
      EXPECT_EQ(r.scenario.moves.size(), c.moves.size()) << c.file_name;
      EXPECT_TRUE(names.insert(r.scenario.name).second) << r.scenario.name;
      char file[32];
      std::snprintf(file, sizeof file, "case_%04d.scn", c.index);
      EXPECT_EQ(c.file_name, file);
      EXPECT_NE(c.text.find("rerun: wbl run " + c.file_name), std::string::npos);
    }
  }
}

TEST(CampaignGenerator, AllCyclesPickReachEdge) {
  const auto cs = cases(3, 9);
  for (const auto& c : cs) EXPECT_EQ(static_cast<int>(c.family), c.index % 3) << c.file_name;
}

TEST(CampaignGenerator, FamilyWordsParseAndOthersDoNot) {
  FamilySelection f = FamilySelection::kAll;
  EXPECT_TRUE(parse_family_selection("reach", f));
  EXPECT_EQ(f, FamilySelection::kReach);
  EXPECT_TRUE(parse_family_selection("edge", f));
  EXPECT_EQ(f, FamilySelection::kEdge);
  EXPECT_FALSE(parse_family_selection("Reach", f));
  EXPECT_FALSE(parse_family_selection("", f));
  EXPECT_EQ(f, FamilySelection::kEdge);
}

}  // namespace
}  // namespace wbl::campaign
