#pragma once
/// @file hqp.hpp
/// Hierarchical (lexicographic) least squares with box bounds, sized at compile time (paper §2.3).
///
///   level 0:  x0* in S0 = argmin_{lo <= x <= hi} ||A_0 x - b_0||^2
///   level k:  xk* in Sk = argmin_{x in S(k-1)}  ||A_k x - b_k||^2          (exact priority, not a weighted sum)
///   tie-break (optional, Settings::tie_break): x* = argmin_{x in S(L-1)} ||x - x_tie||^2  -> unique answer even when
///             the task levels leave variables undetermined (e.g. the "without base tracking" ablation).
///
/// Level k's optimum is carried to level k+1 as (a) the bounds that are strongly active at level k (non-zero
/// multiplier) become fixed, and (b) the remaining freedom is the nullspace of A_k within the previous freedom. The
/// level's residual is kept as it is: an unreachable (saturated) level never turns into an infeasible equality
/// (Kanoun et al., IEEE T-RO 2011; Escande et al., IJRR 2014). Algorithm: primal active set on the box, one
/// orthonormal nullspace basis per level,
/// hand-written Householder QR (no Eigen decompositions, no heap, no exceptions); a level whose A Z has full column
/// rank (the usual level 2) takes its steps by the range-space method instead. See detail/solver_impl.hpp.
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
};

/// Solver settings (validated by Solver::configure; the defaults are valid and are what the project uses).
struct Settings {
  int max_iterations = 60;        ///< total active-set iterations over all levels, [1, 1000]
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

/// The problem: levels in priority order (level 0 first), the box, and the tie-break target.
/// Every field is written by the caller each tick; the solver never keeps a reference to it.
template <int N, int... Rows>
struct Problem {
  static constexpr int kVars = N;
  static constexpr int kLevels = static_cast<int>(sizeof...(Rows));
  static constexpr std::array<int, sizeof...(Rows)> kRows{Rows...};
  using Vector = Eigen::Matrix<double, N, 1>;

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
  Eigen::Matrix<double, N, 1> x = Eigen::Matrix<double, N, 1>::Zero();  ///< the solution (always inside the box)
  Outcome outcome = Outcome::kInvalidInput;
  Flags flags{};
  int iterations = 0;                      ///< active-set iterations, all levels + tie-break
  std::array<double, Levels> objective{};  ///< ||A_k x - b_k||^2 per level at x
  std::array<BoundState, N> bound{};       ///< bound state per variable at x
  std::array<std::int8_t, N> locked_at{};  ///< level at which the bound was fixed for lower levels, -1 if never
  int active_bounds = 0;                   ///< variables in kLower/kUpper/kFixed
  int free_dim = 0;                        ///< dimension of the freedom left after the last task level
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

  /// Solves `p` into `out`. Returns kOk when out.x is a valid command (outcome kOptimal or kIterationLimit),
  /// kInvalidArgument for NaN/Inf input (out.x = 0, outcome kInvalidInput, the warm start is dropped).
  [[nodiscard]] Status solve(const ProblemType& p, ResultType& out) noexcept;

  /// Forget the warm start: the next solve is cold.
  void reset_warm_start() noexcept { state_.warm_valid = false; }

 private:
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
