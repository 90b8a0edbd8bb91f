// Scenario files: the world and the person, plus named skill overrides; every bad field is named with the file and
// line in the error; the shipped files parse; overrides land in the skill configuration or are refused by the
// skill's own field table.
#include <gtest/gtest.h>

#include <filesystem>

#include "wbl/sim/scenario.hpp"

namespace wbl::sim {
namespace {

const char* kGood =
    "# comment\n"
    "name = demo\n"
    "description = a test scenario\n"
    "duration = 31.0   # s\n"
    "time_rate = 0.84\n"
    "base_tracking = off\n"
    "grasp = on\n"
    "place = 3.73 0.97 0.93 via 28\n"
    "move = 4.0 1.799 0.699 1.017 via 12.5 reach\n"
    "move = 15.0 3.678 0.563 0.930 pick\n"
    "move = 20.0 3.6 0.5 0.93\n";

TEST(ScenarioParser, ParsesTheWorldThePersonAndTheOverrides) {
  const auto r = parse_scenario(kGood, "good.scn");
  ASSERT_TRUE(r.ok) << r.error;
  const Scenario& s = r.scenario;
  EXPECT_EQ(s.name, "demo");
  EXPECT_DOUBLE_EQ(s.duration, 31.0);
  EXPECT_TRUE(s.has_place);
  EXPECT_DOUBLE_EQ(s.place_via, 28.0);
  ASSERT_EQ(s.moves.size(), 3u);
  EXPECT_EQ(s.moves[0].intent, hal::TargetIntent::kReach);
  EXPECT_DOUBLE_EQ(s.moves[0].t_via, 12.5);
  EXPECT_DOUBLE_EQ(s.moves[0].position[1], 0.699);
  EXPECT_EQ(s.moves[1].intent, hal::TargetIntent::kPick);
  EXPECT_DOUBLE_EQ(s.moves[1].t_via, 0.0) << "no via: the skill chooses";
  EXPECT_EQ(s.moves[2].intent, hal::TargetIntent::kDefault);
  EXPECT_EQ(s.moves[1].line, 10);
  ASSERT_EQ(s.overrides.size(), 3u);
  skill::SkillConfig c;
  std::string err;
  ASSERT_TRUE(apply_overrides(s, c, &err)) << err;
  EXPECT_DOUBLE_EQ(c.time_rate, 0.84);
  EXPECT_FALSE(c.base_tracking);
  const auto named = describe_differences(c, skill::SkillConfig{});
  ASSERT_EQ(named.size(), 2u) << "grasp = on is the default: not an override";
  EXPECT_EQ(named[0], "time_rate = 0.84");
  EXPECT_EQ(named[1], "base_tracking = off");
}

struct BadCase {
  const char* text;
  const char* expect;  // substring of the error
};

TEST(ScenarioParser, EveryBadFieldIsNamedWithFileAndLine) {
  const BadCase cases[] = {
      {"name = a\nduration = abc\n", "bad.scn:2: duration: 'abc' is not a number"},
      {"name = a\nduration = 5\ntable = 1 1.005 0 1 0.7\n",
       "bad.scn:3: table: a side of 0.005 m: the simulator needs every side thicker than 0.02 m (Box2D's polygon skin)"},
      {"name = a\nduration = -1\n", "bad.scn:2: duration: -1 s is not in (0, 600] s"},
      {"name = a b\nduration = 1\n", "bad.scn:1: name: must be one word"},
      {"name = ../../x\nduration = 1\n", "bad.scn:1: name: must be one word of letters"},
      {"name = a\nduration = 5\nduration = 6\n", "bad.scn:3: duration: given twice"},
      {"name = a\nduration = 5\nplace = 1 2\n", "bad.scn:3: place: expected 3 numbers"},
      {"name = a\nduration = 5\nplace = 1 2 3 4\n", "bad.scn:3: place: expected '<x> <y> <z> [via <t>]'"},
      {"name = a\nduration = 5\nplace = 1 2 3 via 9\n", "bad.scn:3: place via: 9 s is not before the end"},
      {"name = a\nduration = 5\nobject_start = 1 x 3\n", "bad.scn:3: object_start: 'x' is not a finite number"},
      {"name = a\nduration = 5\nobject_start = 1 2 nan\n", "bad.scn:3: object_start: 'nan' is not a finite number"},
      {"name = a\nduration = 5\nobject_start = 1 2 9\n", "bad.scn:3: object_start z: 9 m is outside [0, 3] m"},
      {"name = a\nduration = 5\nbase_start = 1 2\n", "bad.scn:3: base_start: expected 3 numbers"},
      {"name = a\nduration = 5\nbase_start = 0 0 1e39\n", "bad.scn:3: base_start yaw: 1e+39 rad is outside"},
      {"name = a\nduration = 5\nbase_start = 0 0 1e20\n", "bad.scn:3: base_start yaw: 1e+20 rad is outside"},
      {"name = a\nduration = 5\narm_lag = 3\n", "bad.scn:3: arm_lag: 3 s is outside [0, 1] s"},
      {"name = a\nduration = 5\nspeed = 3\n", "bad.scn:3: speed: unknown field"},
      {"name = a\nduration = 5\njust words\n", "bad.scn:3: just: expected 'key = value'"},
      {"name = a\nduration = 5\nplace =\n", "bad.scn:3: place: missing value"},
      {"name = a\nduration = 9\nmove = 1 2 3\n", "bad.scn:3: move: expected 4 numbers"},
      {"name = a\nduration = 9\nmove = 1 2 3 1 at 4 reach\n", "bad.scn:3: move: expected 'via <t>', 'reach' or 'pick'"},
      {"name = a\nduration = 9\nmove = 1 2 3 1 via x reach\n", "bad.scn:3: move: 'via' needs a time"},
      {"name = a\nduration = 9\nmove = 1 2 3 1 via 4 grab\n", "bad.scn:3: move: expected 'via <t>', 'reach' or 'pick', got 'grab'"},
      {"name = a\nduration = 9\nmove = 1 2 3 1 via 0.5 reach\n", "bad.scn:3: move: via time 0.5 s must be later"},
      {"name = a\nduration = 9\nmove = 1 2 3 5 via 4 reach\n", "bad.scn:3: move z: 5 m is outside [0, 3] m"},
      {"name = a\nduration = 9\nmove = 1 99 3 1 via 4 reach\n", "bad.scn:3: move x: 99 m is outside [-20, 20] m"},
      {"name = a\nduration = 9\nmove = 1 2 3 1 via 4 pick fast\n", "bad.scn:3: move: trailing 'fast'"},
      {"name = a\nduration = 9\nmove = 5 2 3 1 via 6 reach\nmove = 2 2 3 1 via 6 reach\n",
       "bad.scn:4: move: time 2 s is not after the previous move's (5 s)"},
      {"name = a\nduration = 9\nmove = 5 2 3 1\nmove = 5 2 3 1.1\n", "bad.scn:4: move: time 5 s is not after"},
      {"name = a\nduration = 3\nmove = 5 2 3 1 via 6 reach\n", "bad.scn:3: move time: 5 s is not before the end"},
      {"name = a\nduration = 9\nmove = 1 2 3 1 via 12\n", "bad.scn:3: move via: 12 s is not before the end"},
      {"name = a\nduration = 9\ntable = 1 2 3\n", "bad.scn:3: table: expected 5 numbers"},
      {"name = a\nduration = 9\ntable = 2 1 0 1 0.7\n", "bad.scn:3: table: needs x_min < x_max"},
      {"duration = 3\n", "bad.scn: name: missing"},
      {"name = a\n", "bad.scn: duration: missing"},
  };
  for (const auto& c : cases) {
    const auto r = parse_scenario(c.text, "bad.scn");
    EXPECT_FALSE(r.ok) << c.text;
    EXPECT_NE(r.error.find(c.expect), std::string::npos) << "got: " << r.error << "\nwanted: " << c.expect;
  }
}

TEST(ScenarioParser, BadOverridesAreRefusedByTheSkillFieldTableWithTheLine) {
  const BadCase cases[] = {
      {"name = a\nduration = 5\ntime_rate = 9\n", "bad.scn:3: time_rate: 9 - is outside [0.05, 2] -"},
      {"name = a\nduration = 5\ngrasp = maybe\n", "bad.scn:3: grasp: expected on|off, got 'maybe'"},
      {"name = a\nduration = 5\nbase_weight = x\n", "bad.scn:3: base_weight: 'x' is not a finite number"},
      {"name = a\nduration = 5\ngrasp_tolerance = 0\n", "bad.scn:3: grasp_tolerance: 0 m is outside [0.002, 0.1] m"},
  };
  for (const auto& c : cases) {
    const auto r = parse_scenario(c.text, "bad.scn");
    ASSERT_TRUE(r.ok) << r.error;
    skill::SkillConfig cfg;
    std::string err;
    EXPECT_FALSE(apply_overrides(r.scenario, cfg, &err));
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got: " << err << "\nwanted: " << c.expect;
  }
}

TEST(ScenarioParser, TheWorldCheckRefusesABaseStartInsideATableAndTargetsInsideObstacles) {
  const BadCase cases[] = {
      {"name = a\nduration = 9\nbase_start = 3.8 0.5 0\n", "bad.scn:3: base_start: the base footprint at (3.8, 0.5) overlaps table 0"},
      {"name = a\nduration = 9\nobject_start = 3.8 0.5 0.5\n", "bad.scn:3: object_start: inside table 0"},
      {"name = a\nduration = 9\nmove = 1 3.8 0.5 0.3\n", "bad.scn:3: move: target inside table 0"},
      {"name = a\nduration = 9\nplace = 5.6 0 1\n", "bad.scn:3: place: inside wall 4"},
  };
  for (const auto& c : cases) {
    const auto r = parse_scenario(c.text, "bad.scn");
    ASSERT_TRUE(r.ok) << r.error;
    std::string err;
    EXPECT_FALSE(check_world(r.scenario, skill::SkillConfig{}, &err)) << c.text;
    EXPECT_NE(err.find(c.expect), std::string::npos) << "got: " << err << "\nwanted: " << c.expect;
  }
}

TEST(ScenarioParser, CrOnlyAndCrlfLineEndsAndAByteOrderMarkAreHandled) {
  for (const char* text : {"\xEF\xBB\xBFname = a\r\nduration = 2\r\n", "name = a\rduration = 2\r", "name = a\nduration = 2"}) {
    const auto r = parse_scenario(text, "x.scn");
    ASSERT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.scenario.name, "a");
    EXPECT_DOUBLE_EQ(r.scenario.duration, 2.0);
  }
}

TEST(ScenarioParser, TablesAndWallsReplaceTheObstacleMap) {
  const auto r = parse_scenario("name = a\nduration = 2\ntable = 1 2 -1 1 0.7\nwall = -3 -2 -3 3 2\n", "x.scn");
  ASSERT_TRUE(r.ok) << r.error;
  skill::SkillConfig c;
  std::string err;
  ASSERT_TRUE(apply_overrides(r.scenario, c, &err)) << err;
  ASSERT_EQ(c.obstacles.count, 2);
  EXPECT_EQ(c.obstacles.boxes[1].kind, world::ObstacleKind::kWall);
  EXPECT_DOUBLE_EQ(c.obstacles.boxes[0].top_z, 0.7);
}

TEST(ScenarioParser, ArmModelPayloadAndImpedanceGains) {
  const auto d = parse_scenario("name = a\nduration = 1\n", "a.scn");
  ASSERT_TRUE(d.ok) << d.error;
  EXPECT_FALSE(d.scenario.dynamic_arm);  // kinematic by default
  EXPECT_LT(d.scenario.payload, 0.0);
  const auto r = parse_scenario("name = a\nduration = 1\narm = dynamic\npayload = 1.2\nimpedance_kp = 600\n"
                                "impedance_kd = 50 50 50 50 30 25 15\n",
                                "a.scn");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_TRUE(r.scenario.dynamic_arm);
  EXPECT_DOUBLE_EQ(r.scenario.payload, 1.2);
  skill::SkillConfig c;
  std::string err;
  ASSERT_TRUE(apply_overrides(r.scenario, c, &err)) << err;
  EXPECT_TRUE((c.impedance_kp.array() == 600.0).all()) << "one value for every joint";
  EXPECT_DOUBLE_EQ(c.impedance_kd[5], 25.0);
  const BadCase cases[] = {
      {"name = a\nduration = 5\narm = stiff\n", "bad.scn:3: arm: expected kinematic|dynamic, got 'stiff'"},
      {"name = a\nduration = 5\npayload = 4\n", "bad.scn:3: payload: 4 kg is outside [0, 3] kg"},
  };
  for (const auto& cs : cases) {
    const auto b = parse_scenario(cs.text, "bad.scn");
    EXPECT_FALSE(b.ok) << cs.text;
    EXPECT_NE(b.error.find(cs.expect), std::string::npos) << "got: " << b.error << "\nwanted: " << cs.expect;
  }
  const BadCase gains[] = {
      {"name = a\nduration = 5\nimpedance_kp = 1 2\n", "bad.scn:3: impedance_kp: expected 1 or 7 numbers, got 2"},
      {"name = a\nduration = 5\nimpedance_kd = -8\n", "bad.scn:3: impedance_kd: -8 Nm s/rad is outside [0.01, 500]"},
  };
  for (const auto& cs : gains) {
    const auto b = parse_scenario(cs.text, "bad.scn");
    ASSERT_TRUE(b.ok) << b.error;
    skill::SkillConfig g;
    EXPECT_FALSE(apply_overrides(b.scenario, g, &err));
    EXPECT_NE(err.find(cs.expect), std::string::npos) << "got: " << err << "\nwanted: " << cs.expect;
  }
}

TEST(ScenarioParser, RelativeModelPathIsResolvedAgainstTheScenarioFolder) {
  const auto r = parse_scenario("name = a\nduration = 1\nmodel = ../model/x.wblm\n", "/tmp/s/scen/a.scn");
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.scenario.model, "/tmp/s/model/x.wblm");
}

