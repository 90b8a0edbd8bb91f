#pragma once
/// @file reference.hpp
/// The learned reference trajectory {s_n, mu_n, Sigma_n} (paper §2.2.1) that GMR produces offline and a KMP is
/// built from, as a fixed-capacity container. Shared contract between tools/ (learning, model files) and the
/// firmware KMP.
#include <array>

#include <Eigen/Core>

namespace wbl::kmp {

/// One reference point: input s, output mean mu and full output covariance Sigma (law of total covariance).
template <int InputDim, int OutputDim>
struct ReferencePoint {
  Eigen::Matrix<double, InputDim, 1> s;
  Eigen::Matrix<double, OutputDim, 1> mu;
  Eigen::Matrix<double, OutputDim, OutputDim> sigma;
};

/// Up to Capacity reference points; `count` are valid, in increasing input order for time-input models.
template <int InputDim, int OutputDim, int Capacity>
struct ReferenceSet {
  static constexpr int kInputDim = InputDim;
  static constexpr int kOutputDim = OutputDim;
  static constexpr int kCapacity = Capacity;
  std::array<ReferencePoint<InputDim, OutputDim>, Capacity> points;
  int count = 0;
};

/// KMP hyper-parameters (paper §2.2.1, §3.2.1). Learned/chosen offline, shipped with the model, validated by
/// Kmp::init (length_scale > 0, lambda1 > 0, lambda2 > 0, all finite; else Status::kInvalidConfig).
struct KmpHyperParams {
  double length_scale = 1.0;  ///< l [input units: s for T-KMP, m for M-KMP]; k(a,b) = exp(-||a-b||^2 / (2 l^2))
  double lambda1 = 1.0;       ///< mean regulariser, eq. 3: (K + lambda1 Sigma)^-1 mu
  double lambda2 = 1.0;       ///< covariance regulariser, eq. 4: (N/lambda2)(k** - k* (K + lambda2 Sigma)^-1 k*^T)
};

/// Affine prior mean f0(s) = offset + gain * s for a residual KMP (wbl/learning/learn.hpp). The KMP learns mu_n -
/// f0(s_n) and
/// predicts f0(s*) + KMP(s*), so far from the reference inputs the prediction reverts to f0 instead of the world
/// origin. Used for the M-KMP (EE position [m, W] -> base pose [x m, y m, yaw rad, W]); the learning tools fit it.
/// The ReferenceSet and via-points stay in raw output units: the Kmp subtracts f0 itself.
/// A zero prior (the default) is plain KMP. For a time-input model with derivative rows the prior is applied
/// row-wise as given, so it must be consistent (velocity offsets = position gains) or zero.
template <int InputDim, int OutputDim>
struct AffinePrior {
  Eigen::Matrix<double, OutputDim, 1> offset = Eigen::Matrix<double, OutputDim, 1>::Zero();              ///< f0(0)
  Eigen::Matrix<double, OutputDim, InputDim> gain = Eigen::Matrix<double, OutputDim, InputDim>::Zero();  ///< df0/ds
};

}  // namespace wbl::kmp
