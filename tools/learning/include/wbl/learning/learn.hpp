#pragma once
/// @file learn.hpp
/// Offline learning: demonstrations -> ModelImage (T-KMP reference, M-KMP reference + affine prior, task metadata).
///
/// T-KMP reference (paper §2.2.1). Every sample of every demo, mapped to the robot (mapping.hpp), is a point
/// x = [t, EE p (3), EE v (3), base x, y, yaw] in R^10. A K-state GMM is fitted by EM (gmm.hpp); GMR conditions on t
/// at N equally spaced times over [0, T_min] (T_min = the shortest demo, so every demo covers every reference time)
/// and gives {s_n, mu_n, Sigma_n}, Sigma_n the full 9x9 law-of-total-covariance output covariance.
///
/// EM variance floor r (the MAP regulariser, gmm.hpp), SI units, about the resolution of the data:
///   t        1e-4 s^2       (10 ms)^2: one sample period at 100 Hz
///   EE p     1e-6 m^2       (1 mm)^2: mocap marker accuracy
///   EE v     1e-4 (m/s)^2   (1 cm/s)^2: 1 mm position noise differentiated over ~0.1 s
///   base x,y 1e-6 m^2       (1 mm)^2
///   base yaw 1e-5 rad^2     (3 mrad)^2 ~ 0.2 deg: pelvis heading from a marker cluster ~0.3 m wide at 1 mm
/// so no component can collapse below what the sensors resolve, while the demonstrated variability (cm, cm/s,
/// 0.01-0.1 rad) dominates the learned covariances.
///
/// M-KMP reference (paper §2.2.2: EE position -> base pose). The same GMM marginalised to [EE p, base] (a GMM over
/// [EE, base], time integrated out) is conditioned on EE positions taken along the GMR mean EE path at equal
/// arc-length spacing (at most mkmp_max_points, so the inputs are spread in space, not piled up where the EE
/// rests); mu_n, Sigma_n are the GMR mean and law-of-total-covariance of the base there.
///
/// M-KMP prior. An RBF-kernel KMP decays to its prior mean far from the data (zero:
/// the world origin). The prior here is the demonstrated relative pose between target and base during the
/// manipulation (samples in [t_pick - w, t_place + w] of every demo):
///   f0(EE) = [EE_x, EE_y, 0] + c,   c = mean over those samples of (base - [EE_x, EE_y, 0])
/// i.e. gain = [[1,0,0],[0,1,0],[0,0,0]]: far from the demos the base translates rigidly with the target and keeps
/// the demonstrated approach heading, so the target stays where the arm reached in the demos (within reach) and
/// the base stays on the approach side of it. A least-squares gain is deliberately not used: the demos barely vary
/// in depth, and a fitted slope (base y moving 0.25x the EE y during the transport) extrapolates the target out of
/// reach 1 m away.
#include <memory>
#include <vector>

#include "wbl/demos/demo.hpp"
#include "wbl/demos/scene.hpp"
#include "wbl/learning/gmm.hpp"
#include "wbl/learning/mapping.hpp"
#include "wbl/model/model.hpp"

namespace wbl::learning {

inline constexpr int kJointDim = 1 + kTkmpOutputDim;  ///< GMM space [t, xi] = 10

struct LearnOptions {
  demos::Scene scene{};            ///< A, B (event detection + metadata), arm_mount_x (pelvis -> base)
  int tkmp_points = 100;           ///< N (<= kTkmpReferenceCapacity)
  int gmm_components = 24;         ///< K (~1.1 s of the 26 s task per state)
  EmOptions<kJointDim> em = default_em();
  double gmr_jitter = 1e-10;       ///< [output units^2] added to every GMR Sigma (numerical only; far below r)
  kmp::KmpHyperParams tkmp_hyper{0.5, 1.0, 1.0};   ///< l = 0.5 s (~2 reference spacings), paper lambda = 1
  int mkmp_max_points = 50;        ///< <= kMkmpReferenceCapacity (spacing ~ the length scale: well conditioned)
  kmp::KmpHyperParams mkmp_hyper{0.10, 1.0, 1.0};  ///< l = 0.10 m (~ the input spacing)
  double prior_window = 0.25;      ///< [s] w: manipulation window margin for the prior

  static EmOptions<kJointDim> default_em() {
    EmOptions<kJointDim> e;
    e.variance_floor << 1e-4, 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4, 1e-6, 1e-6, 1e-5;
    return e;
  }
};

struct LearnReport {
  EmReport em;
  std::vector<DemoEvents> events;  ///< per demo
  double span_end = 0.0;           ///< [s] T_min
  double mkmp_spacing = 0.0;       ///< [m] arc-length spacing of the M-KMP inputs
  double ee_path_length = 0.0;     ///< [m] of the GMR mean EE path
  int prior_samples = 0;
};

/// Learns the model. Throws std::invalid_argument / std::runtime_error (host tool) on unusable input, e.g. fewer
/// than 1 demo, counts above the build capacities, a demo shorter than the pick/place events.
void learn_model(const std::vector<demos::Demo>& demos, const LearnOptions& options, model::ModelImage& out,
                 LearnReport* report = nullptr);

/// The joint GMM data set [t, EE p, EE v, base] of mapped demos (exposed for tests).
[[nodiscard]] std::vector<Eigen::Matrix<double, kJointDim, 1>> joint_data(const std::vector<RobotDemo>& demos);

}  // namespace wbl::learning
