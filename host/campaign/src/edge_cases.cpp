// The edge family: the pick-and-place of the pick family (object at A, place at B, skill defaults), with one named
// edge case each, cycling through EdgeKind. Reachable ones are expected to pass; the unreachable ones (above the
// arm's reach, beyond a wall, inside the table, after the learned span) to be refused up front.
#include <algorithm>
#include <cmath>

#include "wbl/campaign/generator.hpp"
#include "wbl/skill/goal_policy.hpp"

namespace wbl::campaign {
namespace {

constexpr double kMoveEarliest = 2.0, kMoveLatest = 10.0;  ///< [s] moves of the kinds with a free time
constexpr double kObjectHeightMin = 0.03, kObjectHeightMax = 0.10;  ///< [m] above the table top (pick family's)
constexpr double kTwoMovesApart = 0.05;                   ///< [s]
constexpr double kGraspWindow = 0.3;                      ///< [s] either side of the learned grasp time
constexpr double kNudgeMin = 0.05, kNudgeMax = 0.25;      ///< [m] the object nudged during the grasp
constexpr double kAfterPlaceMin = 0.5, kAfterPlaceMax = 1.5;  ///< [s] after the learned place time
constexpr double kRepeatGapMin = 1.0, kRepeatGapMax = 4.0;    ///< [s] same spot twice
constexpr double kAboveReachMin = 1.45, kAboveReachMax = 1.60;  ///< [m]
constexpr double kThreeMetres = 3.0;                      ///< [m]
constexpr double kBeyondWallMin = 0.9, kBeyondWallMax = 1.5;  ///< [m] past the inner face of the +x wall
constexpr int kMaxAttempts = 200;

/// Open floor right of the robot's path, away from the table and the walls: where a person holds something up.
Vec3 open_floor_point(SplitMix64& rng, double z) { return Vec3(rng.uniform(0.5, 2.5), rng.uniform(-2.0, -0.8), z); }

/// A point 5-25 cm from A on the table top, at A's height (the object nudged where it stands).
Vec3 nudged_from_a(SplitMix64& rng) {
  const world::Obstacle t = lab_table();
  for (int k = 0; k < kMaxAttempts; ++k) {
    const double dx = rng.uniform(-1.0, 1.0), dy = rng.uniform(-1.0, 1.0);
    const double norm = std::sqrt(dx * dx + dy * dy);
    const double r = rng.uniform(kNudgeMin, kNudgeMax);
    if (norm < 0.1 || norm > 1.0) continue;  // uniform direction: points of the unit disc only
    const Vec3 p(kPickPointA[0] + r * dx / norm, kPickPointA[1] + r * dy / norm, kPickPointA[2]);
    if (over_box(t, p[0], p[1], -0.05)) return p;
  }
  return kPickPointA + Vec3(0.0, kNudgeMin, 0.0);
}

/// The +x wall's inner face of world::paper_lab() [m].
double east_wall_face() {
  const world::ObstacleMap map = world::paper_lab();
  double face = 0.0;
  for (int i = 0; i < map.count; ++i) {
    const world::Obstacle& b = map.boxes[static_cast<std::size_t>(i)];
    if (b.kind == world::ObstacleKind::kWall && b.y_max - b.y_min > b.x_max - b.x_min && b.x_min > face) {
      face = b.x_min;
    }
  }
  return face;
}

void add_move(CampaignCase& out, ScenarioSpec& spec, const char* where, double t, const Vec3& p, bool reachable) {
  const double tr = rounded(t);
  const Vec3 pr = rounded(p);
  spec.moves.push_back(TextMove{tr, pr});
  out.moves.push_back(MoveTag{where, pr, tr, reachable});
}

}  // namespace

void make_edge_case(SplitMix64& rng, int local, const TaskTiming& timing, CampaignCase& out, ScenarioSpec& spec) {
  out.edge = static_cast<EdgeKind>(local % kEdgeKindCount);
  out.kind = to_string(out.edge);
  spec.duration = pick_run_duration(timing);
  spec.object_start = kPickPointA;
  spec.has_place = true;
  spec.place = kPlacePointB;
  const world::Obstacle table = lab_table();
  switch (out.edge) {
    case EdgeKind::kTwoMoves50ms: {
      const double t = rng.uniform(kMoveEarliest, kMoveLatest);
      add_move(out, spec, "table", t, table_top_point(rng, kObjectHeightMin, kObjectHeightMax), true);
      add_move(out, spec, "table", t + kTwoMovesApart, table_top_point(rng, kObjectHeightMin, kObjectHeightMax),
               true);
      out.expectation = "two table-top targets, the second 50 ms after the first replaces it";
      break;
    }
    case EdgeKind::kMoveDuringGrasp:
      add_move(out, spec, "table", timing.t_pick + rng.uniform(-kGraspWindow, kGraspWindow), nudged_from_a(rng),
               true);
      out.expectation = "the object nudged 5-25 cm on the table while the gripper closes";
      break;
    case EdgeKind::kMoveAfterPlace: {
      const double t = timing.t_place + rng.uniform(kAfterPlaceMin, kAfterPlaceMax);
      const Vec3 p = table_top_point(rng, kObjectHeightMin, kObjectHeightMax);
      // The skill's automatic reach lead from the hand at the place point (goal_policy.hpp: the distance at
      // kAutoReachSpeed, between kMinReachLead and kMaxReachLead) must fit in the learned span; a reach that does
      // not is refused (a via time past the span end).
      const double lead = std::min(auto_reach_lead(kPlacePointB, p), skill::kMaxReachLead);
      const bool in_time = rounded(t) + lead <= timing.span_end;
      add_move(out, spec, "table", t, p, in_time);
      out.expectation = in_time ? "moved after the place, with time left in the learned span"
                                : "moved after the place: less than the skill's reach lead left in the span";
      break;
    }
    case EdgeKind::kSameSpotTwice: {
      const double t = rng.uniform(kMoveEarliest, kMoveLatest);
      const Vec3 p = table_top_point(rng, kObjectHeightMin, kObjectHeightMax);
      add_move(out, spec, "table", t, p, true);
      add_move(out, spec, "table", t + rng.uniform(kRepeatGapMin, kRepeatGapMax), p, true);
      out.expectation = "the same table-top point twice (the second makes no update)";
      break;
    }
    case EdgeKind::kAboveReach:
      add_move(out, spec, "floor", rng.uniform(kMoveEarliest, kMoveLatest),
               open_floor_point(rng, rng.uniform(kAboveReachMin, kAboveReachMax)), false);
      out.expectation = "above the Panda's reach with the hand down";
      break;
    case EdgeKind::kThreeMetresHigh:
      add_move(out, spec, "floor", rng.uniform(kMoveEarliest, kMoveLatest), open_floor_point(rng, kThreeMetres),
               false);
      out.expectation = "3 m above the floor";
      break;
    case EdgeKind::kBeyondWall:
      add_move(out, spec, "beyond wall", rng.uniform(kMoveEarliest, kMoveLatest),
               Vec3(east_wall_face() + rng.uniform(kBeyondWallMin, kBeyondWallMax), rng.uniform(-1.0, 2.0),
                    rng.uniform(0.8, 1.2)),
               false);
      out.expectation = "outside the room: no base pose inside the walls reaches it";
      break;
    case EdgeKind::kInsideTable:
      add_move(out, spec, "inside table", rng.uniform(kMoveEarliest, kMoveLatest),
               Vec3(rng.uniform(table.x_min + 0.1, table.x_max - 0.1), rng.uniform(table.y_min + 0.1, table.y_max - 0.1),
                    rng.uniform(0.2, table.top_z - 0.07)),
               false);
      out.expectation = "inside the table below its top: the scenario check rejects the file";
      break;
  }
  out.reachable = true;
  for (const auto& m : out.moves) out.reachable = out.reachable && m.reachable;
}

}  // namespace wbl::campaign
