// Base placement against its oracles: a brute-force grid search over (x, y, yaw) with the rules written out
// directly (nearest-ness and refusals), and a damped-least-squares IK with the project's Jacobian (every accepted
// (pose, target) pair is reached at the fixed hand orientation; a refused target is reached from no clear pose).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "ik_oracle.hpp"
#include "placement_oracle.hpp"
#include "random_scenes.hpp"
#include "slow_target.hpp"
#include "wbl/world/base_placement.hpp"

namespace {

using wbl::BaseVec;
using wbl::Status;
using wbl::Vec3;
using wbl::world::BasePlacement;
using wbl::world::BasePlacementConfig;
using wbl::world::Obstacle;
using wbl::world::ObstacleKind;
using wbl::world::ObstacleMap;
using wbl::world::PlacementReason;
using wbl::world::PlacementResult;
namespace world = wbl::world;
namespace test = wbl::test;
using test::add;
using test::random_map;
using test::random_preference;
using test::random_target;

constexpr std::uint64_t kPlacementSeed = 0x5EED'0B57'0100ULL;
constexpr int kOracleScenes = wbl::test::kSlowTarget ? 12 : 40;  // qemu, sanitizers: fewer brute-force scenes
constexpr int kRefusedTargets = wbl::test::kSlowTarget ? 5 : 15;

// Objects are large (the planar workspace): static storage, as on the target.
BasePlacement g_placement;

BasePlacement& configured(const BasePlacementConfig& c = BasePlacementConfig{}) {
  EXPECT_EQ(g_placement.configure(c), Status::kOk);
  return g_placement;
}

TEST(BasePlacementConfig, ValidatesEveryField) {
  BasePlacement p;
  EXPECT_FALSE(p.configured());
  PlacementResult r;
  EXPECT_EQ(p.place(BaseVec::Zero(), Vec3(1, 0, 1), ObstacleMap{}, r), Status::kNotInitialized);
  EXPECT_EQ(p.feasible(BaseVec::Zero(), Vec3(1, 0, 1), ObstacleMap{}, r), Status::kNotInitialized);
  EXPECT_EQ(p.configure(BasePlacementConfig{}), Status::kOk);
  const auto bad = [&](auto mutate) {
    BasePlacementConfig c{};
    mutate(c);
    return p.configure(c) == Status::kInvalidConfig;
  };
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.footprint.length = 0.0; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.mount.x = NAN; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.reach.wrist_max = world::kWristReachBound + 0.01; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.reach.wrist_min = c.reach.wrist_max; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.reach.horizontal_min = 0.05; }));  // < the wrist offset
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.reach.cone = 4.0; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.reach.drop_max = -0.1; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.hand_rotation = wbl::Mat3::Identity(); }));  // pointing up
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.hand_rotation(0, 0) = 1.1; }));           // not a rotation
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.clearance = -0.01; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.yaw_weight = 0.0; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.yaw_step = 1.0; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.max_yaw_steps = 0; }));
  EXPECT_TRUE(bad([](BasePlacementConfig& c) { c.refine_steps = 41; }));
  EXPECT_TRUE(p.configured());  // the valid configuration was kept
  EXPECT_EQ(p.config().clearance, BasePlacementConfig{}.clearance);
}

