#pragma once
/// @file plausibility.hpp
/// The physically plausible ranges of a learned model, defined once. parse_model() refuses a file whose values lie
/// outside them (ModelProblem kImplausibleValue / kBadHyperParameter / kIllConditioned / kInputsTooClose, with the
/// field, record index, bound and value), so a finite but absurd number (a mean of 1e300, an EE at 1e6 m, a
/// contact velocity of 1e6 m/s, Sigma = 1e300 I, a kernel length of 1e-12 s) never reaches the KMP and the robot.
/// The demonstration reader (tools/demos) checks its inputs against the same workspace, and wbl_learn checks the
/// model it writes with parse_model itself. Units SI, frame W (z up, origin where the demonstration starts).
///
/// The bounds are loose on purpose: they separate "a model of this robot doing a task in a room" from unit, sign,
/// scale and corruption errors, not good models from mediocre ones (the shipped model is one to four orders of
/// magnitude inside every bound: EE speed 0.45 m/s, base speed 0.32 m/s, variances 1e-5..0.07, condition bound 4e4).
#include <cstdint>

#include "wbl/config.hpp"
#include "wbl/kinematics/mobile_base.hpp"
#include "wbl/kinematics/panda.hpp"

namespace wbl::model::plausible {

// ---- Where: the workspace ------------------------------------------------------------------------------------
/// [m] |x|, |y| of every position in W (EE, base, pick/place points, prior offset, M-KMP inputs). A lab or a
/// warehouse floor around the start of the demonstration (the demonstrations span ~5 m); 1e6 m is a unit or sign
/// error, not a place the base can drive to.
inline constexpr double kWorkspaceHalfExtent = 100.0;
/// [m] EE (wrist) height range in W: below the floor by at most a step or a pit (-0.5 m), above it by at most what
/// a standing person reaches (3 m; the Panda on the MOCA base reaches ~1.9 m).
inline constexpr double kEeMinZ = -0.5;
inline constexpr double kEeMaxZ = 3.0;
/// [rad] |base yaw| (unwrapped, continuous): five turns. A demonstrated task turns by a fraction of a turn; an
/// angle written in degrees or a wrapping error gives far more.
inline constexpr double kMaxYaw = 10.0 * kinematics::panda::kPi;

// ---- How fast ----------------------------------------------------------------------------------------------------
/// [m/s] EE speed: the Panda's Cartesian translation limit. Applied to the T-KMP mean EE velocity, to the path
/// speed between consecutive T-KMP means and to the demonstrated contact velocity: a reference faster than this
/// cannot be tracked and only saturates the controller.
inline constexpr double kMaxEeSpeed = kinematics::panda::kCartesianSpeedMax;
/// [m/s] base speed |(vx, vy)| between consecutive T-KMP means (the MOCA base's limit, mobile_base::kVelMax).
inline constexpr double kMaxBaseSpeed = kinematics::mobile_base::kVelMax[0];
/// [rad/s] base yaw rate between consecutive T-KMP means (mobile_base::kVelMax).
inline constexpr double kMaxBaseYawRate = kinematics::mobile_base::kVelMax[2];

// ---- How long ----------------------------------------------------------------------------------------------------
/// [s] T-KMP times lie in [0, kMaxTimeSpan]; the task duration is at most this. A demonstrated pick-and-place takes
/// tens of seconds; ten minutes leaves a wide margin, while timestamps in ms or us (x1e3, x1e6) exceed it.
inline constexpr double kMaxTimeSpan = 600.0;

// ---- Kernels and regularisers (KMP, Huang et al. IJRR 2019, eq. 3-4) --------------------------------------------
/// Lower bound of the kernel length l relative to the typical input spacing (T-KMP: span / (N - 1); M-KMP: the
/// median nearest-neighbour distance of the inputs). At l = spacing / 4 the kernel between neighbours is
/// exp(-8) = 3e-4: the mean falls back to the prior between reference points, which is no trajectory at all.
inline constexpr double kMinLengthToSpacing = 0.25;
/// Upper bound of l relative to the input extent (T-KMP: the time span; M-KMP: the largest input distance). At
/// l = 10 spans the kernel varies by < 0.5 % over the data: every row of K is the same up to round-off and the mean
/// is one constant, not the demonstrated motion.
inline constexpr double kMaxLengthToExtent = 10.0;
/// [s] / [m] absolute floor of l (used when a single reference point gives no spacing): one control period for the
/// T-KMP, 1 mm for the M-KMP (below the EE positioning accuracy a kernel resolves nothing).
inline constexpr double kMinTkmpLength = kControlPeriodS;
inline constexpr double kMinMkmpLength = 1e-3;
/// Inputs closer than l * kMinSeparationToLength are duplicates: their kernel rows agree to 5e-7, so K is singular
/// up to lambda * Sigma and the two points only add conditioning trouble (50 identical M-KMP inputs are one input).
inline constexpr double kMinSeparationToLength = 1e-3;
/// lambda1, lambda2 in [kMinLambda, kMaxLambda]. The paper (and Huang's code) use 1 with Sigma in data units;
/// six decades either way, lambda * Sigma is either below the round-off of K (the regulariser does nothing and K is
/// inverted bare) or dominates K (the mean collapses to the prior and the covariance to the prior variance).
inline constexpr double kMinLambda = 1e-6;
inline constexpr double kMaxLambda = 1e6;

// ---- Covariances -------------------------------------------------------------------------------------------------
/// Every diagonal entry of every Sigma (m^2, (m/s)^2, rad^2) lies in [kMinVariance, kMaxVariance]: from (1 um)^2
/// (beyond any sensor; the learner's floor is 1e-6 m^2) to (10 m)^2 (uncertain across the whole room). 1e300 I is
/// not a covariance of anything physical.
inline constexpr double kMinVariance = 1e-12;
inline constexpr double kMaxVariance = 1e2;
/// Upper bound of cond_2(Sigma), checked as trace(Sigma) * trace(Sigma^-1) >= cond_2(Sigma) (within a factor of
/// O^2 of it). 1e10 keeps six significant digits in the KMP solves in double precision; the shipped model's largest
/// bound is 4e4.
inline constexpr double kMaxConditionBound = 1e10;

// ---- M-KMP prior and task metadata ---------------------------------------------------------------------------------
/// |entry| of the prior gain d f0 / d EE (m/m and rad/m). The learner's gain is 0 or 1 (the base moves with the
/// target); 10 would move the base 10 m per metre of target, which no demonstration shows.
inline constexpr double kMaxPriorGain = 10.0;
/// [m] |arm_mount_x|: the arm sits on the base (MOCA: 0.3875 m).
inline constexpr double kMaxArmMountX = 1.0;
/// GMM states used for the T-KMP reference, in [1, kMaxGmmComponents]: the reference samples the GMR at most
/// kTkmpReferenceCapacity times, so more states than that are not resolved by it.
inline constexpr std::uint32_t kMinGmmComponents = 1;
inline constexpr std::uint32_t kMaxGmmComponents = kTkmpReferenceCapacity;

// ---- Helpers (the same test everywhere) --------------------------------------------------------------------------
[[nodiscard]] constexpr bool in_range(double v, double lo, double hi) noexcept { return v >= lo && v <= hi; }
/// x, y of a position in W (false for NaN).
[[nodiscard]] constexpr bool in_workspace_xy(double x, double y) noexcept {
  return in_range(x, -kWorkspaceHalfExtent, kWorkspaceHalfExtent) &&
         in_range(y, -kWorkspaceHalfExtent, kWorkspaceHalfExtent);
}
/// An EE (wrist) position in W.
[[nodiscard]] constexpr bool ee_in_workspace(double x, double y, double z) noexcept {
  return in_workspace_xy(x, y) && in_range(z, kEeMinZ, kEeMaxZ);
}
/// An unwrapped base yaw.
[[nodiscard]] constexpr bool yaw_plausible(double yaw) noexcept { return in_range(yaw, -kMaxYaw, kMaxYaw); }

}  // namespace wbl::model::plausible
