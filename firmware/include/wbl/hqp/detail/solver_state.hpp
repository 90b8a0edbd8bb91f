#pragma once
/// @file solver_state.hpp
/// The solver's owned, fixed-size workspace (internal; see hqp.hpp for the public API).
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>

#include "wbl/hqp/detail/householder.hpp"

namespace wbl::hqp::detail {

template <int N, int... Rows>
struct SolverState {
  // Every buffer starts zeroed: the padded fixed-size products in householder.hpp read (and multiply by zero) the
  // entries beyond the part in use, so those must never be uninitialised memory.
  /// Largest row count of any level, including the N-row tie-break level.
  static constexpr int kN = N;
  static constexpr int kMaxRows = std::max({N, Rows...});
  using Vec = Eigen::Matrix<double, N, 1>;

  Vec x = Vec::Zero();  ///< current iterate (always inside the box)
  Vec lo = Vec::Zero();
  Vec hi = Vec::Zero();
  std::array<std::int8_t, N> side{};       ///< -1 at lower, +1 at upper, 0 free (value, not working-set membership)
  std::array<bool, N> in_w{};              ///< in the working set of the current level
  std::array<bool, N> locked{};            ///< no longer a degree of freedom (fixed box or locked by a level)
  std::array<bool, N> fixed{};             ///< lo == hi (given or repaired)
  std::array<std::int8_t, N> locked_at{};  ///< level that locked the bound, -1 if none
  std::array<double, N> lambda{};          ///< last multiplier (sign-corrected, >= 0 means "keep")
  std::array<int, N> w_list{};             ///< working set, in insertion order
  int w_count = 0;

  /// Orthonormal basis Z (N x r) of the freedom left by the levels solved so far. While `z_selection` is true Z is
  /// the column selection of the unlocked variables (z_sel), which makes the first level cheap. Each level works in
  /// u-coordinates (x = x_start + Z u): At = A Z (M x r), working-set rows Y_W = rows of Z.
  Eigen::Matrix<double, N, N> z = Eigen::Matrix<double, N, N>::Zero();
  int r = 0;
  bool z_selection = true;
  std::array<int, N> z_sel{};
  std::array<int, N> u_of{};  ///< selection mode: u-index of each unlocked variable

  Eigen::Matrix<double, kMaxRows, N> at = Eigen::Matrix<double, kMaxRows, N>::Zero();  ///< A Z (M x r)
  Eigen::Matrix<double, kMaxRows, 1> resid = Eigen::Matrix<double, kMaxRows, 1>::Zero();  ///< A x - b
  /// P = null(Y_W) (r x p), non-selection mode; not formed when p == r (nothing held: P = I)
  Eigen::Matrix<double, N, N> pm = Eigen::Matrix<double, N, N>::Zero();
  std::array<int, N> p_idx{};             ///< selection mode: u-indices of the free coordinates
  int p = 0;
  Eigen::Matrix<double, kMaxRows, N> bm = Eigen::Matrix<double, kMaxRows, N>::Zero();  ///< B = At P (M x p)
  Eigen::Matrix<double, kMaxRows, kMaxRows> gm = Eigen::Matrix<double, kMaxRows, kMaxRows>::Zero();  ///< normal matrix (Cholesky in place)
  Eigen::Matrix<double, kMaxRows, kMaxRows> g0 = Eigen::Matrix<double, kMaxRows, kMaxRows>::Zero();  ///< selection mode: At At' over all unlocked columns
  Eigen::Matrix<double, kMaxRows, 1> tmp_m = Eigen::Matrix<double, kMaxRows, 1>::Zero();
  Eigen::Matrix<double, N, 1> sv = Eigen::Matrix<double, N, 1>::Zero();  ///< LS solution s (p)
  Eigen::Matrix<double, N, 1> du = Eigen::Matrix<double, N, 1>::Zero();  ///< u-step (r) / scratch
  Vec step = Vec::Zero();          ///< x-step (N)

  /// Range-space path (levels whose At has full column rank r <= M): H = At'At = L L' once per level; per iteration
  /// V = L^-1 Y_W' (r x w) and the w x w Cholesky of V'V give the step and the multipliers together.
  bool range_space = false;
  Eigen::Matrix<double, N, N> hl = Eigen::Matrix<double, N, N>::Zero();  ///< L (lower) of H = At'At
  /// V = L^-1 Y_W' by variable: column `var` (r entries) is valid while v_valid[var] (reset at each level start).
  Eigen::Matrix<double, N, N> vm = Eigen::Matrix<double, N, N>::Zero();
  std::array<bool, N> v_valid{};
  /// Cholesky factor of V'V in working-set order (row c <-> w_list[c]). Rows [0, vv_rows) are valid: appending to W
  /// keeps them, removing position c keeps rows [0, c).
  Eigen::Matrix<double, N, N> vv = Eigen::Matrix<double, N, N>::Zero();
  int vv_rows = 0;
  Eigen::Matrix<double, N, 1> yv = Eigen::Matrix<double, N, 1>::Zero();  ///< y = L^-1 At' resid (r)
  Eigen::Matrix<double, N, 1> mu = Eigen::Matrix<double, N, 1>::Zero();  ///< multipliers of W (w)

  HouseholderQr<N, N> wqr;                ///< QR of Y_W' (r x w), also Y_L'
  HouseholderQr<N, kMaxRows> bqr;         ///< pivoted QR of B' (p x M) / At' (r x M)
  HouseholderQr<kMaxRows, N> lsqr;        ///< QR of the rank-deficient least-squares stage (M x rank)

  Vec prev_x = Vec::Zero();
  std::array<std::int8_t, N> prev_side{};  ///< previous solve's working set (bound side), 0 = free
  bool warm_valid = false;

  int iterations = 0;
  bool limit_hit = false;
  bool unreachable = false;
};

}  // namespace wbl::hqp::detail
