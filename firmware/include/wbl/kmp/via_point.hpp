#pragma once
/// @file via_point.hpp
/// Via-points ("new desired points", paper §2.2.2, Algorithm 1 steps 3-5) and the edits that insert, replace or
/// remove them in a wbl::kmp::Kmp.
#include <cstdint>

#include <Eigen/Core>

namespace wbl::kmp {

/// Observation mask: bit r set = output row r of the via-point is constrained. Rows not set are "don't care" and
/// are dropped from the system (a partial observation, Huang et al., IJRR 2019) instead of being given a huge variance.
using ObservedMask = std::uint32_t;
inline constexpr ObservedMask kAllObserved = 0xFFFFFFFFu;

/// Stable handle of an active via-point. 0 (kNoVia) is never a valid handle. A replaced via-point gets a new
/// handle; a handle of a removed or replaced via-point is stale (Status::kNotFound).
using ViaId = std::uint32_t;
inline constexpr ViaId kNoVia = 0;

/// One desired point (s, mu, Sigma) in raw output units (the Kmp subtracts its prior itself).
/// A row r is "don't care" if its bit in `observed` is clear OR sigma(r, r) >= KmpConfig::dont_care_variance
/// (so the paper's 1e6 / 1e4 convention also works). All entries, including don't-care ones, must be finite.
/// The observed block Sigma[obs, obs] must be symmetric positive definite.
template <int InputDim, int OutputDim>
struct ViaPoint {
  static_assert(OutputDim <= 32, "ObservedMask has 32 bits");
  Eigen::Matrix<double, InputDim, 1> s = Eigen::Matrix<double, InputDim, 1>::Zero();     ///< input (T-KMP: t [s])
  Eigen::Matrix<double, OutputDim, 1> mu = Eigen::Matrix<double, OutputDim, 1>::Zero();  ///< desired output
  /// Output covariance [output units^2]. NOTE: relative to the GMR Sigma of the reference (Huang et al., IJRR 2019
  /// units
  /// pitfall): with SI units (Sigma_ref ~ 1e-4 m^2) use <= 1e-9 to pass within 1 mm, not the paper's 1e-6.
  Eigen::Matrix<double, OutputDim, OutputDim> sigma = Eigen::Matrix<double, OutputDim, OutputDim>::Identity() * 1e-9;
  ObservedMask observed = kAllObserved;  ///< rows to constrain (see above)
};

enum class ViaEditKind : std::uint8_t {
  kUpsert,   ///< insert `via`; an active via-point within KmpConfig::via_replace_tolerance of via.s is replaced
  kReplace,  ///< replace the via-point `target` (any input) by `via`; kNotFound if target is not active
  kRemove,   ///< remove the via-point `target`; kNotFound if target is not active
};

/// One step of an atomic via-point update (Kmp::apply): all edits of one call are committed together or not at all.
template <int InputDim, int OutputDim>
struct ViaEdit {
  ViaEditKind kind = ViaEditKind::kUpsert;
  ViaId target = kNoVia;                ///< for kReplace / kRemove
  ViaPoint<InputDim, OutputDim> via{};  ///< for kUpsert / kReplace
};

/// Flags of one query.
struct QueryInfo {
  bool clamped = false;       ///< time input outside [t_1, t_N]: evaluated at the nearest end of the span
  bool outside_span = false;  ///< input outside the learned span (time) / bounding box of the reference inputs
};

}  // namespace wbl::kmp