// One crafted case per reason, in the paper's lab (table x 3.40-4.20, y -0.30-1.60, top 0.723 m).
TEST(BasePlacementFeasible, NamesEachReason) {
  BasePlacement& p = configured();
  const ObstacleMap lab = world::paper_lab();
  PlacementResult r;
  const auto reason = [&](const BaseVec& pose, const Vec3& t) {
    const Status s = p.feasible(pose, t, lab, r);
    EXPECT_EQ(s == Status::kOk, r.reason == PlacementReason::kNone);
    return r.reason;
  };
  const BaseVec facing_table(2.75, 0.5, 0.0);  // footprint front at x = 3.11, 0.29 m from the table
  EXPECT_EQ(reason(facing_table, Vec3(3.6, 0.5, 0.93)), PlacementReason::kNone);
  EXPECT_EQ(reason(facing_table, Vec3(3.6, 0.5, 0.70)), PlacementReason::kTargetBelowTableTop);
  EXPECT_EQ(r.obstacle, 0);
  EXPECT_EQ(reason(facing_table, Vec3(5.6, 0.5, 1.0)), PlacementReason::kTargetInObstacle);  // in the east wall
  EXPECT_EQ(reason(facing_table, Vec3(3.2, 0.5, 2.2)), PlacementReason::kTargetTooHigh);
  EXPECT_EQ(reason(facing_table, Vec3(3.2, 0.5, 0.05)), PlacementReason::kTargetTooLow);
  EXPECT_EQ(reason(facing_table, Vec3(4.1, 0.5, 0.93)), PlacementReason::kOutOfReach);
  EXPECT_EQ(reason(facing_table, Vec3(3.2, 0.5, 1.13)), PlacementReason::kTooNear);  // above the shoulder
  EXPECT_EQ(reason(facing_table, Vec3(3.0375, 0.9, 0.93)), PlacementReason::kNotInFront);  // bearing 104 deg
  EXPECT_EQ(reason(BaseVec(3.05, 0.5, 0.0), Vec3(3.9, 0.5, 0.93)), PlacementReason::kFootprintCollision);
  EXPECT_EQ(r.obstacle, 0);
  EXPECT_NEAR(r.clearance, 3.40 - 3.41, 1e-12);
  // The own footprint: only reachable with a cone wider than 90 deg.
  BasePlacementConfig wide{};
  wide.reach.cone = 2.5;
  BasePlacement& q = configured(wide);
  EXPECT_EQ(q.feasible(BaseVec(2.0, 0.5, 0.0), Vec3(2.2, 0.75, 0.9), lab, r), Status::kOutOfDomain);
  EXPECT_EQ(r.reason, PlacementReason::kTargetOverBase);
}

TEST(BasePlacementPlace, KeepsAFeasiblePreferenceAndRejectsBadArguments) {
  BasePlacement& p = configured();
  const ObstacleMap lab = world::paper_lab();
  PlacementResult r;
  const BaseVec pref(2.75, 0.5, 0.1);
  ASSERT_EQ(p.place(pref, Vec3(3.6, 0.5, 0.93), lab, r), Status::kOk);
  EXPECT_EQ(r.pose, pref);
  EXPECT_EQ(r.distance, 0.0);
  EXPECT_EQ(r.planar_solves, 1);
  PlacementResult untouched;
  untouched.planar_solves = 77;
  EXPECT_EQ(p.place(BaseVec(NAN, 0, 0), Vec3(3.6, 0.5, 0.93), lab, untouched), Status::kInvalidArgument);
  ObstacleMap broken = lab;
  broken.boxes[0].x_max = broken.boxes[0].x_min - 1;
  EXPECT_EQ(p.place(pref, Vec3(3.6, 0.5, 0.93), broken, untouched), Status::kInvalidArgument);
  EXPECT_EQ(p.feasible(pref, Vec3(3.6, NAN, 0.93), lab, untouched), Status::kInvalidArgument);
  EXPECT_EQ(untouched.planar_solves, 77);
}

// The paper's reactive experiments (§3.3.2-3.3.3): the M-KMP poses they report, and a pose inside the table.
TEST(BasePlacementPlace, PaperLabTargets) {
  BasePlacement& p = configured();
  const ObstacleMap lab = world::paper_lab();
  PlacementResult r;
  struct Case {
    Vec3 target;
    BaseVec mkmp;
  };
  const Case cases[] = {{Vec3(1.799, 0.699, 1.017), BaseVec(1.075, 0.689, -0.032)},
                        {Vec3(3.678, 0.563, 0.930), BaseVec(2.872, 0.480, 1.049)},
                        {Vec3(2.954, 0.185, 1.018), BaseVec(2.209, 0.357, 0.109)},
                        {Vec3(3.629, 0.579, 0.955), BaseVec(2.835, 0.499, 1.016)},
                        {Vec3(3.60, 0.50, 0.93), BaseVec(3.60, 0.50, 0.0)}};  // preference in the table
  for (const Case& c : cases) {
    ASSERT_EQ(p.place(c.mkmp, c.target, lab, r), Status::kOk) << to_string(r.reason);
    std::printf("target (%.3f %.3f %.3f) M-KMP (%.3f %.3f %.3f) -> (%.3f %.3f %.3f), moved %.3f m, clearance %.3f m, "
                "wrist %.3f m, bearing %.2f rad, %d planar solves\n", c.target.x(), c.target.y(), c.target.z(),
                c.mkmp[0], c.mkmp[1], c.mkmp[2], r.pose[0], r.pose[1], r.pose[2], r.distance, r.clearance,
                r.reach.wrist_distance, r.reach.bearing, r.planar_solves);
    EXPECT_EQ(p.feasible(r.pose, c.target, lab, r), Status::kOk);
  }
  // The fourth reach target (TCP 1.339 m) puts link7 0.708 m above the shoulder with the mount at 0.508 m: within
  // 1.1 cm of the Panda's bound, above the shell's 0.70 m (the paper used the Pisa/IIT SoftHand there).
  EXPECT_EQ(p.place(BaseVec(2.689, 0.963, 0.547), Vec3(3.579, 1.252, 1.339), lab, r), Status::kOutOfDomain);
  EXPECT_EQ(r.reason, PlacementReason::kTargetTooHigh);
  // Deep in a 2 m deep table nothing reaches.
  ObstacleMap deep = lab;
  deep.boxes[0].x_max = 5.4;
  EXPECT_EQ(p.place(BaseVec(3.0, 0.6, 0.0), Vec3(4.4, 0.6, 0.93), deep, r), Status::kOutOfDomain);
  EXPECT_EQ(r.reason, PlacementReason::kNoClearPose);
  std::printf("deep table: %s after %d planar solves\n", to_string(r.reason), r.planar_solves);
}