TEST(ScenarioParser, MissingFileAndNonRegularFilesAreReportedByName) {
  auto r = load_scenario("/nonexistent/x.scn");
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("/nonexistent/x.scn: cannot open"), std::string::npos) << r.error;
  r = load_scenario("/tmp");
  EXPECT_NE(r.error.find("/tmp: not a regular file"), std::string::npos) << r.error;
  r = load_scenario("/dev/zero");
  EXPECT_NE(r.error.find("/dev/zero: not a regular file"), std::string::npos) << r.error;
}

TEST(ScenarioParser, ShippedScenariosParse) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(WBL_SOURCE_DIR) / "host/data/scenarios";
  int n = 0;
  for (const char* name : {"ablation_with", "ablation_without", "reactive_pick_and_place", "reactive_reaching"}) {
    const auto r = load_scenario((dir / (std::string(name) + ".scn")).string());
    EXPECT_TRUE(r.ok) << r.error;
    EXPECT_EQ(r.scenario.name, name);
    skill::SkillConfig c;
    std::string err;
    EXPECT_TRUE(apply_overrides(r.scenario, c, &err)) << err;
    EXPECT_TRUE(check_world(r.scenario, c, &err)) << err;
    ++n;
  }
  EXPECT_EQ(n, 4);
}

}  // namespace
}  // namespace wbl::sim
