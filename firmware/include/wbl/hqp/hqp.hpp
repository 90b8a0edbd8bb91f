#pragma once
/// @file hqp.hpp
/// Hierarchical (lexicographic) least squares with box bounds and general inequality rows, sized at compile time
/// (paper §2.3).
///
///   rows:     w* = argmin_{lo <= x <= hi} ||max(0, C x - d)||^2        (the inequality level, above level 0)
///   level 0:  x0* in S0 = argmin_{lo <= x <= hi, C x <= d + w*} ||A_0 x - b_0||^2
///   level k:  xk* in Sk = argmin_{x in S(k-1)}  ||A_k x - b_k||^2          (exact priority, not a weighted sum)
///   tie-break (optional, Settings::tie_break): x* = argmin_{x in S(L-1)} ||x - x_tie||^2  -> unique answer even when
///             the task levels leave variables undetermined (e.g. the "without base tracking" ablation).
///
/// Level k's optimum is carried to level k+1 as (a) the bounds that are strongly active at level k (non-zero
/// multiplier) become fixed, and (b) the remaining freedom is the nullspace of A_k within the previous freedom. The
/// level's residual is kept as it is: an unreachable (saturated) level never turns into an infeasible equality
/// (Kanoun et al., IEEE T-RO 2011; Escande et al., IJRR 2014). Algorithm: primal active set on the box and the
/// rows, one
/// orthonormal nullspace basis per level,
/// hand-written Householder QR (no Eigen decompositions, no heap, no exceptions); a level whose A Z has full column
/// rank (the usual level 2) takes its steps by the range-space method instead. See detail/solver_impl.hpp.
///
/// Inequality rows (Problem::c, d, row_count; at most kHqpMaxInequalityRows): the slack formulation of Kanoun et
/// al. (T-RO 2011), min ||w||^2 s.t. C x - d <= w, solved as its own level before level 0. When {box, C x <= d} is
/// feasible, w* = 0 and the rows are hard constraints of every level; when it is not, the rows' violation is
/// minimised over the box first and each violated row is then held at exactly its optimal violation (it is relaxed
/// by w*_i and no more) for the lower levels. The violated rows at that optimum are kRelaxed and flagged
/// (Flags::rows_infeasible). row_count = 0 is exactly the box-only solver (same arithmetic, bit-identical answers).
/// See detail/inequality_rows.hpp.
///
/// Project instance: WholeBodyHqp (x = joint velocities dq [rad/s | m/s], 10 variables; level 0 = 6-row CLIK,
/// level 1 = 10-row base tracking + arm posture).
#include <array>
#include <cstdint>
#include <tuple>

#include <Eigen/Core>

#include "wbl/config.hpp"
#include "wbl/status.hpp"

