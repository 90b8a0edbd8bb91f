#pragma once
/// @file kmp.hpp
/// Kernelized Movement Primitive (Huang et al. 2019; paper §2.2, eq. 3/4) with bounded, allocation-free via-point
/// insertion fast enough for one 1 kHz tick.
///
/// Model. Reference {s_n, mu_n, Sigma_n}, n = 1..N (GMR output), via-points {s_m, P_m mu_m, P_m Sigma_m P_m^T}
/// (P_m selects the observed rows). With K the extended-kernel Gram matrix of all points and Sigma the
/// block-diagonal covariances:
///   mean       E[xi(s*)] = f0(s*) + k* (K + lambda1 Sigma)^-1 (mu - f0)                         (eq. 3)
///   covariance D[xi(s*)] = (N_tot / lambda2) (k(s*,s*) - k* (K + lambda2 Sigma)^-1 k*^T)        (eq. 4)
/// N_tot = reference count + active via count (robInfLib kmp_pred_mean_var.m), f0 the optional affine prior.
///
/// Kernel. k(a,b) = exp(-||a-b||^2 / (2 l^2)). DerivPairs = 0: extended kernel k(a,b) I_O (M-KMP).
/// DerivPairs = P > 0 (time input only): output layout [p (P), v (P), plain (O-2P)] with v = dp/dt, block
///   [[k I, dk/dtb I, 0], [dk/dta I, d2k/dta dtb I, 0], [0, 0, k I]]   (Huang et al., IJRR 2019, the T-KMP [p, v, b]
/// layout)
/// using the ANALYTIC derivative kernel by default (exact derivative covariance, one exp per kernel evaluation);
/// DerivativeKernel::kFiniteDifference selects the robInfLib forward-difference kernel (fd_dt = 1e-3 s, 3 exps).
///
/// Structure (why an insertion fits in a tick). At init: A = K_ref + lambda Sigma_ref is factorised A = L L^T
/// (own LLT), alpha0 = A^-1 (mu - f0) is solved with the factor, and L^-1 is stored (O(n^3), n = N O; init only).
/// A via set is applied against this ORIGINAL base system by a Schur complement (Huang et al., IJRR 2019), in the
/// square-root form (sums of squares: S stays accurate although it is ~1e-4 of C, eq. 4's cancellation):
///   F_m = L^-1 B_m (B_m = kernel columns of via m; cached per via), S = C + lambda Sigma_via - F^T F
///   (M x M, M <= O*ViaCapacity, LLT), alpha_via = S^-1 (y_via - B^T alpha0), alpha_ref = alpha0 - L^-T (F alpha_via).
/// B_m is sparse: for the [p,v,b] layout each via row couples to 2 rows (p, v) or 1 row (plain) per reference
/// point, and reference points further than kernel_cutoff length scales are skipped; L^-1 is triangular, so F_m
/// costs about N n multiply-adds per observed p/v pair (one pass over half of L^-1). Only the inserted via computes
/// its F columns; the S blocks of old via pairs are cached, the new row costs m_new M n, S is re-factorised
/// (O(M^3)) and alpha_ref costs one triangular mat-vec (n^2/2). Queries are O(N O) over the reference points in
/// the cutoff window (time input: found by binary search), with one exp per point, or, on a uniform time grid
/// (GMR output), two exps per query and the recurrence g_{i+1} = g_i r_i, r_{i+1} = r_i exp(-h^2/l^2);
/// the covariance costs O(n^2) (not per tick).
///
/// Failure semantics. Every call validates first and computes into scratch (spare via slots, the inactive half of
/// the double-buffered weights and Schur factor), then commits; any non-kOk status leaves the model bit-identical.
/// Exception: init() on an object that was initialised leaves it NOT initialised if the assembled system fails its
/// factorisation (impossible in exact arithmetic once every Sigma_n passed its own LLT); all argument/size/config
/// checks of init() happen before anything is touched.
///
/// Memory. Everything is in fixed std::array members (L^-1 alone is (RefCapacity*OutputDim)^2 doubles: 10.6 MB for
/// the T-KMP at capacity 128, twice if lambda2 != lambda1 is used, see below). Objects are far too large for a
/// stack: the APPLICATION owns them in static storage (namespace-scope or a static member; trivially destructible
/// so no __cxa_atexit). No heap, no exceptions; not thread-safe (call from one thread, e.g. the control tick).
/// When lambda2 == lambda1 (the paper's setting) the covariance shares the mean's system; otherwise a second
/// system is maintained and every insertion costs twice as much.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>

#include <Eigen/Core>