TEST(BasePlacementPlace, IsTheNearestFeasiblePoseOfABruteForceGridSearch) {
  std::printf("seed = 0x%llx\n", static_cast<unsigned long long>(kPlacementSeed));
  std::mt19937_64 rng(kPlacementSeed);
  BasePlacement& p = configured();
  const BasePlacementConfig& c = p.config();
  constexpr int kCases = kOracleScenes;
  int placed = 0, refused = 0, moved = 0, oracle_missed = 0;
  std::vector<double> gaps;
  for (int k = 0; k < kCases; ++k) {
    const ObstacleMap map = random_map(rng);
    const Vec3 target = random_target(rng, map);
    const BaseVec pref = random_preference(rng, target);
    PlacementResult r;
    const Status s = p.place(pref, target, map, r);
    const test::OracleSearch o = test::oracle_search(c, map, pref, target, 0.025, 4.0 * M_PI / 180);
    if (s == Status::kOk) {
      ++placed;
      if (r.distance > 0) ++moved;
      PlacementResult check;
      EXPECT_EQ(p.feasible(r.pose, target, map, check), Status::kOk) << "case " << k;
      EXPECT_TRUE(test::oracle_feasible(c, map, r.pose, target, 2e-9)) << "case " << k;
      EXPECT_NEAR(r.distance, test::placement_cost(c, pref, r.pose), 1e-12);
      if (!o.found) {
        ++oracle_missed;  // a feasible region thinner than the grid: ours is checked feasible above
        continue;
      }
      const double gap = r.distance - o.cost;  // < 0: ours is nearer than the grid's best
      gaps.push_back(gap);
      EXPECT_LT(gap, 2e-3) << "case " << k << ": ours " << r.distance << " oracle " << o.cost;
    } else {
      ASSERT_EQ(s, Status::kOutOfDomain);
      ++refused;
      EXPECT_FALSE(o.found) << "case " << k << " refused (" << to_string(r.reason) << ") but the grid found "
                            << o.pose.transpose() << " at " << o.cost;
    }
  }
  std::sort(gaps.begin(), gaps.end());
  ASSERT_FALSE(gaps.empty());
  std::printf("%d cases: %d placed (%d moved), %d refused; placed minus grid best [m]: min %.2e, median %.2e, "
              "max %.2e; grid found nothing for %d placed\n", kCases, placed, moved, refused, gaps.front(),
              gaps[gaps.size() / 2], gaps.back(), oracle_missed);
  EXPECT_GT(moved, kCases / 4);
  EXPECT_GT(refused, kCases / 20);
}