namespace wbl::hqp {

/// Per-variable bound state at the returned solution.
enum class BoundState : std::int8_t {
  kFree = 0,    ///< strictly inside the box (or not in the working set)
  kLower = -1,  ///< x_i == lo_i and in the working set
  kUpper = 1,   ///< x_i == hi_i and in the working set
  kFixed = 2,   ///< lo_i == hi_i (given, or after box repair): x_i is that value
};

/// Per-row state of the inequality rows C x <= d at the returned solution.
enum class RowState : std::int8_t {
  kInactive = 0,  ///< not held (c_i x <= d_i; may still be met with equality by chance), or beyond row_count
  kActive = 1,    ///< held at c_i x = d_i by the working set or locked by a level
  kRelaxed = 2,   ///< infeasible row set: violated by its minimal amount w*_i > 0 (c_i x = d_i + w*_i, held)
};

/// bound locked by the inequality-row level (Result::locked_at), which comes before level 0
inline constexpr std::int8_t kLockedByRows = -2;

/// Algorithm outcome (separate from the call Status).
enum class Outcome : std::uint8_t {
  kOptimal = 0,     ///< every level (and the tie-break) satisfied its KKT conditions to tolerance
  kIterationLimit,  ///< Settings::max_iterations reached: x is the best feasible iterate (box satisfied, earlier
                    ///< levels optimal, the interrupted level improved monotonically but not necessarily optimal)
  kInvalidInput,    ///< NaN/Inf in the problem: x = 0 (safe), nothing else is meaningful
};

/// Named flags of one solve (several can be set at once).
struct Flags {
  bool iteration_limit = false;    ///< see Outcome::kIterationLimit
  bool box_repaired = false;       ///< some lo_i > hi_i: variable fixed at the midpoint (nearest feasible, minimax)
  bool invalid_input = false;      ///< NaN/Inf in A, b, lo, hi or x_tie
  bool warm_started = false;       ///< the previous solve's working set and iterate were used as the start
  bool level_unreachable = false;  ///< some level kept a non-zero residual at its optimum (saturated task)
  bool rows_infeasible = false;    ///< {box, C x <= d} is empty: the rows are relaxed by their minimal violation
};

/// Solver settings (validated by Solver::configure; the defaults are valid and are what the project uses).
struct Settings {
  /// total active-set iterations over all levels of one pass, [1, 1000] (with rows: the box-only screening pass
  /// and, when a row is violated, the row-aware pass have this budget each; see Solver::solve)
  int max_iterations = 60;
  bool tie_break = true;          ///< add the final min ||x - x_tie||^2 level
  bool warm_start = true;         ///< start from the previous solve's working set and iterate
  double rank_tolerance = 1e-10;  ///< relative pivot threshold of the rank-revealing QR, (0, 1e-3]
  double dual_tolerance = 1e-11;  ///< relative multiplier threshold for releasing a bound, (0, 1e-3]
  double lock_tolerance = 1e-9;   ///< relative multiplier threshold for fixing a bound for lower levels, (0, 1e-3]
};

/// One least-squares level: ||A x - b||^2 with compile-time Rows.
template <int N, int Rows>
struct Level {
  Eigen::Matrix<double, Rows, N> a = Eigen::Matrix<double, Rows, N>::Zero();  ///< task matrix
  Eigen::Matrix<double, Rows, 1> b = Eigen::Matrix<double, Rows, 1>::Zero();  ///< task target
};

/// The problem: inequality rows (highest priority), levels in priority order (level 0 first), the box, and the
/// tie-break target. Every field is written by the caller each tick; the solver never keeps a reference to it.
template <int N, int... Rows>
struct Problem {
  static constexpr int kVars = N;
  static constexpr int kLevels = static_cast<int>(sizeof...(Rows));
  static constexpr std::array<int, sizeof...(Rows)> kRows{Rows...};
  static constexpr int kMaxRows = kHqpMaxInequalityRows;  ///< capacity of the inequality block
  using Vector = Eigen::Matrix<double, N, 1>;
  using RowMatrix = Eigen::Matrix<double, kMaxRows, N>;
  using RowVector = Eigen::Matrix<double, kMaxRows, 1>;

  /// Inequality rows C x <= d (rows [0, row_count) in use; the others are ignored, whatever they hold). Units: C x
  /// in d's units (the project: distance rates [m/s]).
  RowMatrix c = RowMatrix::Zero();
  RowVector d = RowVector::Zero();
  int row_count = 0;  ///< in [0, kMaxRows]; outside it the input is invalid

  std::tuple<Level<N, Rows>...> levels;  ///< access with level<K>() below
  Vector lo = Vector::Constant(-1.0);    ///< lower bounds (lo_i > hi_i is repaired and flagged)
  Vector hi = Vector::Constant(1.0);     ///< upper bounds
  Vector x_tie = Vector::Zero();         ///< tie-break target (0: minimum-norm answer)

