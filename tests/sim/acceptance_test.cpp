// Closed-loop acceptance of the paper's experiments in simulation: the shipped scenarios with the
// shipped default model through Algorithm 1 (ReactiveReference) + the whole-body controller + the Box2D plant.
// Each scenario runs once per process (cached); the numbers are printed so the test output documents them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "wbl/kinematics/panda.hpp"
#include "wbl/sim/run/report.hpp"
#include "wbl/sim/run/runner.hpp"
#include "shipped_sim_model.hpp"

namespace wbl::sim::run {
namespace {

const std::string& model_path() { return test::shipped_sim_model_path(); }
const model::ModelImage& model() { return test::shipped_sim_model(); }

Scenario scenario(const std::string& name) {
  const auto r = load_scenario(std::string(WBL_SOURCE_DIR) + "/host/data/scenarios/" + name + ".scn");
  EXPECT_TRUE(r.ok) << r.error;
  return r.scenario;
}

struct Done {
  std::unique_ptr<Runner> runner;
  Summary summary;
};

const Done& run(const std::string& name) {
  static std::map<std::string, Done> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Done d;
  d.runner = std::make_unique<Runner>();
  std::string err;
  const bool set = d.runner->setup(scenario(name), model(), model_path(), RunOptions{}, &err);
  EXPECT_TRUE(set) << err;
  if (set) d.runner->run();
  d.summary = summarize(*d.runner);
  const Summary& s = d.summary;
  std::printf("[%s] RMSE EE pos (%.4f, %.4f, %.4f) m, EE vel (%.4f, %.4f, %.4f) m/s, base (%.4f, %.4f, %.4f); "
              "hash %s\n",
              name.c_str(), s.rmse_ee_position[0], s.rmse_ee_position[1], s.rmse_ee_position[2],
              s.rmse_ee_velocity[0], s.rmse_ee_velocity[1], s.rmse_ee_velocity[2], s.rmse_base[0], s.rmse_base[1],
              s.rmse_base[2], s.log_hash.c_str());
  for (const auto& f : s.failures) std::printf("[%s]   check failed: %s\n", name.c_str(), f.c_str());
  return cache.emplace(name, std::move(d)).first->second;
}

/// The run's verdict: every check passes except exactly the `expected_failures` (known defects, listed in the
/// README): a check that starts passing must be taken off the list, a new failure fails the test.
void expect_verdict(const std::string& name, const std::vector<std::string>& expected_failures) {
  const Summary& s = run(name).summary;
  for (const Check& c : s.checks) {
    const bool expected_to_fail =
        std::find(expected_failures.begin(), expected_failures.end(), c.name) != expected_failures.end();
    std::printf("[%s] %-44s %12.6g %-5s %s %-10.6g %s%s\n", name.c_str(), c.name.c_str(), c.value, c.unit.c_str(),
                c.at_least ? ">=" : "<=", c.limit, c.pass ? "pass" : "FAIL", expected_to_fail ? " (known)" : "");
    if (expected_to_fail) {
      EXPECT_FALSE(c.pass) << name << ": '" << c.name << "' passes now: take it off the known failures";
    } else {
      EXPECT_TRUE(c.pass) << name << ": " << c.name << " = " << c.value << " " << c.unit << " (limit " << c.limit
                          << ") " << c.detail;
    }
  }
}

void expect_targets_reached(const std::string& name, std::size_t expected_moves) {
  const Summary& s = run(name).summary;
  std::size_t moves = 0;
  for (const auto& t : s.targets) {
    if (t.move == 0) continue;  // the object at the start (replaced by the first move)
    ++moves;
    std::printf("[%s] target %d (%s) (%.3f, %.3f, %.3f): min EE distance %.4f m at t = %.2f s (via %.2f s), "
                "M-KMP base (%.3f, %.3f, %.3f)%s\n",
                name.c_str(), t.move, t.pick ? "pick" : "reach", t.target[0], t.target[1], t.target[2],
                t.min_distance, t.t_min, t.t_via, t.base_goal[0], t.base_goal[1], t.base_goal[2],
                t.outside_demos ? " (outside the demos)" : "");
    EXPECT_EQ(t.status, Status::kOk) << "move " << t.move;
    EXPECT_TRUE(t.required) << "move " << t.move;
    EXPECT_LE(t.min_distance, 0.02) << "move " << t.move;
  }
  EXPECT_EQ(moves, expected_moves);
}

// Every check, the base-contact one included: the controller's obstacle dampers keep the footprint at least
// their security distance from the table (it cornered into it for 374-2245 ticks before they existed).
TEST(ReactivePickAndPlace, EveryCheckPasses) { expect_verdict("reactive_pick_and_place", {}); }

TEST(ReactivePickAndPlace, EeReachesBothMovedTargetsWithin2cm) { expect_targets_reached("reactive_pick_and_place", 2); }

TEST(ReactivePickAndPlace, PickHappensAtTheDemonstratedContactVelocityAtTheViaTime) {
  const Summary& s = run("reactive_pick_and_place").summary;
  std::printf("grasp at t = %.3f s; at the via time the EE velocity is (%.4f, %.4f, %.4f) m/s, requested (%.4f, "
              "%.4f, %.4f), error %.4f m/s\n",
              s.t_grasp, s.via_velocity[0], s.via_velocity[1], s.via_velocity[2], s.requested_velocity[0],
              s.requested_velocity[1], s.requested_velocity[2], s.pick_velocity_error);
  ASSERT_TRUE(s.grasped);
  EXPECT_GT(s.requested_velocity.norm(), 0.05);  // a real contact velocity, not zero
  EXPECT_LE(s.pick_velocity_error, 0.03);
}

TEST(ReactivePickAndPlace, ObjectIsPlacedAtBWithin3cm) {
  const Summary& s = run("reactive_pick_and_place").summary;
  std::printf("released at t = %.3f s, object at (%.4f, %.4f, %.4f), place error %.4f m\n", s.t_release,
              s.object_final[0], s.object_final[1], s.object_final[2], s.place_error_xy);
  ASSERT_TRUE(s.placed);
  EXPECT_LE(s.place_error_xy, 0.03);
}

TEST(ReactivePickAndPlace, ReferenceDoesNotJumpAtTheUpdates) {
  const Summary& s = run("reactive_pick_and_place").summary;
  std::printf("max jump at an update: %.3e m, %.3e m/s; max reference step per tick %.3e m\n",
              s.max_update_jump_position, s.max_update_jump_velocity, s.max_reference_step);
  EXPECT_LT(s.max_update_jump_position, 1e-3);
  EXPECT_LT(s.max_update_jump_velocity, 1e-2);
  EXPECT_LT(s.max_reference_step, 1.5e-3);  // < 1.5 m/s x 1 ms
}

TEST(ReactiveReaching, EveryCheckPasses) { expect_verdict("reactive_reaching", {}); }

TEST(ReactiveReaching, EeReachesAllFourMovedTargetsWithin2cm) { expect_targets_reached("reactive_reaching", 4); }

// The person's times are kept without a per-scenario clock rate: the skill's schedule (clock_schedule.hpp) keeps
// each timed pick and place at its learned phase and slows the clock to meet them.
TEST(ShippedScenarios, SetNoTuningKeysOnlyTheTaskTheyShow) {
  for (const char* name : {"reactive_pick_and_place", "reactive_reaching", "ablation_with", "ablation_without"}) {
    for (const SkillOverride& o : scenario(name).overrides) {
      // A reaching skill (the paper's SoftHand) and the ablation's level 2 are the experiment, not a fix.
      EXPECT_TRUE(o.key == "grasp" || o.key == "base_tracking") << name << " sets " << o.key << " = " << o.value;
    }
  }
}

TEST(ReactivePickAndPlace, TheTimedPickAndPlaceKeepTheirLearnedPhasesAtThePersonsTimes) {
  const Done& d = run("reactive_pick_and_place");
  const RunRecord r = d.runner->record();
  int seen = 0;
  for (const RunEvent& e : r.events) {
    if (e.goal.role == hal::TargetRole::kPlace) {
      EXPECT_EQ(e.goal.tau_via, r.task.tau_place) << "the demonstrated release";
      EXPECT_NEAR(e.t_via, 28.0, 1e-6) << "due when the person wants it";
      ++seen;
    } else if (e.move_index == 1) {
      EXPECT_TRUE(e.goal.pick);
      EXPECT_EQ(e.goal.tau_via, r.task.tau_pick) << "the demonstrated grasp";
      EXPECT_NEAR(e.t_via, 23.9, 1e-6);
      ++seen;
    }
  }
  EXPECT_EQ(seen, 2);
  const Summary& s = d.summary;
  EXPECT_NEAR(s.t_grasp, 23.9, 0.05);
  EXPECT_GT(s.t_release, 27.5);
  EXPECT_LT(s.t_release, 28.5);
}

TEST(ReactiveReaching, TheLastTargetPastTheSpanIsDueAtThePersonsTimeWithTheClockSlowedToGetThere) {
  const Done& d = run("reactive_reaching");
  const RunRecord r = d.runner->record();
  const RunEvent* last = nullptr;
  for (const RunEvent& e : r.events) {
    if (e.move_index == 3) last = &e;
  }
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->goal.status, Status::kOk);
  EXPECT_EQ(last->goal.tau_via, r.task.tau_end - skill::kReachSpanEndMargin);
  EXPECT_NEAR(last->t_via, 31.7, 1e-6);
  // The clock plays the last stretch slower and comes to rest at the via-point at the person's time.
  double min_rate = 1.0, tau_at_via = -1.0;
  for (std::size_t i = 0; i < r.log->size(); ++i) {
    const TickRow row = (*r.log)[i];
    if (row[k_t] > 26.0 && row[k_t] < 31.0) min_rate = std::min(min_rate, row[k_time_rate]);
    if (tau_at_via < 0.0 && row[k_t] >= 31.7) tau_at_via = row[k_tau];
  }
  EXPECT_LT(min_rate, 0.7);
  EXPECT_GT(min_rate, skill::kMinScheduleRate);
  // It brakes into the hold point at rate_accel (reference_clock.hpp): 0.018 s of reference time short at 31.7 s.
  EXPECT_NEAR(tau_at_via, last->goal.tau_via, 0.03);
}

TEST(Ablation, WithoutBaseTrackingTheYawStaysNearlyConstantWhileWithFollowsTheLearnedYaw) {
  const Summary& w = run("ablation_with").summary;
  const Summary& wo = run("ablation_without").summary;
  std::printf("learned yaw range %.3f rad; WITH: actual yaw range %.3f rad, yaw RMSE %.3f rad; WITHOUT: actual yaw "
              "range %.4f rad, yaw RMSE %.3f rad\n",
              w.learned_yaw_range, w.base_yaw_range, w.rmse_base[2], wo.base_yaw_range, wo.rmse_base[2]);
  EXPECT_GT(w.learned_yaw_range, 0.5);                     // the demonstration turns (~1 rad)
  // without: "the mobile base was never rotated" -- below 0.1 rad against the learned turn of ~1.2 rad (0.034 rad
  // measured).
  EXPECT_LT(wo.base_yaw_range, 0.1);
  EXPECT_GT(w.base_yaw_range, 0.8 * w.learned_yaw_range);  // with: it turns like the demonstration
  EXPECT_LT(w.rmse_base[2], 0.5 * wo.rmse_base[2]);
  // Both track the EE (primary task) similarly well.
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(w.rmse_ee_position[k], 0.05);
    EXPECT_LT(wo.rmse_ee_position[k], 0.05);
  }
}

TEST(Ablation, EveryCheckPassesInBothCases) {
  // With the brake-aware level 2 the "with" case no longer corners into the table (it did for 266 ticks with the
  // paper's one-step eq. 7 targets, whose yaw kept swinging around the learned one).
  expect_verdict("ablation_with", {});
  expect_verdict("ablation_without", {});
}

TEST(Determinism, TwoRunsOfTheReactivePickAndPlaceGiveIdenticalLogs) {
  const Done& first = run("reactive_pick_and_place");
  Runner again;
  RunOptions opt;
  opt.keep_log = false;  // hash only
  std::string err;
  ASSERT_TRUE(again.setup(scenario("reactive_pick_and_place"), model(), model_path(), opt, &err)) << err;
  again.run();
  std::printf("hash run 1 %s, run 2 %s (%zu ticks)\n", first.runner->hash().hex().c_str(), again.hash().hex().c_str(),
              again.tick_index());
  EXPECT_EQ(first.runner->hash().value(), again.hash().value());
  EXPECT_EQ(first.runner->tick_index(), again.tick_index());
}

}  // namespace
}  // namespace wbl::sim::run