#include "wbl/config.hpp"
#include "wbl/index.hpp"
#include "wbl/kmp/reference.hpp"
#include "wbl/kmp/via_point.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::kmp {

enum class DerivativeKernel : std::uint8_t {
  kAnalytic,          ///< exact d/dt kernels (default)
  kFiniteDifference,  ///< robInfLib/Huang forward differences with step fd_dt
};

/// Run-time configuration of a Kmp, validated by init() (Status::kInvalidConfig on any violation).
struct KmpConfig {
  KmpHyperParams hyper{};  ///< length scale, lambda1, lambda2 (all > 0)
  DerivativeKernel derivative_kernel = DerivativeKernel::kAnalytic;
  double fd_dt = 1e-3;  ///< [s] finite-difference step (kFiniteDifference only), 0 < fd_dt < l
  /// [length scales] reference points with |s - s_n| > cutoff * l are skipped (exp(-cutoff^2/2): 9 -> 2.6e-18).
  double kernel_cutoff = 9.0;
  double via_replace_tolerance = 1e-3;  ///< [input units] kUpsert replaces an active via-point this close
  double dont_care_variance = 1e3;      ///< [output units^2] a via row with sigma(r,r) >= this is dropped
  double symmetry_tolerance = 1e-9;     ///< relative asymmetry allowed in a covariance (else kInvalidArgument)
};

template <int InputDim, int OutputDim, int RefCapacity, int ViaCapacity, int DerivPairs = 0>
class Kmp {
  static_assert(InputDim >= 1 && OutputDim >= 1 && RefCapacity >= 1 && ViaCapacity >= 1);
  static_assert(OutputDim <= 32, "ObservedMask has 32 bits");
  static_assert(DerivPairs == 0 || InputDim == 1, "derivative rows need a scalar (time) input");
  static_assert(2 * DerivPairs <= OutputDim, "layout [p (P), v (P), plain] needs 2P <= O");
  static_assert(ViaCapacity + kKmpMaxViaEditsPerUpdate <= 255, "via handles store the slot in 8 bits");

 public:
  static constexpr int kInputDim = InputDim;
  static constexpr int kOutputDim = OutputDim;
  static constexpr int kRefCapacity = RefCapacity;
  static constexpr int kViaCapacity = ViaCapacity;
  static constexpr int kDerivPairs = DerivPairs;
  static constexpr int kSysDim = RefCapacity * OutputDim;                ///< max rows of the base system
  static constexpr int kSlots = ViaCapacity + kKmpMaxViaEditsPerUpdate;  ///< via slots incl. scratch
  static constexpr int kViaRows = ViaCapacity * OutputDim;               ///< max rows of the Schur complement

  using Config = KmpConfig;
  using Input = Eigen::Matrix<double, InputDim, 1>;
  using Output = Eigen::Matrix<double, OutputDim, 1>;
  using OutputCov = Eigen::Matrix<double, OutputDim, OutputDim>;
  using Reference = ReferenceSet<InputDim, OutputDim, RefCapacity>;
  using Prior = AffinePrior<InputDim, OutputDim>;
  using Via = ViaPoint<InputDim, OutputDim>;
  using Edit = ViaEdit<InputDim, OutputDim>;

  Kmp() = default;
  Kmp(const Kmp&) = delete;
  Kmp& operator=(const Kmp&) = delete;

  /// Builds the model (O(n^3) with n = count*O; not for the control tick). Removes all via-points.
  /// kInvalidConfig (bad hyper-parameters/config), kSizeMismatch (count < 1 or > RefCapacity), kInvalidArgument
  /// (NaN/Inf, time inputs not strictly increasing, asymmetric Sigma_n), kNotPositiveDefinite (a Sigma_n or A).
  [[nodiscard]] Status init(const Config& config, const Reference& reference, const Prior& prior = Prior{}) noexcept;
  [[nodiscard]] bool initialized() const noexcept { return initialized_; }

  /// Mean (eq. 3) at s, including active via-points and the prior. Per-tick query: O(N O), no allocation.
  /// Time input outside [t_1, t_N] is clamped to the span (info->clamped, info->outside_span); a vector input
  /// outside the reference bounding box is evaluated as is (info->outside_span). kInvalidArgument on NaN/Inf,
  /// kNotInitialized before init.
  [[nodiscard]] Status predict_mean(const Input& s, Output& mean, QueryInfo* info = nullptr) const noexcept;
  /// Mean (eq. 3) and covariance (eq. 4). O(n^2) per call (one pass over L^-1): not a per-tick query at large N.
  [[nodiscard]] Status predict(const Input& s, Output& mean, OutputCov& cov, QueryInfo* info = nullptr) const noexcept;

