#pragma once
/// @file controller_config_error.hpp
/// Why Controller::configure() refused a ControllerConfig (wbl/control/controller.hpp): which check failed and the
/// field it failed on, as a static string in the config's own member path ("dt", "limits.q_min", "hqp", ...), the way
/// model::ModelError names the field of a model file. The status stays kInvalidConfig; this only says why.
#include <cstdint>

namespace wbl::control {

/// Which check of Controller::configure() failed (ControllerConfigError::problem).
enum class ControllerConfigProblem : std::uint8_t {
  kNone = 0,
  kNonFinite,      ///< NaN or Inf
  kOutOfRange,     ///< finite but outside the field's range (ControllerConfig's comments), e.g. a gain <= 0
  kEmptyRange,     ///< a limit pair that leaves nothing: q_min > q_max, dq_min >= dq_max
  kNotARotation,   ///< ee_rotation is not orthonormal with determinant +1
  kOutsideLimits,  ///< q_posture outside [limits.q_min, limits.q_max]
  kUnknownValue,   ///< an enumeration (ee_tip, level2_target) holds none of its values
  kRejected,       ///< the component's own check refused it (mount, gravity, workspace, obstacles, collision, hqp)
};

/// Human-readable name for messages; constexpr and allocation-free.
[[nodiscard]] constexpr const char* to_string(ControllerConfigProblem p) noexcept {
  switch (p) {
    case ControllerConfigProblem::kNone: return "none";
    case ControllerConfigProblem::kNonFinite: return "NaN or Inf";
    case ControllerConfigProblem::kOutOfRange: return "out of range";
    case ControllerConfigProblem::kEmptyRange: return "empty limit range";
    case ControllerConfigProblem::kNotARotation: return "not a rotation matrix";
    case ControllerConfigProblem::kOutsideLimits: return "outside the position limits";
    case ControllerConfigProblem::kUnknownValue: return "unknown enumerator";
    case ControllerConfigProblem::kRejected: return "refused by its component's check";
  }
  return "unknown";
}

/// The first check that failed (kNone and "" when the configuration was accepted). `field` is a static string.
struct ControllerConfigError {
  ControllerConfigProblem problem = ControllerConfigProblem::kNone;
  const char* field = "";
};

}  // namespace wbl::control