// Random (pose, target) pairs inside the default shell: targets drawn in the shell's own coordinates around random
// base poses, kept when feasible() accepts them (empty map), plus the answers of place() on random scenes.
TEST(BasePlacementReach, EveryAcceptedPairIsReachedByIkAtTheFixedHandOrientation) {
  std::mt19937_64 rng(kPlacementSeed + 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BasePlacement& p = configured();
  const BasePlacementConfig& c = p.config();
  std::vector<std::pair<BaseVec, Vec3>> pairs;
  const ObstacleMap empty{};
  while (pairs.size() < 300) {
    const BaseVec pose(-2 + 4 * u(rng), -2 + 4 * u(rng), -M_PI + 2 * M_PI * u(rng));
    world::ReachGeometry g = world::reach_geometry(c.mount, pose, Vec3::Zero(), c.hand_rotation.col(2));
    const double rho = 0.2 + 0.7 * u(rng), bearing = (-1 + 2 * u(rng)) * c.reach.cone;
    const double rise = -c.reach.drop_max + (c.reach.wrist_max + c.reach.drop_max) * u(rng);
    const Vec3 link7 = g.shoulder + Vec3(rho * std::cos(pose[2] + bearing), rho * std::sin(pose[2] + bearing), rise);
    const Vec3 target = link7 + world::kHandLength * c.hand_rotation.col(2);
    PlacementResult r;
    if (p.feasible(pose, target, empty, r) == Status::kOk) pairs.emplace_back(pose, target);
  }
  int from_place = 0;
  while (from_place < 100) {
    const ObstacleMap map = random_map(rng);
    const Vec3 target = random_target(rng, map);
    PlacementResult r;
    if (p.place(random_preference(rng, target), target, map, r) != Status::kOk) continue;
    pairs.emplace_back(r.pose, target);
    ++from_place;
  }
  double max_pos = 0.0, max_rot = 0.0, max_wrist = 0.0;
  int seeds = 0, failures = 0;
  for (const auto& [pose, target] : pairs) {
    const test::IkAnswer ik = test::solve_ik(c.mount, pose, target, c.hand_rotation);
    const world::ReachGeometry g = world::reach_geometry(c.mount, pose, target, c.hand_rotation.col(2));
    max_wrist = std::max(max_wrist, g.wrist_distance);
    seeds += ik.seeds_tried;
    if (!ik.reached) {
      ++failures;
      ADD_FAILURE() << "not reached: pose " << pose.transpose() << " target " << target.transpose() << " wrist "
                    << g.wrist_distance << " rise " << g.rise << " bearing " << g.bearing << " error "
                    << ik.position_error;
      continue;
    }
    EXPECT_TRUE(test::within_limits(ik.q));
    max_pos = std::max(max_pos, ik.position_error);
    max_rot = std::max(max_rot, ik.orientation_error);
  }
  std::printf("%zu accepted pairs (%d from place()): %d not reached; max position error %.2e m, orientation %.2e "
              "rad, %.2f seeds per pair, largest wrist distance %.4f m\n", pairs.size(), from_place, failures,
              max_pos, max_rot, static_cast<double>(seeds) / pairs.size(), max_wrist);
}

// The IK oracle is able: just outside the accepted shell (wrist distance 0.70-0.715 m, below the 0.7194 m bound)
// it still reaches most targets in front, so its failures below mean something.
TEST(BasePlacementReach, IkOracleReachesTargetsJustInsideTheKinematicBound) {
  std::mt19937_64 rng(kPlacementSeed + 2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const BasePlacementConfig c{};
  int reached = 0;
  constexpr int kTargets = 100;
  for (int k = 0; k < kTargets; ++k) {
    const BaseVec pose(0, 0, 0);
    const world::ReachGeometry g0 = world::reach_geometry(c.mount, pose, Vec3::Zero(), c.hand_rotation.col(2));
    const double w = 0.70 + 0.015 * u(rng), elev = -0.3 + 0.6 * u(rng), bearing = -1.2 + 2.4 * u(rng);
    const double rho = world::kWristOffset + w * std::cos(elev);
    const Vec3 link7 = g0.shoulder + Vec3(rho * std::cos(bearing), rho * std::sin(bearing), w * std::sin(elev));
    const Vec3 target = link7 + world::kHandLength * c.hand_rotation.col(2);
    reached += test::solve_ik(c.mount, pose, target, c.hand_rotation).reached ? 1 : 0;
  }
  std::printf("%d of %d targets with wrist distance in [0.700, 0.715] m reached\n", reached, kTargets);
  EXPECT_GE(reached, 90);
}

// Refusals are sound against physics: with the shell opened to the kinematic bound (wrist distance <= 0.7194 m,
// no minimum, no depth limit; the cone and the horizontal minimum are kept as rules), a refused target is reached
// by the IK from none of the clear grid poses nearest to reaching it, and every clear grid pose is beyond the bound.
TEST(BasePlacementReach, RefusedTargetsAreReachedFromNoClearPose) {
  std::mt19937_64 rng(kPlacementSeed + 3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  BasePlacementConfig outer{};
  outer.reach.wrist_max = world::kWristReachBound;
  outer.reach.wrist_min = 1e-3;
  outer.reach.drop_max = world::kWristReachBound;
  BasePlacement& p = configured(outer);
  int refused = 0, ik_runs = 0, scenes = 0;
  double nearest_wrist = 1e300;
  while (refused < kRefusedTargets && scenes < 400) {
    ++scenes;
    // A 2 m square table and a target 0.55-0.90 m in from its west edge (straddling the reach from that edge), or
    // anywhere over a table of 0.8-2.4 m, or high up beside it.
    ObstacleMap map{};
    const double pick = u(rng);
    const double hx = pick < 0.6 ? 1.0 : 0.4 + 0.8 * u(rng), hy = pick < 0.6 ? 1.0 : 0.4 + 0.8 * u(rng);
    add(map, {-hx, hx, -hy, hy, 0.6 + 0.4 * u(rng), ObstacleKind::kTable});
    const Obstacle& t = map.boxes[0];
    const double top = t.top_z + 0.05 + 0.3 * u(rng);
    const Vec3 target = pick < 0.6   ? Vec3(-hx + 0.55 + 0.35 * u(rng), -0.3 + 0.6 * u(rng), top)
                        : pick < 0.9 ? Vec3(-hx + 2 * hx * u(rng), -hy + 2 * hy * u(rng), top)
                                     : Vec3(hx + 0.3 * u(rng), -hy + 2 * hy * u(rng), 1.4 + 0.4 * u(rng));
    PlacementResult r;
    if (p.place(random_preference(rng, target), target, map, r) == Status::kOk) continue;
    if (r.reason != PlacementReason::kNoClearPose && r.reason != PlacementReason::kTargetTooHigh) continue;
    ++refused;
    // Clear grid poses (every rule but the wrist distance) whose wrist distance is below 0.85 m, nearest first.
    std::vector<std::pair<double, BaseVec>> clear;
    BasePlacementConfig rules = outer;
    rules.reach.wrist_max = 10.0;
    const Vec3 link7 = target - world::kHandLength * outer.hand_rotation.col(2);
    constexpr double kRadius = world::kWristOffset + 0.85, kStep = 0.025;
    for (int k = 0; k < 72; ++k) {
      const double yaw = -M_PI + k * (2 * M_PI / 72);
      const double cx = link7.x() - std::cos(yaw) * outer.mount.x, cy = link7.y() - std::sin(yaw) * outer.mount.x;
      for (double x = cx - kRadius; x <= cx + kRadius; x += kStep) {
        for (double y = cy - kRadius; y <= cy + kRadius; y += kStep) {
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) > kRadius * kRadius) continue;
          const BaseVec pose(x, y, yaw);
          const double w = test::oracle_geometry(outer, pose, target).wrist_distance;
          if (w > 0.85 || !test::oracle_feasible(rules, map, pose, target, 0.0)) continue;
          clear.emplace_back(w, pose);
        }
      }
    }
    std::sort(clear.begin(), clear.end(), [](auto& a, auto& b) { return a.first < b.first; });
    if (!clear.empty()) {
      nearest_wrist = std::min(nearest_wrist, clear.front().first);
      EXPECT_GT(clear.front().first, world::kWristReachBound) << "target " << target.transpose();
    }
    for (std::size_t i = 0; i < std::min<std::size_t>(8, clear.size()); ++i) {
      ++ik_runs;
      const test::IkAnswer ik = test::solve_ik(outer.mount, clear[i].second, target, outer.hand_rotation);
      EXPECT_FALSE(ik.reached) << "target " << target.transpose() << " reached from " << clear[i].second.transpose();
    }
  }
  std::printf("%d refused targets in %d scenes, %d IK runs from the nearest clear poses, none reached; nearest clear "
              "grid pose's wrist distance %.4f m (bound %.4f m)\n", refused, scenes, ik_runs,
              nearest_wrist, world::kWristReachBound);
  EXPECT_GE(refused, kRefusedTargets);
  EXPECT_GE(ik_runs, kRefusedTargets);
}

TEST(BasePlacementPlace, DoesNotAllocate) {
  std::mt19937_64 rng(kPlacementSeed + 4);
  BasePlacement& p = configured();
  std::vector<std::pair<ObstacleMap, std::pair<BaseVec, Vec3>>> cases;
  for (int k = 0; k < 50; ++k) {
    const ObstacleMap m = random_map(rng);
    const Vec3 t = random_target(rng, m);
    cases.push_back({m, {random_preference(rng, t), t}});
  }
  int ok = 0;
  PlacementResult r;
  wbl::test::AllocGuard guard;
  for (const auto& [m, q] : cases) ok += p.place(q.first, q.second, m, r) == Status::kOk ? 1 : 0;
  guard.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
  EXPECT_GT(ok, 10);
}

}  // namespace
