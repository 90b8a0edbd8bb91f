// The reach family: a reaching skill (grasp off) and 1-4 targets in free space, each left of, right of or behind the
// robot's path (the line from the base start to the demonstrated pick point A), 0.4-1.4 m high. Without via times
// the skill gives each reach the later of 2 s and the distance at 0.25 m/s (goal_policy.hpp); the person waits for
// that (plus a margin) before moving the object again, and every via time must fall inside the learned span.
#include <cstdio>
#include <string>

#include "wbl/campaign/generator.hpp"

namespace wbl::campaign {
namespace {

constexpr double kHeightMin = 0.4, kHeightMax = 1.4;  ///< [m] target heights
/// [m] along the path (fraction of its length) and to its side: left / right targets.
constexpr double kSideAlongMin = 0.1, kSideAlongMax = 0.9;
constexpr double kSideOffsetMin = 0.6, kSideOffsetMax = 2.0;
/// [m] behind the start (along the path, negative) and to either side.
constexpr double kBehindMin = 0.4, kBehindMax = 1.3, kBehindSide = 1.0;
constexpr double kWallMargin = 0.35;   ///< [m] targets keep this far inside the room's walls
constexpr double kTableMargin = 0.10;  ///< [m] and off the table (that is the pick family's)
/// [s] the person's wait after a reach's (estimated) via time, and the margin of that estimate: the skill measures
/// the lead from the EE where it is, the generator from the previous target.
constexpr double kWaitMin = 0.5, kWaitMax = 1.5, kLeadMargin = 1.0;
constexpr double kFirstMoveEarliest = 0.5, kFirstMoveLatest = 3.0;  ///< [s]
constexpr double kSpanMargin = 1.0;  ///< [s] last via time at least this before the end of the span
constexpr double kSettle = 3.0;      ///< [s] the run goes on this long after the last via time
constexpr int kMaxAttempts = 200;

constexpr const char* kSectorNames[] = {"left", "right", "behind"};

struct Room {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
};

/// The free floor inside the walls of world::paper_lab() (the walls' inner faces).
Room room_inside() {
  const world::ObstacleMap map = world::paper_lab();
  Room r{-1e9, 1e9, -1e9, 1e9};
  bool any = false;
  for (int i = 0; i < map.count; ++i) {
    const world::Obstacle& b = map.boxes[static_cast<std::size_t>(i)];
    if (b.kind != world::ObstacleKind::kWall) continue;
    any = true;
    const bool spans_x = b.x_max - b.x_min > b.y_max - b.y_min;  // a wall along x bounds y
    if (spans_x && b.y_max <= 0.0) r.y0 = b.y_max;
    if (spans_x && b.y_min >= 0.0) r.y1 = b.y_min;
    if (!spans_x && b.x_max <= 0.0) r.x0 = b.x_max;
    if (!spans_x && b.x_min >= 0.0) r.x1 = b.x_min;
  }
  return any ? r : Room{-5, 5, -5, 5};
}

Vec3 sample_target(SplitMix64& rng, int sector) {
  const Vec3 u3 = Vec3(kPickPointA[0], kPickPointA[1], 0.0).normalized();  // path direction, base start at 0
  const Vec3 left(-u3[1], u3[0], 0.0);
  const double length = Vec3(kPickPointA[0], kPickPointA[1], 0.0).norm();
  double along = 0.0, side = 0.0;
  if (sector == 2) {
    along = -rng.uniform(kBehindMin, kBehindMax);
    side = rng.uniform(-kBehindSide, kBehindSide);
  } else {
    along = length * rng.uniform(kSideAlongMin, kSideAlongMax);
    side = rng.uniform(kSideOffsetMin, kSideOffsetMax) * (sector == 0 ? 1.0 : -1.0);
  }
  Vec3 p = along * u3 + side * left;
  p[2] = rng.uniform(kHeightMin, kHeightMax);
  return rounded(p);
}

bool in_free_space(const Vec3& p) {
  const Room r = room_inside();
  if (p[0] < r.x0 + kWallMargin || p[0] > r.x1 - kWallMargin || p[1] < r.y0 + kWallMargin ||
      p[1] > r.y1 - kWallMargin) {
    return false;
  }
  return !over_box(lab_table(), p[0], p[1], kTableMargin);
}

}  // namespace

void make_reach_case(SplitMix64& rng, const TaskTiming& timing, CampaignCase& out, ScenarioSpec& spec) {
  spec.object_start = kPickPointA;
  spec.grasp = false;
  int n_moves = rng.integer(1, 4);
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    if (attempt > 0 && attempt % (kMaxAttempts / 4) == 0 && n_moves > 1) --n_moves;  // cannot fit: fewer moves
    spec.moves.clear();
    out.moves.clear();
    Vec3 from = kEeStart;
    double t = rounded(rng.uniform(kFirstMoveEarliest, kFirstMoveLatest));
    double last_via = 0.0;
    bool fits = true;
    for (int m = 0; m < n_moves && fits; ++m) {
      const int sector = rng.integer(0, 2);
      Vec3 p = sample_target(rng, sector);
      for (int k = 0; k < kMaxAttempts && !in_free_space(p); ++k) p = sample_target(rng, sector);
      const double lead = auto_reach_lead(from, p);
      last_via = t + lead;
      fits = in_free_space(p) && last_via + kLeadMargin <= timing.span_end - kSpanMargin;
      const bool reachable = p[2] <= max_tcp_height();
      spec.moves.push_back(TextMove{t, p});
      out.moves.push_back(MoveTag{kSectorNames[sector], p, t, reachable});
      if (reachable) from = p;  // the skill refuses the others: the EE stays where it was
      t = rounded(last_via + kLeadMargin + rng.uniform(kWaitMin, kWaitMax));
    }
    spec.duration = rounded(last_via + kSettle);
    if (fits && scenario_accepted(scenario_text(spec), "reach", nullptr)) break;
  }
  out.reachable = true;
  out.kind.clear();
  for (const auto& m : out.moves) {
    if (!out.kind.empty()) out.kind += ',';
    out.kind += m.where;
    out.reachable = out.reachable && m.reachable;
  }
  char bound[96];
  std::snprintf(bound, sizeof bound, "the validated reach shell's top with the hand down (%.3f m)", max_tcp_height());
  out.expectation = std::string(out.reachable ? "every target in free space below " : "a target above ") + bound;
}

}  // namespace wbl::campaign
