#pragma once
/// @file config.hpp
/// Every compile-time size of the project: DoF counts, KMP dimensions and buffer capacities. Nothing else in the
/// code base may hard-code one of these numbers; change a size here and every buffer follows.
#include <cstdint>

namespace wbl {

// ---- Robot ---------------------------------------------------------------------------------------------------------
inline constexpr int kBaseDof = 3;               ///< holonomic base: x [m], y [m], yaw [rad] (world frame)
inline constexpr int kArmDof = 7;                ///< Franka Panda joints
inline constexpr int kDof = kBaseDof + kArmDof;  ///< whole-body joint vector q = [q_b; q_a]
inline constexpr int kTaskDim = 6;               ///< EE task: linear (3) + angular (3)

// ---- Control loop ---------------------------------------------------------------------------------------------------
inline constexpr std::uint32_t kControlPeriodUs = 1000;  ///< 1 kHz (paper §3.2.1: dt = 0.001 s)
inline constexpr double kControlPeriodS = 1e-3;

// ---- HQP (paper §2.3): level 1 = EE CLIK, level 2 = base tracking (3) + arm posture (7) -------------------------
inline constexpr int kHqpLevel1Rows = kTaskDim;            ///< CLIK rows (eq. 5)
inline constexpr int kHqpLevel2Rows = kBaseDof + kArmDof;  ///< H_b + H_a rows (eq. 7)

// ---- Base routes (wbl::world::BaseRoutePlanner) -----------------------------------------------------------------
/// Corners of one base route around the tables (one table: at most two, from one side to the opposite side).
inline constexpr int kBaseRouteCapacity = 2;
/// Replaced route windows of one goal still fading out (skill/route_overlay_slot.hpp): updates closer together
/// than the fade (1 s of reference time) beyond this drop the oldest, with a reference step (counted)
inline constexpr int kRouteRetiringCapacity = 3;

// ---- T-KMP: time -> xi = [EE position (3), EE velocity (3), base pose x, y, yaw (3)] ----------------------------
inline constexpr int kTkmpInputDim = 1;
inline constexpr int kTkmpOutputDim = 9;
inline constexpr int kTkmpReferenceCapacity = 128;  ///< max GMR reference points {s_n, mu_n, Sigma_n}
inline constexpr int kTkmpViaCapacity = 8;          ///< max simultaneously active via-points

// ---- M-KMP: EE position (3) -> base pose (3) -------------------------------------------------------------------
inline constexpr int kMkmpInputDim = 3;
inline constexpr int kMkmpOutputDim = 3;
inline constexpr int kMkmpReferenceCapacity = 128;
inline constexpr int kMkmpViaCapacity = 1;

// ---- KMP via-point updates (wbl::kmp::Kmp, wbl::kmp::ReactiveReference) ----------------------------------------
inline constexpr int kKmpMaxViaEditsPerUpdate = 4;  ///< via edits committed atomically by one Kmp::apply() call
/// Task goals a ReactiveReference holds at once: the T-KMP via buffer minus the start via and the continuity anchor.
inline constexpr int kReactiveGoalCapacity = kTkmpViaCapacity - 2;

// ---- World (static obstacle map: tables, walls) ------------------------------------------------------------------
inline constexpr int kObstacleCapacity = 16;  ///< axis-aligned boxes in one wbl::world::ObstacleMap

// ---- HQP collision rows (velocity dampers above the CLIK level) ------------------------------------------------
/// General inequality rows C dq <= d at the highest HQP priority: base footprint vs obstacles, hand points vs
/// table tops. Rows beyond this many (the farthest obstacles) are dropped by the row builder.
inline constexpr int kHqpMaxInequalityRows = 16;

}  // namespace wbl
