// The pick family: the demonstrated pick-and-place (object at A, placed at B), with the object moved 1-2 times to
// random points on the table top before the learned grasp. No via times and no skill overrides: the skill file's
// defaults decide the timing (goal_policy.hpp: a pick at the learned pick time, the place at the learned place time).
#include "wbl/campaign/generator.hpp"

namespace wbl::campaign {
namespace {

constexpr double kFirstMoveEarliest = 1.0;  ///< [s]
constexpr double kFirstMoveLatest = 8.0;    ///< [s]
constexpr double kMoveGapMin = 2.0, kMoveGapMax = 6.0;  ///< [s] between the two moves
/// [m] the object's grasp point above the table top: a person puts it down anywhere on the top.
constexpr double kObjectHeightMin = 0.03, kObjectHeightMax = 0.10;

}  // namespace

/// [s] how long a pick-and-place run lasts: the learned span, time to settle after the release, and the time the
/// base needs when the object stands at the table's far side: around the table and back (about 5 m each way at the
/// base reference's 1 m/s cap, wbl/skill/reference_clock.hpp), which the governed clock adds to the run time.
double pick_run_duration(const TaskTiming& timing) noexcept { return timing.span_end + 1.66 + 10.0; }

void make_pick_case(SplitMix64& rng, const TaskTiming& timing, CampaignCase& out, ScenarioSpec& spec) {
  const int n_moves = rng.integer(1, 2);
  spec.duration = pick_run_duration(timing);
  spec.object_start = kPickPointA;
  spec.has_place = true;
  spec.place = kPlacePointB;
  double t = rng.uniform(kFirstMoveEarliest, kFirstMoveLatest);
  for (int m = 0; m < n_moves; ++m) {
    const Vec3 p = rounded(table_top_point(rng, kObjectHeightMin, kObjectHeightMax));
    spec.moves.push_back(TextMove{rounded(t), p});
    out.moves.push_back(MoveTag{"table", p, rounded(t), true});
    t += rng.uniform(kMoveGapMin, kMoveGapMax);
  }
  out.kind = n_moves == 1 ? "1 move" : "2 moves";
  out.reachable = true;
  out.expectation = "every target on the table top, moved before the learned grasp time";
}

}  // namespace wbl::campaign