  /// Atomic via-point update: applies `count` (<= kKmpMaxViaEditsPerUpdate) edits in order and re-solves once;
  /// ids_out[i] (optional, `count` entries) receives the handle of edit i's new via-point (kNoVia for kRemove).
  /// Statuses (model unchanged on all but kOk): kNotInitialized, kInvalidArgument (NaN/Inf, no observed row,
  /// asymmetric sigma, count out of range), kNotPositiveDefinite (observed sigma, or the Schur complement: also when
  /// via-points contradict each other numerically, e.g. two pinned points at the same input with different values),
  /// kOutOfDomain (time via outside [t_1, t_N]), kCapacityExceeded (more than ViaCapacity active), kNotFound.
  [[nodiscard]] Status apply(const Edit* edits, int count, ViaId* ids_out = nullptr) noexcept;
  /// Insert, or replace the active via-point within via_replace_tolerance of via.s (one-edit apply()).
  [[nodiscard]] Status insert_via(const Via& via, ViaId* id = nullptr) noexcept;
  /// Replace the via-point `id` (at any input) by `via`; the new handle goes to *new_id.
  [[nodiscard]] Status replace_via(ViaId id, const Via& via, ViaId* new_id = nullptr) noexcept;
  [[nodiscard]] Status remove_via(ViaId id) noexcept;
  /// Remove the active via-point within via_replace_tolerance of s (kNotFound if none).
  [[nodiscard]] Status remove_via_at(const Input& s) noexcept;
  /// Remove all via-points: the learned reference is restored exactly (bit-identical predictions).
  void clear_vias() noexcept;

  [[nodiscard]] int reference_count() const noexcept { return count_; }
  [[nodiscard]] int via_count() const noexcept { return n_active_; }
  /// Handle of the i-th active via-point (0 <= i < via_count()), kNoVia otherwise.
  [[nodiscard]] ViaId via_id(int i) const noexcept;
  /// The active via-point `id` as given (raw units), kNotFound if stale.
  [[nodiscard]] Status get_via(ViaId id, Via& out) const noexcept;
  /// Active via-point within via_replace_tolerance of s, or kNoVia.
  [[nodiscard]] ViaId find_via(const Input& s) const noexcept;
  /// Bounding box of the reference inputs (time input: [t_1, t_N]).
  [[nodiscard]] const Input& input_min() const noexcept { return in_min_; }
  [[nodiscard]] const Input& input_max() const noexcept { return in_max_; }
  [[nodiscard]] const Config& config() const noexcept { return config_; }
  [[nodiscard]] bool separate_covariance_system() const noexcept { return separate_cov_; }

 private:
  struct KernelScalars {
    double k;    ///< k(a, b)
    double kb;   ///< dk/db
    double ka;   ///< dk/da
    double kab;  ///< d2k / da db
  };
  /// A via-point (or the query point of predict()) as a column block of the kernel matrix.
  struct SlotData {
    Input s;
    Output mu_raw;                               ///< as given
    OutputCov sigma_raw;                         ///< as given
    ObservedMask observed_raw;                   ///< as given
    Output y;                                    ///< residual target mu - f0(s), full length (unobserved: 0)
    std::array<std::int8_t, OutputDim> obs;      ///< compact index -> output row
    std::array<std::int8_t, OutputDim> compact;  ///< output row -> compact index or -1
    int m;                                       ///< observed rows
    int first;  ///< rows of F = L^-1 B above this are exactly zero (first reference within the cutoff, times O)
    OutputCov sigma_obs;  ///< Sigma[obs, obs] in the top-left m x m
    ViaId id;
  };
  /// One base system (K + lambda Sigma) with its cached via columns and Schur blocks.
  struct System {
    double lambda;
    std::array<double, to_index(kSysDim) * kSysDim> linv;                         ///< L^-1 (lower triangle), ld kSysDim
    std::array<double, to_index(kSlots) * OutputDim * kSysDim> f;                 ///< F = L^-1 B columns per slot
    std::array<double, to_index(kSlots) * kSlots * OutputDim * OutputDim> cross;  ///< F_a^T F_b
    std::array<std::array<double, to_index(kViaRows) * kViaRows>, 2> schur;       ///< LLT of S
  };