  template <int K>
  [[nodiscard]] auto& level() noexcept {
    return std::get<K>(levels);
  }
  template <int K>
  [[nodiscard]] const auto& level() const noexcept {
    return std::get<K>(levels);
  }
};

/// Output of one solve (caller-owned).
template <int N, int Levels>
struct Result {
  static constexpr int kMaxRows = kHqpMaxInequalityRows;
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();  ///< the solution (always inside the box)
  Outcome outcome = Outcome::kInvalidInput;
  Flags flags{};
  int iterations = 0;  ///< active-set iterations of the answer's pass, all levels + tie-break
  /// With rows that the box-only answer violates: the iterations of the discarded box-only screening pass (each
  /// pass has Settings::max_iterations of its own); 0 otherwise.
  int screening_iterations = 0;
  std::array<double, Levels> objective{};  ///< ||A_k x - b_k||^2 per level at x
  std::array<BoundState, N> bound{};       ///< bound state per variable at x
  /// level at which the bound was fixed for lower levels, -1 if never, kLockedByRows by the inequality-row level
  std::array<std::int8_t, N> locked_at{};
  int active_bounds = 0;                 ///< variables in kLower/kUpper/kFixed
  int free_dim = 0;                      ///< dimension of the freedom left after the last task level
  std::array<RowState, kMaxRows> row{};  ///< state per inequality row (kInactive beyond row_count)
  double row_violation = 0.0;            ///< ||max(0, C x - d)||^2 at x, in d's units squared
  int active_rows = 0;                   ///< rows in kActive/kRelaxed
};

}  // namespace wbl::hqp

#include "wbl/hqp/detail/solver_state.hpp"

namespace wbl::hqp {

/// The solver for one problem shape. Owns all its workspace (no heap); not thread-safe; one instance per loop.
template <int N, int... Rows>
class Solver {
 public:
  using ProblemType = Problem<N, Rows...>;
  using ResultType = Result<N, static_cast<int>(sizeof...(Rows))>;
  static constexpr int kVars = N;
  static constexpr int kLevels = static_cast<int>(sizeof...(Rows));

  Solver() noexcept = default;

  /// Validates and stores the settings; on failure (kInvalidConfig) the previous settings stay.
  [[nodiscard]] Status configure(const Settings& settings) noexcept;
  [[nodiscard]] const Settings& settings() const noexcept { return settings_; }

  /// Solves `p` into `out`. With rows (row_count > 0) the box-only hierarchy is solved first; its answer is returned
  /// when it meets every row (it is then the lexicographic optimum with the rows), else the row-aware solve runs from
  /// the same start. Returns kOk when out.x is a valid command (outcome kOptimal or kIterationLimit),
  /// kInvalidArgument for NaN/Inf input (out.x = 0, outcome kInvalidInput, the warm start is dropped).
  [[nodiscard]] Status solve(const ProblemType& p, ResultType& out) noexcept;

  /// Forget the warm start: the next solve is cold.
  void reset_warm_start() noexcept { state_.warm_valid = false; }

 private:
  /// One pass of the hierarchy over the first row_count rows (solver_impl.hpp).
  [[nodiscard]] int run_pass(const ProblemType& p, bool warm, int row_count, bool& box_repaired) noexcept;

  Settings settings_{};
  detail::SolverState<N, Rows...> state_{};
};

/// Project instance: 10 joint velocities, level 0 = EE CLIK (6 rows), level 1 = base tracking + arm posture (10).
using WholeBodyHqp = Solver<kDof, kHqpLevel1Rows, kHqpLevel2Rows>;
using WholeBodyHqpProblem = WholeBodyHqp::ProblemType;
using WholeBodyHqpResult = WholeBodyHqp::ResultType;

}  // namespace wbl::hqp

#include "wbl/hqp/detail/solver_impl.hpp"  // template definitions

namespace wbl::hqp {
extern template class Solver<kDof, kHqpLevel1Rows, kHqpLevel2Rows>;
}  // namespace wbl::hqp
