#pragma once
/// @file solver_state.hpp
/// The solver's owned, fixed-size workspace (internal; see hqp.hpp for the public API).
///
/// Notation (solver_impl.hpp): x (N) the variables; the current level is ||A x - b||^2 with A (M x N). The freedom
/// left by the earlier levels is x = x_start + Z u with Z the basis (N x r). W is the working set (bounds held), Y_W
/// the rows of Z of the held variables, P = null(Y_W) (r x p) the face's free directions. Constraint ids: id < N is
/// variable id's bound, id = N + i is inequality row i (c_i x <= d_i, held like an upper bound: its row of Y_W is
/// c_i Z). Units are the caller's:
/// the project's x are joint velocities [rad/s | m/s], and every matrix here is dimensionless or in A's units.
#include <algorithm>
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "wbl/config.hpp"
#include "wbl/hqp/detail/householder.hpp"

namespace wbl::hqp::detail {

template <int N, int... Rows>
struct SolverState {
  // Every buffer starts zeroed: the padded fixed-size products in householder.hpp read (and multiply by zero) the
  // entries beyond the part in use, so those must never be uninitialised memory.
  static constexpr int kN = N;
  static constexpr int kIneq = kHqpMaxInequalityRows;  ///< capacity of the inequality block
  static constexpr int kIds = N + kIneq;               ///< constraint ids: N bounds, then the rows
  /// Largest row count of any level, including the N-row tie-break level: the length of the buffers whose zero
  /// padding enters padded reductions (ls_qr's reflectors), so it must not grow with the row capacity.
  static constexpr int kMaxRows = std::max({N, Rows...});
  /// ... and of the inequality-row level too: buffers read only through head<M> / loops over M (no padding).
  static constexpr int kMaxTaskRows = std::max(kMaxRows, kIneq);
  using Vec = Eigen::Matrix<double, N, 1>;
  using RowsByVars = Eigen::Matrix<double, kMaxTaskRows, N>;
  using RowsByRows = Eigen::Matrix<double, kMaxTaskRows, kMaxTaskRows>;
  using VarsByVars = Eigen::Matrix<double, N, N>;
  using RowVec = Eigen::Matrix<double, kMaxTaskRows, 1>;

  // --- Box and bound bookkeeping (per variable) ---
  Vec x = Vec::Zero();   ///< current iterate (N, always inside the box)
  Vec lo = Vec::Zero();  ///< lower bounds (N, after box repair)
  Vec hi = Vec::Zero();  ///< upper bounds (N, after box repair)
  // Indexed by constraint id (bounds, then rows):
  std::array<std::int8_t, kIds> bound_side{};  ///< -1 at lower, +1 at upper (rows: +1 held), 0 free (value)
  std::array<bool, kIds> in_working_set{};     ///< held at its bound in the current level's working set W
  std::array<bool, kIds> locked{};             ///< no longer a degree of freedom (fixed box or locked by a level)
  std::array<double, kIds> multiplier{};       ///< last multiplier (sign-corrected, >= 0 means "keep")
  std::array<int, kIds> working_set{};         ///< W: the held constraint ids, in insertion order
  int working_size = 0;                        ///< |W|
  // Indexed by variable:
  std::array<bool, N> fixed{};             ///< lo == hi (given or repaired)
  std::array<std::int8_t, N> locked_at{};  ///< level that locked the bound, -1 if none

  // --- Inequality rows (detail/inequality_rows.hpp) ---
  int row_count = 0;  ///< rows in use this solve (0: the box-only solver, nothing below is read)
  const Eigen::Matrix<double, kIneq, N>* row_c = nullptr;  ///< the caller's C, during solve() only
  /// sum_j |c_ij| per row (set each pass), the ratio test's rounding scale
  Eigen::Matrix<double, kIneq, 1> row_abs_sum = Eigen::Matrix<double, kIneq, 1>::Zero();
  Eigen::Matrix<double, kIneq, 1> row_bound =
      Eigen::Matrix<double, kIneq, 1>::Zero();  ///< d + w* (after the row level)
  std::array<bool, kIneq> row_violated{};       ///< in the row level's least-squares set (c_i x > d_i), then relaxed
  bool violated_changed = false;  ///< a violated row reached d_i in the ratio test (re-assemble the level)
  /// The row level's task: the violated rows of C (others zero) and their d, as an ordinary kIneq-row level.
  Eigen::Matrix<double, kIneq, N> violated_a = Eigen::Matrix<double, kIneq, N>::Zero();
  Eigen::Matrix<double, kIneq, 1> violated_b = Eigen::Matrix<double, kIneq, 1>::Zero();
  /// In the inequality-row level: the number of its task rows in use (the violated rows, packed first); -1 in every
  /// other level (all M rows in use).
  int row_task_rows = -1;
  /// Zero the rows of A Z that are constant on Z up to rounding (zero_negligible_task_rows): in the inequality-row
  /// level and once a row is locked; never without rows.
  bool clean_task_rows = false;

