#pragma once
/// @file hqp_problem_gen.hpp
/// Seeded random problems of the project's HQP stack (reachable and saturated families, project geometry), shared
/// by the HQP benchmark (host/bench/hqp_bench.cpp) and the HQP tests (tests/hqp), which include it from here: tests
/// may include host code, host code never includes tests/. It has its own small MDH Panda Jacobian (Franka FCI
/// kinematics, Franka Hand TCP, arm link0 at (0.3875, 0, 0.508) in B) so the solver tests do not depend on the
/// firmware kinematics component.
/// The functions that instantiate heavy Eigen code (the Jacobian, the eigenvalue test of state()) are compiled once
/// in src/hqp_problem_gen.cpp, not in every unit that includes this header.
///
/// Stack: x = dq (10 joint velocities, base rates in W), level 0 = J dq = v1 (6 rows), level 1 = I dq = t (10 rows:
/// base tracking 3 + arm posture 7, written as ||dq - t||^2 = the paper's eq. 7 divided by dt^2), box = merged
/// position (arm), velocity and acceleration limits at dt = 1 ms.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <random>

#include "wbl/hqp/hqp.hpp"

namespace wbl::hqp::testing {

using Vec10 = Eigen::Matrix<double, 10, 1>;
using Jac = Eigen::Matrix<double, 6, 10>;

inline constexpr double kDt = 1e-3;
inline constexpr std::array<double, 7> kQMax{2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
inline constexpr std::array<double, 7> kQMin{-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
/// [x, y, yaw, q1..q7]: base 1.5 m/s, 1.5 m/s, 3 rad/s; Panda per the Franka FCI "Limits for Panda".
inline constexpr std::array<double, 10> kVMax{1.5, 1.5, 3.0, 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
inline constexpr std::array<double, 10> kAMax{3.0, 3.0, 3.0, 15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};

/// Whole-body geometric Jacobian (rows: linear, angular; frame W; Franka Hand TCP) by modified DH; *tcp (if given)
/// is the TCP position in W [m].
Jac whole_body_jacobian(const Vec10& q, Eigen::Vector3d* tcp = nullptr);

enum class Family : int {
  kReachable = 0,  ///< v1 = J x_f with x_f inside the box (the nominal case)
  kSaturated = 1,  ///< v1 needs 1-4 steps of acceleration: mostly unreachable
  kAblation = 2,   ///< reachable level 0, base-tracking rows zeroed (paper's "without" case): tie-break decides
};

inline const char* to_string(Family f) {
  switch (f) {
    case Family::kReachable: return "reachable";
    case Family::kSaturated: return "saturated";
    case Family::kAblation: return "ablation";
  }
  return "?";
}

/// One random problem plus the robot state it came from (for trajectories).
struct Sample {
  WholeBodyHqpProblem p;
  Vec10 q = Vec10::Zero();
  Vec10 qd_prev = Vec10::Zero();
};

/// Merged box of the paper (§2.3): velocity, acceleration over dt, arm position over dt.
void merged_box(const Vec10& q, const Vec10& qd_prev, Vec10& lo, Vec10& hi);

class Generator {
 public:
  explicit Generator(std::uint64_t seed) : rng_(seed) {}

  double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  double gauss() { return std::normal_distribution<double>(0.0, 1.0)(rng_); }

  /// Random configuration, previous velocity and box; rejects configurations with sigma_min(J) < 0.02.
  void state(Sample& s);

  /// Fills level targets for the family (state() must have been called).
  void targets(Sample& s, Family f);

  Sample next(Family f) {
    Sample s;
    state(s);
    targets(s, f);
    return s;
  }

  std::mt19937_64& rng() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

}  // namespace wbl::hqp::testing
