#pragma once
/// @file solver_state.hpp
/// The solver's owned, fixed-size workspace (internal; see hqp.hpp for the public API).
///
/// Notation (solver_impl.hpp): x (N) the variables; the current level is ||A x - b||^2 with A (M x N). The freedom
/// left by the earlier levels is x = x_start + Z u with Z the basis (N x r). W is the working set (bounds held), Y_W
/// the rows of Z of the held variables, P = null(Y_W) (r x p) the face's free directions. Units are the caller's:
/// the project's x are joint velocities [rad/s | m/s], and every matrix here is dimensionless or in A's units.
#include <algorithm>
#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "wbl/hqp/detail/householder.hpp"

namespace wbl::hqp::detail {

template <int N, int... Rows>
struct SolverState {
  // Every buffer starts zeroed: the padded fixed-size products in householder.hpp read (and multiply by zero) the
  // entries beyond the part in use, so those must never be uninitialised memory.
  static constexpr int kN = N;
  /// Largest row count of any level, including the N-row tie-break level.
  static constexpr int kMaxRows = std::max({N, Rows...});
  using Vec = Eigen::Matrix<double, N, 1>;
  using RowsByVars = Eigen::Matrix<double, kMaxRows, N>;
  using RowsByRows = Eigen::Matrix<double, kMaxRows, kMaxRows>;
  using VarsByVars = Eigen::Matrix<double, N, N>;
  using RowVec = Eigen::Matrix<double, kMaxRows, 1>;

  // --- Box and bound bookkeeping (per variable) ---
  Vec x = Vec::Zero();                      ///< current iterate (N, always inside the box)
  Vec lo = Vec::Zero();                     ///< lower bounds (N, after box repair)
  Vec hi = Vec::Zero();                     ///< upper bounds (N, after box repair)
  std::array<std::int8_t, N> bound_side{};  ///< -1 at lower, +1 at upper, 0 free (value, not working-set membership)
  std::array<bool, N> in_working_set{};     ///< held at its bound in the current level's working set W
  std::array<bool, N> locked{};             ///< no longer a degree of freedom (fixed box or locked by a level)
  std::array<bool, N> fixed{};              ///< lo == hi (given or repaired)
  std::array<std::int8_t, N> locked_at{};   ///< level that locked the bound, -1 if none
  std::array<double, N> multiplier{};       ///< last multiplier of the bound (sign-corrected, >= 0 means "keep")
  std::array<int, N> working_set{};         ///< W: the held variables, in insertion order
  int working_size = 0;                     ///< |W|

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
  RowVec task_scratch = RowVec::Zero();           ///< M-vector scratch of the least-squares step
  Vec face_step = Vec::Zero();                    ///< least-squares solution s in face coordinates (p)
  Vec u_step = Vec::Zero();                       ///< step in u-coordinates, P s (r); also the u-gradient (A Z)' resid
  Vec step = Vec::Zero();                         ///< x-step Z P s (N)

  /// Range-space path (levels whose A Z has full column rank r <= M): H = (AZ)'(AZ) = L L' once per level; per
  /// iteration V = L^-1 Y_W' (r x w) and the w x w Cholesky of V'V give the step and the multipliers together.
  bool range_space = false;
  VarsByVars hessian_factor = VarsByVars::Zero();  ///< L (lower, r x r) of H = (AZ)'(AZ)
  /// V = L^-1 Y_W' by variable: column `var` (r entries) is valid while v_by_var_valid[var] (reset at level start).
  VarsByVars v_by_var = VarsByVars::Zero();
  std::array<bool, N> v_by_var_valid{};
  /// Cholesky factor (lower, w x w) of V'V in working-set order (row c <-> working_set[c]). Rows [0,
  /// vtv_factor_rows) are valid: appending to W keeps them, removing position c keeps rows [0, c).
  VarsByVars vtv_factor = VarsByVars::Zero();
  int vtv_factor_rows = 0;
  Vec range_rhs = Vec::Zero();         ///< y = L^-1 (AZ)' resid (r), then y + V mu
  Vec held_multipliers = Vec::Zero();  ///< mu, multipliers of W in working-set order (w)

  HouseholderQr<N, N> held_qr;         ///< QR of Y_W' (r x w), also of Y_L' (the rows a level locks)
  HouseholderQr<N, kMaxRows> task_qr;  ///< pivoted QR of B' (p x M) / (A Z)' (r x M)
  HouseholderQr<kMaxRows, N> ls_qr;    ///< QR of the rank-deficient least-squares stage (M x rank)

  // --- Warm start and outcome of the current solve ---
  Vec prev_x = Vec::Zero();                ///< previous solve's solution (N)
  std::array<std::int8_t, N> prev_side{};  ///< previous solve's working set (bound side), 0 = free
  bool warm_valid = false;

  int iterations = 0;      ///< active-set iterations of this solve, all levels
  bool limit_hit = false;  ///< Settings::max_iterations reached
};

}  // namespace wbl::hqp::detail
