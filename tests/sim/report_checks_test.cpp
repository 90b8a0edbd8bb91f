// Every check of a run's verdict can fail: a log that violates it, and only it, makes exactly that check fail (with
// its value and limit), and summary.json stays valid JSON when a value is not finite.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "wbl/kinematics/panda.hpp"
#include "wbl/sim/run/report.hpp"

#include <cstdlib>
#include <string>

namespace wbl::sim::run {
namespace {

/// A short, quiet run: the robot stands at the origin with the arm at the ready pose, the reference on it.
struct Fake {
  Scenario scenario;
  std::vector<TickRow> rows;  ///< what the tests edit; record() logs them
  TickLog log;
  RunRecord rec;
  Fake() {
    scenario.name = "fake";
    scenario.duration = 1.0;
    rec.scenario = &scenario;
    rec.config = skill::SkillConfig{};
    rec.config.grasp = false;
    rec.log = &log;
    rec.plant_known = false;
    ArmVec q;
    for (int j = 0; j < kArmDof; ++j) q[j] = kinematics::panda::kQReady[static_cast<std::size_t>(j)];
    JointVec qw;
    qw << 0.0, 0.0, 0.0, q;
    kinematics::Pose ee;
    kinematics::pose(rec.config.mount, qw, kinematics::Tip::kHandTcp, ee);
    for (int k = 0; k < 1000; ++k) {
      TickRow r{};
      r[k_t] = k * 1e-3;
      r[k_tau] = k * 1e-3;
      r[k_time_rate] = 1.0;
      for (int i = 0; i < 3; ++i) r[k_ref_px + i] = r[k_ee_px + i] = ee.position[i];
      for (int j = 0; j < kArmDof; ++j) r[k_q1 + j] = r[k_qc1 + j] = q[j];
      rows.push_back(r);
    }
    rec.ticks = rows.size();
  }
  TickRow& row(std::size_t k) { return rows[k]; }
  /// The record with the rows as they are now.
  const RunRecord& record(std::size_t memory_rows = TickLog::kDefaultMemoryRows) {
    log.reserve(rows.size(), memory_rows);
    for (const TickRow& r : rows) (void)log.push(r);
    rec.ticks = log.size();
    return rec;
  }
  std::vector<std::string> failed() {
    std::vector<std::string> names;
    for (const Check& c : summarize(record()).checks) {
      if (!c.pass) names.push_back(c.name);
    }
    return names;
  }
};

using Names = std::vector<std::string>;

/// The quiet run held for `rows` ticks.
void lengthen(Fake& f, std::size_t rows) {
  while (f.rows.size() < rows) {
    TickRow r = f.rows.back();
    r[k_t] += 1e-3;
    r[k_tau] += 1e-3;
    f.rows.push_back(r);
  }
  f.scenario.duration = 1e-3 * double(rows);
}

TEST(ReportChecks, ATickLogThatLostRowsFailsTheRunNamingTheCause) {
  Fake f;
  lengthen(f, 10 + TickLog::kBlockRows + 100);  // one block must go to the spill file
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("TMPDIR", "/nonexistent-wbl-dir", 1);
  const Summary s = summarize(f.record(10));  // 10 rows in memory, the rest would go to the spill file
  if (old != nullptr) {
    ::setenv("TMPDIR", saved.c_str(), 1);
  } else {
    ::unsetenv("TMPDIR");
  }
  EXPECT_FALSE(s.success());
  ASSERT_FALSE(s.failures.empty());
  bool named = false;
  for (const std::string& m : s.failures) named = named || m.find("tick log spill file: cannot create it") != std::string::npos;
  EXPECT_TRUE(named);
  Fake g;
  lengthen(g, 10 + TickLog::kBlockRows + 100);
  EXPECT_TRUE(summarize(g.record(10)).success());  // the same rows spilled to a working file pass
}

TEST(ReportChecks, AQuietRunPassesEveryCheck) {
  Fake f;
  EXPECT_EQ(f.failed(), Names{});
  EXPECT_TRUE(summarize(f.record()).success());
}

TEST(ReportChecks, ATickWithTheBaseFootprintOverATableFails) {
  Fake f;
  f.rec.config.obstacles.boxes[0] = world::Obstacle{0.42, 1.0, -1.0, 1.0, 0.5, world::ObstacleKind::kTable};
  f.rec.config.obstacles.count = 1;
  f.row(400)[k_base_x] = 0.0;
  EXPECT_EQ(f.failed(), Names{}) << "the front edge at 0.36 m: 6 cm clear";
  f.row(400)[k_base_x] = 0.1;  // one tick with the front edge 16 cm into the table's footprint
  EXPECT_EQ(f.failed(), Names{"base footprint touching an obstacle"});
}

TEST(ReportChecks, TheHandBelowATableTopWhileOverItFails) {
  Fake f;
  // A table under the hand whose top is above the hand TCP (at 0.995 m) but below the flange.
  f.rec.config.obstacles.boxes[0] = world::Obstacle{0.6, 0.8, -0.1, 0.1, 1.05, world::ObstacleKind::kTable};
  f.rec.config.obstacles.count = 1;
  const Summary s = summarize(f.record());
  EXPECT_EQ(f.failed(), Names{"hand height over a table top"});
  EXPECT_LT(s.min_hand_table_height, 0.0);
  EXPECT_NE(s.min_hand_point.find("hand TCP"), std::string::npos) << s.min_hand_point;
}

TEST(ReportChecks, AnEeFasterThanThePandasCartesianLimitFails) {
  Fake f;
  f.row(300)[k_ee_vx] = 1.69;
  EXPECT_EQ(f.failed(), Names{});
  f.row(300)[k_ee_vx] = 1.2;
  f.row(300)[k_ee_vy] = 1.3;  // 1.77 m/s
  EXPECT_EQ(f.failed(), Names{"EE speed"});
}

TEST(ReportChecks, AReferenceJumpOfMoreThanAMillimetreAtAnUpdateFails) {
  Fake f;
  RunEvent e;
  e.t = 0.5;
  e.goal.changed = true;
  e.goal.role = hal::TargetRole::kPlace;
  e.goal.jump_position = 0.9e-3;
  f.rec.events.push_back(e);
  EXPECT_EQ(f.failed(), Names{});
  f.rec.events[0].goal.jump_position = 1.1e-3;
  EXPECT_EQ(f.failed(), Names{"reference jump at an update"});
}

TEST(ReportChecks, ARefusedPlacePointFailsTheRunAsARefusedTargetNamingWhy) {
  Fake f;
  RunEvent e;
  e.t = 0.001;
  e.goal.role = hal::TargetRole::kPlace;
  e.goal.status = Status::kOutOfDomain;
  e.goal.refusal = skill::GoalRefusal::kViaOutsideSpan;
  f.rec.events.push_back(e);
  EXPECT_EQ(f.failed(), Names{"targets refused"});
  const Summary s = summarize(f.record());
  for (const Check& c : s.checks) {
    if (c.name == "targets refused") {
      EXPECT_NE(c.detail.find(skill::to_string(skill::GoalRefusal::kViaOutsideSpan)), std::string::npos) << c.detail;
    }
  }
}

TEST(ReportChecks, ARouteWindowDroppedWhileStillFadingFailsTheRun) {
  Fake f;
  f.rec.counters.route_windows_dropped = 1;  // RouteOverlaySlot: a fourth window replaced while three still fade
  EXPECT_EQ(f.failed(), Names{"route windows dropped while fading"});
}

TEST(ReportChecks, AReferenceOutsideTheRoomFails) {
  Fake f;  // the paper's lab: walls around x in [-1.5, 5.5], y in [-2.5, 3.5]
  f.row(10)[k_ref_px] = 6.0;
  EXPECT_EQ(f.failed(), Names{"reference outside the room"});
  Fake g;
  g.row(10)[k_ref_by] = -2.6;  // the base reference inside the wall
  EXPECT_EQ(g.failed(), Names{"reference outside the room"});
}

TEST(ReportChecks, APickIsJudgedAtItsViaTimeAndAReplacedTargetIsNotRequired) {
  Fake f;
  f.rec.config.grasp = true;
  RunEvent first, pick;
  first.t = 0.1;
  first.t_via = 0.9;  // replaced at 0.2 s, before its via time: not required
  first.goal.tau_via = 0.9;
  first.move_index = 0;
  first.goal.sequence = 2;
  first.goal.target = Vec3(5, 5, 1);
  pick.t = 0.2;
  pick.t_via = 0.6;
  pick.goal.tau_via = 0.6;  // the fake's reference clock runs at the nominal rate: tau = t
  pick.move_index = 1;
  pick.goal.sequence = 3;
  pick.goal.pick = true;
  pick.goal.velocity = Vec3(0.05, 0.16, 0.07);
  pick.goal.target = Vec3(f.rows[0][k_ee_px], f.rows[0][k_ee_py], f.rows[0][k_ee_pz]);
  f.rec.events = {first, pick};
  // The EE passes the pick target at the contact velocity at 0.6 s, the gripper closes there, opens at 0.9 s
  // (perception reports the object at the target).
  for (int k = 0; k < 1000; ++k) {
    for (int i = 0; i < 3; ++i) f.row(k)[k_obj_x + i] = pick.goal.target[i];
    if (k >= 600) f.row(k)[k_gripper] = k < 900 ? 1.0 : 0.0;
  }
  for (int i = 0; i < 3; ++i) f.row(600)[k_ee_vx + i] = pick.goal.velocity[i];
  f.rec.task.place_position = Vec3(f.rows[0][k_ee_px], f.rows[0][k_ee_py], 0.9);
  Summary s = summarize(f.record());
  ASSERT_EQ(s.targets.size(), 2u);
  EXPECT_FALSE(s.targets[0].required) << "replaced before its via time";
  EXPECT_TRUE(s.targets[1].required);
  EXPECT_EQ(f.failed(), Names{});
  f.row(600)[k_ee_vx] += 0.04;  // 4 cm/s off at the via time (and at the grasp)
  EXPECT_EQ(f.failed(), Names{"pick velocity at the via time"});
  f.rec.events[0].t_via = 0.15;  // now the first target was due before it was replaced: it is required, missed
  f.rec.events[0].goal.tau_via = 0.15;
  EXPECT_EQ(f.failed(), (Names{"target 1 reached (reach)", "pick velocity at the via time"}));
}

TEST(ReportChecks, APickIsJudgedWhenTheGovernedClockReachesItsViaPoint) {
  Fake f;
  f.rec.config.grasp = true;
  RunEvent pick;
  pick.t = 0.1;
  pick.t_via = 0.6;  // planned at the nominal rate
  pick.goal.tau_via = 0.6;
  pick.move_index = 0;
  pick.goal.sequence = 2;
  pick.goal.pick = true;
  pick.goal.velocity = Vec3(0.05, 0.16, 0.07);
  pick.goal.target = Vec3(f.rows[0][k_ee_px], f.rows[0][k_ee_py], f.rows[0][k_ee_pz]);
  f.rec.events = {pick};
  // The clock ran slow for a while (the robot lagged): the reference reaches tau = 0.6 at t = 0.75 s, where the EE
  // passes at the contact velocity; at the planned 0.6 s it is still slower.
  for (int k = 0; k < 1000; ++k) {
    f.row(k)[k_tau] = k < 300 ? k * 1e-3 : std::max(0.3, k * 1e-3 - 0.15);
    for (int i = 0; i < 3; ++i) f.row(k)[k_obj_x + i] = pick.goal.target[i];
    if (k >= 750) f.row(k)[k_gripper] = k < 900 ? 1.0 : 0.0;
  }
  for (int i = 0; i < 3; ++i) f.row(750)[k_ee_vx + i] = pick.goal.velocity[i];
  f.rec.task.place_position = Vec3(f.rows[0][k_ee_px], f.rows[0][k_ee_py], 0.9);
  EXPECT_EQ(f.failed(), Names{});
  const Summary s = summarize(f.record());
  ASSERT_EQ(s.targets.size(), 1u);
  EXPECT_DOUBLE_EQ(s.targets[0].t_reached, 0.75);
  // A clock that never gets there: the pick velocity is not met (and says why).
  for (int k = 0; k < 1000; ++k) f.row(k)[k_tau] = std::min(k * 1e-3, 0.5);
  EXPECT_EQ(f.failed(), Names{"pick velocity at the via time"});
}

/// A minimal RFC 8259 validator: true if `s` is one JSON value (no NaN/Infinity literals).
struct Json {
  const std::string& s;
  std::size_t i = 0;
  void ws() {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
  }
  bool lit(const char* w) {
    const std::size_t n = std::char_traits<char>::length(w);
    if (s.compare(i, n, w) != 0) return false;
    i += n;
    return true;
  }
  bool str() {
    if (s[i] != '"') return false;
    for (++i; i < s.size(); ++i) {
      if (s[i] == '\\') {
        ++i;
      } else if (s[i] == '"') {
        ++i;
        return true;
      } else if (static_cast<unsigned char>(s[i]) < 0x20) {
        return false;
      }
    }
    return false;
  }
  bool number() {
    const std::size_t b = i;
    if (s[i] == '-') ++i;
    while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == 'e' ||
                            s[i] == 'E' || s[i] == '+' || s[i] == '-')) {
      ++i;
    }
    return i > b && std::isdigit(static_cast<unsigned char>(s[i - 1]));
  }
  bool value() {
    ws();
    if (i >= s.size()) return false;
    bool ok;
    if (s[i] == '{') {
      ++i;
      ws();
      if (s[i] == '}') return ++i, true;
      do {
        ws();
        if (!str()) return false;
        ws();
        if (s[i++] != ':' || !value()) return false;
        ws();
      } while (s[i] == ',' && ++i);
      ok = s[i++] == '}';
    } else if (s[i] == '[') {
      ++i;
      ws();
      if (s[i] == ']') return ++i, true;
      do {
        if (!value()) return false;
        ws();
      } while (s[i] == ',' && ++i);
      ok = s[i++] == ']';
    } else if (s[i] == '"') {
      ok = str();
    } else if (lit("true") || lit("false") || lit("null")) {
      ok = true;
    } else {
      ok = number();
    }
    return ok;
  }
  bool document() {
    const bool v = value();
    ws();
    return v && i == s.size();
  }
};

TEST(ReportChecks, SummaryJsonIsValidJsonEvenWithNonFiniteValues) {
  Fake f;
  f.row(5)[k_ee_vx] = std::nan("");
  f.row(6)[k_ref_px] = INFINITY;
  const Summary s = summarize(f.record());
  const std::string j = summary_json(s);
  EXPECT_TRUE(Json{j}.document()) << j.substr(0, 400);
  EXPECT_EQ(j.find("nan"), std::string::npos);
  EXPECT_EQ(j.find("inf"), std::string::npos);
  const std::string bad = "{\"a\": nan}";
  EXPECT_FALSE(Json{bad}.document()) << "the validator itself can fail";
}

}  // namespace
}  // namespace wbl::sim::run
