#pragma once
/// @file base_obstacle_box.hpp
/// The base footprint's velocity dampers (collision_rows.hpp) as hard limits of the HQP: each base row
/// c' dq_b <= d (c on the world-frame base rates [dx m/s, dy m/s, dyaw rad/s], d [m/s]) tightens the base joints'
/// box to a sub-box on which the row holds everywhere, so every level (the EE task first) is solved with the base
/// kept clear, and the arm takes over what the base may not do. Box form, because the HQP's hard constraints are
/// per-joint boxes; the price is conservatism (the budget d is shared between the coordinates a row involves).
///
/// Per row, with best = min over the box of c' v and worst = its max: worst <= d leaves the box; best <= d < worst
/// moves every coordinate's side that raises c' v toward the other side by the factor s = (d - best) / (worst -
/// best), so the new worst is exactly d; best > d (the base cannot slow down enough within this tick's acceleration
/// box) collapses the involved coordinates to the corner of least approach and reports it. Rows are applied in order
/// (the most urgent first); each result is a sub-box of the previous one, so earlier rows stay satisfied.
#include "wbl/control/collision_rows.hpp"
#include "wbl/types.hpp"

namespace wbl::control {

struct BaseObstacleBoxResult {
  int rows_applied = 0;           ///< base rows that tightened the box
  bool short_of_braking = false;  ///< some row could not be met within the box (collapsed to least approach)
};

/// Tightens [lo, hi] (base rates, lo <= hi) by the base rows of `rows` (CollisionBody::kBase); other rows are
/// ignored. Bounded: at most kHqpMaxInequalityRows rows.
[[nodiscard]] BaseObstacleBoxResult tighten_base_box(const CollisionRows& rows, BaseVec& lo, BaseVec& hi) noexcept;

}  // namespace wbl::control