  /// apply()'s scratch: the new active list (Schur order) and the scratch slots its edits filled.
  struct PendingUpdate {
    std::array<int, ViaCapacity + kKmpMaxViaEditsPerUpdate> list;
    int n_list;
    std::array<bool, kSlots> taken;  ///< slots referenced by the committed state or filled by an edit
    std::array<int, kKmpMaxViaEditsPerUpdate> edit_slot;  ///< slot filled by edit e (-1: kRemove)
    std::array<int, kKmpMaxViaEditsPerUpdate> new_slot;   ///< filled slots, in edit order
    int n_new;
    /// Filled slots still in the list (not replaced by a later edit of the same call): they need F columns.
    std::array<int, kKmpMaxViaEditsPerUpdate> live_slot;
    std::array<const SlotData*, kKmpMaxViaEditsPerUpdate> live_data;
    int n_live;

    [[nodiscard]] bool listed(int slot) const noexcept {
      return std::find(list.begin(), list.begin() + n_list, slot) != list.begin() + n_list;
    }
    void erase(int pos) noexcept {
      for (int k = pos; k + 1 < n_list; ++k) {
        list[to_index(k)] = list[to_index(k) + 1];
      }
      --n_list;
    }
  };
  using ViaSolution = std::array<double, kViaRows>;  ///< alpha_via, compact rows in Schur order

  [[nodiscard]] KernelScalars scalars(double d) const noexcept;
  [[nodiscard]] double sq_dist(const Input& a, const Input& b) const noexcept;
  [[nodiscard]] OutputCov kext(const Input& a, const Input& b) const noexcept;
  [[nodiscard]] Output prior_at(const Input& s) const noexcept;
  void window(const Input& s, int& lo, int& hi) const noexcept;
  [[nodiscard]] Status validate_via(const Via& via) const noexcept;
  void fill_slot(SlotData& slot, const Via& via) const noexcept;
  [[nodiscard]] int first_row(const Input& s) const noexcept;
  /// out[c] (column c at out + c*kSysDim, c < slot.m) = L^-1 B_slot, for `count` slots in one pass over L^-1.
  void mul_linv_b(const System& sys, const SlotData* const* slots, double* const* outs, int count) const noexcept;
  /// out (a.m x columns) = B_a^T X where X holds `columns` columns with stride kSysDim; out column-major, ld lda.
  void bt_times(const SlotData& a, const double* x, int columns, double* out, int lda) const noexcept;
  [[nodiscard]] double* f_col(System& sys, int slot, int c) noexcept {
    return sys.f.data() + (to_index(slot) * OutputDim + c) * kSysDim;
  }
  [[nodiscard]] const double* f_col(const System& sys, int slot, int c) const noexcept {
    return sys.f.data() + (to_index(slot) * OutputDim + c) * kSysDim;
  }
  [[nodiscard]] double* cross_block(System& sys, int a, int b) noexcept {
    return sys.cross.data() + (to_index(a) * kSlots + b) * OutputDim * OutputDim;
  }
  /// Assembles and factorises S for the slot list into sys.schur[buf]; false if not PD.
  [[nodiscard]] bool factor_schur(System& sys, const int* list, int n, int buf) noexcept;
  [[nodiscard]] int slot_of(ViaId id) const noexcept;

  // init() steps: validation touches nothing; the rest replaces the model.
  [[nodiscard]] static Status validate_config(const Config& config) noexcept;
  [[nodiscard]] static Status validate_reference(const Config& config, const Reference& reference,
                                                 const Prior& prior) noexcept;
  /// Sizes, kernel constants, prior, reference inputs and residual targets y = mu - f0(s).
  void store_reference(const Config& config, const Reference& reference, const Prior& prior) noexcept;
  /// Time input: whether the reference inputs lie on a uniform grid (to 1e-12 of the span), and its step.
  void detect_uniform_grid(const Reference& reference) noexcept;
  /// Assembles A = K + lambda Sigma, factorises it, solves alpha0 (solve_alpha0) and stores L^-1; false if not PD.
  [[nodiscard]] bool build_system(System& sys, double lambda, const Reference& reference, bool solve_alpha0) noexcept;
  /// Weights of the reference alone (no via-point) into alpha_[buf].
  void load_reference_weights(int buf) noexcept;

