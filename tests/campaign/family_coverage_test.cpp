// Each family covers what it claims: the pick family's moves on the table top before the grasp, with no via times
// and no skill overrides; the reach family's 1-4 targets, 0.4-1.4 m high, left of, right of and behind the path, in
// free space and in time for the learned span; every edge kind, with the unreachable ones marked unreachable.
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>

#include "wbl/campaign/generator.hpp"
#include "wbl/skill/goal_policy.hpp"

namespace wbl::campaign {
namespace {

std::vector<CampaignCase> family(FamilySelection f, int n, std::uint64_t seed = 1) {
  GeneratorOptions o;
  o.seed = seed;
  o.count = n;
  o.families = f;
  return generate_campaign(o);
}

TEST(CampaignPickFamily, MovesTheObjectOnceOrTwiceOnTheTableTopBeforeTheGrasp) {
  const world::Obstacle table = lab_table();
  const TaskTiming timing{};
  std::set<std::size_t> counts;
  for (const auto& c : family(FamilySelection::kPick, 60)) {
    ASSERT_TRUE(c.parsed) << c.parse_error;
    const sim::Scenario& s = c.scenario;
    EXPECT_TRUE(c.reachable);
    EXPECT_TRUE(scenario_accepted(c.text, c.file_name, nullptr)) << c.text;
    EXPECT_TRUE(s.overrides.empty()) << c.file_name << ": no tuning keys";
    EXPECT_TRUE((s.object_start - kPickPointA).norm() < 1e-9);
    ASSERT_TRUE(s.has_place);
    EXPECT_TRUE((s.place - kPlacePointB).norm() < 1e-9);
    EXPECT_EQ(s.place_via, 0.0);
    counts.insert(s.moves.size());
    for (const auto& m : s.moves) {
      EXPECT_EQ(m.t_via, 0.0) << "no via times";
      EXPECT_EQ(m.intent, hal::TargetIntent::kDefault);
      EXPECT_LT(m.t, timing.t_pick);
      EXPECT_TRUE(over_box(table, m.position[0], m.position[1], -0.0494)) << c.file_name;
      EXPECT_GE(m.position[2], table.top_z + 0.0295);
      EXPECT_LE(m.position[2], table.top_z + 0.1005);
    }
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{1, 2}));
}

TEST(CampaignReachFamily, ReachesOneToFourTargetsLeftRightAndBehindInFreeSpace) {
  const TaskTiming timing{};
  const Vec3 along = Vec3(kPickPointA[0], kPickPointA[1], 0.0).normalized();
  const Vec3 left(-along[1], along[0], 0.0);
  std::set<std::size_t> counts;
  std::map<std::string, int> sectors;
  double z_min = 1e9, z_max = -1e9;
  int unreachable = 0;
  for (const auto& c : family(FamilySelection::kReach, 60)) {
    ASSERT_TRUE(c.parsed) << c.parse_error;
    const sim::Scenario& s = c.scenario;
    ASSERT_EQ(s.overrides.size(), 1u) << c.text;
    EXPECT_EQ(s.overrides[0].key, "grasp");
    EXPECT_EQ(s.overrides[0].value, "off");
    EXPECT_TRUE(scenario_accepted(c.text, c.file_name, nullptr)) << c.text;
    counts.insert(s.moves.size());
    Vec3 from = kEeStart;
    bool all_reachable = true;
    for (std::size_t m = 0; m < s.moves.size(); ++m) {
      const Vec3& p = s.moves[m].position;
      const std::string& where = c.moves[m].where;
      ++sectors[where];
      const Vec3 flat(p[0], p[1], 0.0);
      if (where == "left") {
        EXPECT_GT(flat.dot(left), 0.5) << c.file_name;
      }
      if (where == "right") {
        EXPECT_LT(flat.dot(left), -0.5) << c.file_name;
      }
      if (where == "behind") {
        EXPECT_LT(flat.dot(along), -0.3) << c.file_name;
      }
      EXPECT_FALSE(over_box(lab_table(), p[0], p[1], 0.0)) << c.file_name;
      EXPECT_EQ(s.moves[m].t_via, 0.0);
      z_min = std::min(z_min, p[2]);
      z_max = std::max(z_max, p[2]);
      EXPECT_EQ(c.moves[m].reachable, p[2] <= max_tcp_height());
      all_reachable = all_reachable && c.moves[m].reachable;
      // The skill's own via time for this reach (from the previous target) lies inside the learned span, and the
      // person moves again only after it.
      const double via = s.moves[m].t + auto_reach_lead(from, p);
      EXPECT_LT(via, timing.span_end) << c.file_name;
      if (m + 1 < s.moves.size()) {
        EXPECT_GT(s.moves[m + 1].t, via) << c.file_name;
      }
      EXPECT_LT(via, s.duration);
      if (c.moves[m].reachable) from = p;
    }
    EXPECT_EQ(c.reachable, all_reachable);
    if (!c.reachable) ++unreachable;
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{1, 2, 3, 4}));
  EXPECT_EQ(sectors.size(), 3u);
  for (const auto& [name, n] : sectors) EXPECT_GE(n, 10) << name;
  EXPECT_GE(z_min, 0.4);
  EXPECT_LT(z_min, 0.5);
  EXPECT_LE(z_max, 1.4);
  EXPECT_GT(z_max, 1.3);
  EXPECT_GT(unreachable, 0) << "heights above the Panda's reach are drawn and marked";
}

