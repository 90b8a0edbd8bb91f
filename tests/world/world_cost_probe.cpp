// Instruction-count probe (not a test): the placement and collision-row calls behind the figures in
// world/base_placement.hpp. Under callgrind each call is collected alone and dumped under its name:
//   valgrind --tool=callgrind --collect-atstart=no build/release/tests/world/world_cost_probe
//   grep -H -E '^(desc: Trigger|summary)' callgrind.out.*
// The random scenes are those of base_placement_test.cpp's generators (same seed).
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define WBL_PROBE_BEGIN()     \
  do {                        \
    CALLGRIND_ZERO_STATS;     \
    CALLGRIND_TOGGLE_COLLECT; \
  } while (0)
#define WBL_PROBE_END(name)        \
  do {                             \
    CALLGRIND_TOGGLE_COLLECT;      \
    CALLGRIND_DUMP_STATS_AT(name); \
  } while (0)
#else
#define WBL_PROBE_BEGIN() \
  do {                    \
  } while (0)
#define WBL_PROBE_END(name) \
  do {                      \
  } while (0)
#endif

#include "wbl/control/collision_rows.hpp"
#include "wbl/kinematics/panda.hpp"
#include "random_scenes.hpp"
#include "wbl/world/base_placement.hpp"

using namespace wbl;
using namespace wbl::world;
using wbl::test::random_map;
using wbl::test::random_preference;
using wbl::test::random_target;

namespace {

BasePlacement g_p;
control::CollisionRowBuilder g_b;

}  // namespace

int main() {
  if (g_p.configure(BasePlacementConfig{}) != Status::kOk) return 1;
  if (g_b.configure(control::CollisionRowsConfig{}) != Status::kOk) return 1;
  const ObstacleMap lab = paper_lab();
  PlacementResult r;
  struct Case {
    const char* name;
    BaseVec pref;
    Vec3 t;
    ObstacleMap m;
  };
  ObstacleMap deep = lab;
  deep.boxes[0].x_max = 5.4;
  std::vector<Case> cases{{"feasible_preference", BaseVec(2.75, 0.5, 0.1), Vec3(3.6, 0.5, 0.93), lab},
                          {"paper_grasp", BaseVec(2.872, 0.480, 1.049), Vec3(3.678, 0.563, 0.930), lab},
                          {"preference_in_table", BaseVec(3.6, 0.5, 0.0), Vec3(3.6, 0.5, 0.93), lab},
                          {"refusal_deep_table", BaseVec(3.0, 0.6, 0.0), Vec3(4.4, 0.6, 0.93), deep},
                          {"refusal_below_top", BaseVec(2.75, 0.5, 0.0), Vec3(3.6, 0.5, 0.70), lab}};
  for (auto& c : cases) {
    WBL_PROBE_BEGIN();
    const Status s = g_p.place(c.pref, c.t, c.m, r);
    WBL_PROBE_END(c.name);
    std::printf("%s: status %d solves %d\n", c.name, static_cast<int>(s), r.planar_solves);
  }
  std::mt19937_64 rng(0x5EED'0B57'0100ULL);
  for (int k = 0; k < 200; ++k) {
    const ObstacleMap m = random_map(rng);
    const Vec3 t = random_target(rng, m);
    const BaseVec pref = random_preference(rng, t);
    char name[64];
    std::snprintf(name, sizeof name, "random_%03d", k);
    WBL_PROBE_BEGIN();
    const Status s = g_p.place(pref, t, m, r);
    WBL_PROBE_END(name);
    std::printf("%s: status %d solves %d reason %d dist %.3f\n", name, static_cast<int>(s), r.planar_solves,
                (int)r.reason, r.distance);
  }
  // Rows: states near the paper's table.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  control::CollisionRows rows;
  JointVec q;
  q << 2.75, 0.5, 0.0, Eigen::Map<const ArmVec>(kinematics::panda::kQReady.data());
  WBL_PROBE_BEGIN();
  (void)g_b.build(q, lab, rows);
  WBL_PROBE_END("rows_ready_facing_table");
  std::printf("rows_ready_facing_table: %d rows\n", rows.count);
  for (int k = 0; k < 100; ++k) {
    JointVec s;
    s << 2.55 + 0.6 * u(rng), -0.6 + 2.4 * u(rng), -M_PI + 2 * M_PI * u(rng), ArmVec::Zero();
    for (int i = 0; i < 7; ++i)
      s[3 + i] = kinematics::panda::kQMin[i] + u(rng) * (kinematics::panda::kQMax[i] - kinematics::panda::kQMin[i]);
    char name[64];
    std::snprintf(name, sizeof name, "rows_%03d", k);
    WBL_PROBE_BEGIN();
    (void)g_b.build(s, lab, rows);
    WBL_PROBE_END(name);
    std::printf("%s: %d rows\n", name, rows.count);
  }
}