  // apply() steps, in order; all but commit_update() write only scratch (spare slots, the inactive buffers).
  [[nodiscard]] Status validate_edits(const Edit* edits, int count) const noexcept;
  /// Removes / replaces / upserts into a copy of the active list; new via-points go into free scratch slots.
  [[nodiscard]] Status build_active_list(const Edit* edits, int count, PendingUpdate& up) noexcept;
  /// Position in up.list of the committed via-point `id`, -1 if stale or already removed by this call.
  [[nodiscard]] int find_listed(const PendingUpdate& up, ViaId id) const noexcept;
  /// Position in up.list of the via-point nearest s within via_replace_tolerance, -1 if none.
  [[nodiscard]] int find_listed_near(const PendingUpdate& up, const Input& s) const noexcept;
  void collect_live_slots(PendingUpdate& up) const noexcept;
  /// F columns of the live new slots and their cross blocks with every listed slot (and B^T alpha0 on system 0).
  void compute_new_blocks(System& sys, bool base_system, const PendingUpdate& up) noexcept;
  /// alpha_via = S^-1 (y_via - B^T alpha0) with the factor in sys_[0].schur[buf].
  void solve_via_weights(const PendingUpdate& up, int buf, ViaSolution& x) const noexcept;
  /// alpha_[buf] = [alpha0 - L^-T (F alpha_via) | alpha_via expanded to O rows per slot].
  void store_weights(const PendingUpdate& up, const ViaSolution& x, int buf) noexcept;
  /// Hands out the new ids, installs the list and switches to buffer buf.
  void commit_update(const PendingUpdate& up, int count, ViaId* ids_out, int buf) noexcept;

  [[nodiscard]] Output mean_unclamped(const Input& s) const noexcept;
  [[nodiscard]] const System& cov_system() const noexcept { return separate_cov_ ? sys_[1] : sys_[0]; }

  Config config_{};
  bool initialized_ = false;
  bool separate_cov_ = false;
  int count_ = 0;
  int n_ = 0;  ///< count_ * OutputDim
  double inv_l2_ = 1.0;
  double inv_2l2_ = 0.5;
  double cutoff_ = 9.0;   ///< [input units]
  bool uniform_ = false;  ///< time inputs on a uniform grid: queries use the exp recurrence
  double grid_h_ = 0.0;   ///< [s] grid step when uniform_
  Input in_min_ = Input::Zero();
  Input in_max_ = Input::Zero();
  Prior prior_{};
  std::array<Input, RefCapacity> s_{};
  std::array<double, RefCapacity> t_{};  ///< time inputs (InputDim == 1), for the binary-search window
  std::array<double, kSysDim> alpha0_{};
  std::array<double, kSysDim> y_{};                    ///< residual reference targets
  std::array<double, kSlots * OutputDim> b_alpha0_{};  ///< B_slot^T alpha0 (compact), system 0
  /// Weights, double-buffered: [alpha_ref (kSysDim) | alpha_via per slot, expanded to O rows (kSlots*O)].
  std::array<std::array<double, kSysDim + kSlots * OutputDim>, 2> alpha_{};
  int cur_ = 0;  ///< committed half of alpha_ and System::schur
  std::array<SlotData, kSlots> slots_{};
  std::array<int, ViaCapacity> active_{};  ///< committed active slots, in Schur order
  int n_active_ = 0;
  std::uint32_t next_serial_ = 1;
  std::array<System, 2> sys_;  ///< [0]: lambda1 (mean, and covariance if lambda2 == lambda1); [1]: lambda2
  mutable std::array<double, to_index(OutputDim) * kSysDim> h_;  ///< predict() scratch
  std::array<double, kSysDim> u_;                                ///< apply() scratch: F alpha_via
};

}  // namespace wbl::kmp

#include "wbl/kmp/detail/kmp_impl.hpp"

namespace wbl::kmp {

inline constexpr int kTkmpDerivPairs = tkmp_index::kBase - tkmp_index::kVel;  ///< EE p/v pairs (3)

/// T-KMP: time [s] -> [EE position (3) m, EE velocity (3) m/s, base x m, y m, yaw rad], frame W.
using Tkmp = Kmp<kTkmpInputDim, kTkmpOutputDim, kTkmpReferenceCapacity, kTkmpViaCapacity, kTkmpDerivPairs>;
/// M-KMP: EE position [m, W] -> base pose [x m, y m, yaw rad, W]; use an AffinePrior for targets outside the demos.
using Mkmp = Kmp<kMkmpInputDim, kMkmpOutputDim, kMkmpReferenceCapacity, kMkmpViaCapacity, 0>;
using TkmpReference = Tkmp::Reference;
using MkmpReference = Mkmp::Reference;

extern template class Kmp<kTkmpInputDim, kTkmpOutputDim, kTkmpReferenceCapacity, kTkmpViaCapacity, kTkmpDerivPairs>;
extern template class Kmp<kMkmpInputDim, kMkmpOutputDim, kMkmpReferenceCapacity, kMkmpViaCapacity, 0>;

}  // namespace wbl::kmp