TEST(CampaignEdgeFamily, CoversEveryKindAndMarksTheUnreachableOnes) {
  const TaskTiming timing{};
  const world::Obstacle table = lab_table();
  std::set<EdgeKind> kinds;
  for (const auto& c : family(FamilySelection::kEdge, 2 * kEdgeKindCount)) {
    ASSERT_TRUE(c.parsed) << c.parse_error;
    kinds.insert(c.edge);
    const auto& mv = c.scenario.moves;
    ASSERT_FALSE(mv.empty());
    const bool accepted = scenario_accepted(c.text, c.file_name, nullptr);
    switch (c.edge) {
      case EdgeKind::kTwoMoves50ms:
        ASSERT_EQ(mv.size(), 2u);
        EXPECT_NEAR(mv[1].t - mv[0].t, 0.05, 1e-9);
        EXPECT_TRUE(c.reachable);
        break;
      case EdgeKind::kMoveDuringGrasp:
        EXPECT_NEAR(mv[0].t, timing.t_pick, 0.3005);
        EXPECT_GE((mv[0].position - kPickPointA).norm(), 0.0495);
        EXPECT_LE((mv[0].position - kPickPointA).norm(), 0.2505);
        EXPECT_TRUE(c.reachable);
        break;
      case EdgeKind::kMoveAfterPlace:
        EXPECT_GT(mv[0].t, timing.t_place);
        // Reachable exactly when the skill's shortest reach lead still fits in the learned span.
        EXPECT_EQ(c.reachable, mv[0].t + wbl::skill::kMinReachLead <= timing.span_end) << mv[0].t;
        break;
      case EdgeKind::kSameSpotTwice:
        ASSERT_EQ(mv.size(), 2u);
        EXPECT_EQ(mv[0].position, mv[1].position);
        EXPECT_GT(mv[1].t, mv[0].t);
        EXPECT_TRUE(c.reachable);
        break;
      case EdgeKind::kAboveReach:
        EXPECT_GT(mv[0].position[2], max_tcp_height());
        EXPECT_FALSE(c.reachable);
        break;
      case EdgeKind::kThreeMetresHigh:
        EXPECT_EQ(mv[0].position[2], 3.0);
        EXPECT_FALSE(c.reachable);
        break;
      case EdgeKind::kBeyondWall:
        EXPECT_GT(mv[0].position[0], 5.5 + 0.85);
        EXPECT_FALSE(c.reachable);
        break;
      case EdgeKind::kInsideTable:
        EXPECT_TRUE(over_box(table, mv[0].position[0], mv[0].position[1], 0.0));
        EXPECT_LT(mv[0].position[2], table.top_z);
        EXPECT_FALSE(c.reachable);
        EXPECT_FALSE(accepted) << "the world check rejects a target inside the table";
        break;
    }
    if (c.edge != EdgeKind::kInsideTable) {
      EXPECT_TRUE(accepted) << c.text;
    }
    EXPECT_EQ(c.kind, to_string(c.edge));
    EXPECT_NE(c.text.find(c.reachable ? "Expected: PASS" : "Expected: refused up front"), std::string::npos);
  }
  EXPECT_EQ(kinds.size(), static_cast<std::size_t>(kEdgeKindCount));
}

}  // namespace
}  // namespace wbl::campaign