  // --- Freedom left by the earlier levels ---
  /// Orthonormal basis Z (N x r) of the freedom left by the levels solved so far. While `basis_is_selection` is
  /// true Z is the column selection of the unlocked variables (selected_var), which makes the first level cheap.
  /// Each level works in u-coordinates (x = x_start + Z u): A Z (M x r), working-set rows Y_W = rows of Z.
  VarsByVars basis = VarsByVars::Zero();
  int basis_dim = 0;  ///< r, the number of columns of Z in use
  bool basis_is_selection = true;
  std::array<int, N> selected_var{};  ///< selection mode: the variable of each column of Z (r entries)
  std::array<int, N> u_index_of{};    ///< selection mode: u-index (column of Z) of each unlocked variable

  // --- The current level ---
  RowsByVars task_in_basis = RowsByVars::Zero();  ///< A Z (M x r; columns >= r zero)
  RowVec residual = RowVec::Zero();               ///< A x - b (M), in b's units
  /// P = null(Y_W) (r x p), non-selection mode; not formed when p == r (nothing held: P = I)
  VarsByVars face_basis = VarsByVars::Zero();
  std::array<int, N> face_u_index{};             ///< selection mode: u-indices of the free coordinates (p entries)
  int face_dim = 0;                              ///< p, the dimension of the current face
  RowsByVars task_in_face = RowsByVars::Zero();  ///< B = A Z P (M x p)
  /// Normal matrix of the least-squares step, Cholesky factor in place: B'B (p x p) when p <= M, else B B' (M x M).
  /// Also scratch for the full-rank test of A Z at the level end.
  RowsByRows gram = RowsByRows::Zero();
  RowsByRows gram_unlocked = RowsByRows::Zero();  ///< selection mode: (A Z)(A Z)' over all unlocked columns (M x M)
  /// M-vector scratch of the least-squares step (M <= kMaxRows; the row level: row_task_scratch)
  Eigen::Matrix<double, kMaxRows, 1> task_scratch = Eigen::Matrix<double, kMaxRows, 1>::Zero();
  RowVec row_task_scratch = RowVec::Zero();
  Vec face_step = Vec::Zero();  ///< least-squares solution s in face coordinates (p)
  Vec u_step = Vec::Zero();     ///< step in u-coordinates, P s (r); also the u-gradient (A Z)' resid
  Vec step = Vec::Zero();       ///< x-step Z P s (N)

  /// Range-space path (levels whose A Z has full column rank r <= M): H = (AZ)'(AZ) = L L' once per level; per
  /// iteration V = L^-1 Y_W' (r x w) and the w x w Cholesky of V'V give the step and the multipliers together.
  bool range_space = false;
  VarsByVars hessian_factor = VarsByVars::Zero();  ///< L (lower, r x r) of H = (AZ)'(AZ)
  /// V = L^-1 Y_W' by variable: column `var` (r entries) is valid while v_by_var_valid[var] (reset at level start).
  Eigen::Matrix<double, N, kIds> v_by_var = Eigen::Matrix<double, N, kIds>::Zero();
  std::array<bool, kIds> v_by_var_valid{};
  /// Cholesky factor (lower, w x w) of V'V in working-set order (row c <-> working_set[c]). Rows [0,
  /// vtv_factor_rows) are valid: appending to W keeps them, removing position c keeps rows [0, c).
  VarsByVars vtv_factor = VarsByVars::Zero();
  int vtv_factor_rows = 0;
  Vec range_rhs = Vec::Zero();         ///< y = L^-1 (AZ)' resid (r), then y + V mu
  Vec held_multipliers = Vec::Zero();  ///< mu, multipliers of W in working-set order (w)

  HouseholderQr<N, kIds> held_qr;  ///< QR of Y_W' (r x w), also of Y_L' (the rows a level locks)
  /// Leading entries of W whose columns held_qr has factored (all accepted) for the current Z: appending to W keeps
  /// them, removing position c keeps [0, c), a new Z or a reordered W clears them (build_directions goes on from
  /// there instead of factoring Y_W' from scratch every iteration).
  int held_qr_cols = 0;
  HouseholderQr<N, kMaxTaskRows> task_qr;    ///< pivoted QR of B' (p x M) / (A Z)' (r x M)
  HouseholderQr<kMaxRows, N> ls_qr;          ///< QR of the rank-deficient least-squares stage (M x rank)
  HouseholderQr<kMaxTaskRows, N> row_ls_qr;  ///< the same for the inequality-row level (M = kIneq)

  // --- Warm start and outcome of the current solve ---
  Vec prev_x = Vec::Zero();                ///< previous solve's solution (N)
  std::array<std::int8_t, N> prev_side{};  ///< previous solve's working set (bound side), 0 = free
  bool warm_valid = false;
  bool prev_rows_held = false;  ///< the previous answer held (or relaxed) some inequality row

  int iterations = 0;      ///< active-set iterations of this solve, all levels
  bool limit_hit = false;  ///< Settings::max_iterations reached
};

}  // namespace wbl::hqp::detail
