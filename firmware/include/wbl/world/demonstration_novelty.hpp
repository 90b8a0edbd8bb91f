#pragma once
/// @file demonstration_novelty.hpp
/// How far an EE target lies outside the demonstrations the M-KMP learned (paper §2.2.2), for status messages such
/// as "target is 0.93 outside the demonstrations": eq. 4's predicted covariance of the base position,
///     D(s*) = (N / lambda2) (k(s*, s*) I - k* (K + lambda2 Sigma)^-1 k*^T),
/// normalised by its far-field value. Far from every reference input k* -> 0 and D -> (N / lambda2) I (the kernel
/// is 1 on the diagonal), so
///     novelty = trace(D_xy) / (2 N / lambda2)   in [0, 1]:
/// 0 on a demonstration point with vanishing covariance, 1 where the demonstrations carry no information (the
/// KMP's uncertainty grows away from the data: Huang et al., IJRR 2019, §3.2). N counts the reference points and
/// the active via-points, as eq. 4's scale does.
///
/// Cost: one Mkmp::predict(), O(n^2) with n = 3 x reference count (about 0.15 M multiply-adds at 128 points): once
/// per target change, not per tick. No allocation.
#include "wbl/kmp/kmp.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::world {

/// @param target EE position [m], W (the M-KMP input)
/// @param novelty written on kOk: the normalised base-position variance, in [0, 1] up to rounding
/// @return kOk, kNotInitialized (model not initialised), kInvalidArgument (non-finite target); novelty untouched
///         on errors
[[nodiscard]] Status demonstration_novelty(const kmp::Mkmp& mkmp, const MkmpInput& target, double& novelty) noexcept;

}  // namespace wbl::world
