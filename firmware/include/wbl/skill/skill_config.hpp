#pragma once
/// @file skill_config.hpp
/// The reactive skill's configuration: everything that decides what the robot does beyond the learned model
/// (reference timing, kernel lengths, HQP level-2 weights, grasp/place policy, robot geometry, the static obstacle
/// map). It is firmware data: loaded and validated on the robot exactly as in simulation, from a versioned,
/// CRC-checked skill file (skill_file.hpp; spec in tools/learning/SKILL_FORMAT.md) next to the model file.
///
/// Every field is declared once, in visit_skill_fields(): its key, unit, range and default. The file codec, the
/// validation, the scenario-file overrides and the run summary all walk that one table, so a field cannot be
/// validated in one place and forgotten in another.
#include <cstdint>

#include "wbl/control/workspace.hpp"
#include "wbl/kinematics/whole_body.hpp"
#include "wbl/skill/reference_clock.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"
#include "wbl/world/obstacle_map.hpp"

namespace wbl::skill {

struct SkillConfig {
  // ---- Task: grasp/place policy -----------------------------------------------------------------------------------
  /// true: a pick-and-place skill (an object target is picked unless the person asks for a reach; the gripper
  /// closes at the pick and opens at the place point). false: a reaching skill (never grasps).
  bool grasp = true;
  double grasp_tolerance = 0.02;    ///< [m] the gripper closes when the EE is this close to a pick target
  double release_tolerance = 0.03;  ///< [m] the held object's reference point within this of the place point:
                                    ///< the gripper opens at the closest approach

  // ---- Reference timing (Algorithm 1 step 6) -------------------------------------------------------------------
  /// [-] reference (T-KMP) time advanced per second of run time, d tau / d t. 1 = the demonstrated pace.
  double time_rate = 1.0;
  /// The governed clock (reference_clock.hpp) slows tau below time_rate where the reference would be faster than
  /// its speed caps, and where the EE lags its reference by more than its lag tolerance (look_ahead is fixed, not
  /// a skill-file field).
  ReferenceClockLimits clock{};

  // ---- KMP kernels (eq. 3/4); 0 = the learned model's value ------------------------------------------------------
  // The learned model's kernels fit the demonstrations (T-KMP 0.5 s, M-KMP 0.1 m in the shipped model), but an
  // inserted via-point then bends the reference within +-1 s of it (EE peaks of ~2 m/s for a 0.6 m displacement),
  // and an M-KMP query 0.5 m off the demonstrations falls back to the prior's constant pose. The skill's defaults
  // spread an adaptation over the approach instead (README, "What the shipped scenarios give").
  double tkmp_length_scale = 2.0;  ///< [s]
  double mkmp_length_scale = 0.5;  ///< [m]

  // ---- Whole-body control (HQP, paper §2.3) ----------------------------------------------------------------------
  bool base_tracking = true;  ///< level 2 tracks the learned base pose (false: the paper's "without" ablation)
  /// [-] level-2 weight of the base-pose rows (paper: H_b = 1). With 1:1 the base yaw settles half-way between the
  /// learned yaw and what keeps the arm at its ready posture (eq. 6 trades one against the other), and at the pick
  /// the base corners into the table; 10:1 keeps the demonstrated base motion.
  double base_weight = 10.0;
  double posture_weight = 1.0;  ///< [-] level-2 weight of the arm-posture rows (paper: H_a = 1)
  double limit_margin = 0.01;   ///< [-] fraction of the joint velocity/acceleration limits kept in reserve
  ArmVec impedance_kp = ArmVec::Constant(20.0);  ///< [Nm/rad] eq. 8 stiffness (paper §3.2.1: 20)
  ArmVec impedance_kd = ArmVec::Constant(8.0);   ///< [Nm s/rad] eq. 8 damping (paper §3.2.1: 8)

  // ---- Robot geometry ------------------------------------------------------------------------------------------
  kinematics::MountConfig mount{};  ///< arm base R in the base frame B [m] (paper §3.2.1: x = 0.3875 m)
  world::Footprint footprint{};     ///< base footprint [m]
  double base_clearance = 0.10;     ///< [m] a placed base pose keeps its footprint this far from every obstacle

  // ---- World ---------------------------------------------------------------------------------------------------
  world::ObstacleMap obstacles = world::paper_lab();  ///< tables and walls, frame W
};

/// How a field is stored and checked. Every value is stored as an IEEE-754 double in the skill file.
enum class FieldType : std::uint8_t {
  kReal,    ///< a double in [min, max]
  kFlag,    ///< a bool stored as 0 or 1
  kJoints,  ///< one double per arm joint (ArmVec), each in [min, max]; an override may give one value for all
};

/// One entry of the field table.
struct FieldSpec {
  const char* key;   ///< name in skill files, scenario overrides and summaries (e.g. "time_rate")
  const char* unit;  ///< "m", "s", "-", "on|off"
  FieldType type;
  double min;  ///< inclusive range of a kReal
  double max;
  const char* help;  ///< one line for `wbl skill` and the docs
};

/// Calls v(spec, value&) for every field of `c` in file order (bool& for kFlag, double& for kReal, ArmVec& for
/// kJoints), then v.obstacles(c.obstacles) for the obstacle map. The order is the skill file layout (version
/// kSkillFormatVersion): appending, removing or reordering a field requires a new format version.
template <typename Config, typename Visitor>
constexpr void visit_skill_fields(Config& c, Visitor&& v) {
  using T = FieldType;
  v(FieldSpec{"grasp", "on|off", T::kFlag, 0, 1, "pick-and-place (on) or reaching only (off)"}, c.grasp);
  v(FieldSpec{"grasp_tolerance", "m", T::kReal, 0.002, 0.1, "EE to pick target distance that closes the gripper"},
    c.grasp_tolerance);
  v(FieldSpec{"release_tolerance", "m", T::kReal, 0.002, 0.2, "object to place point distance that opens it"},
    c.release_tolerance);
  v(FieldSpec{"time_rate", "-", T::kReal, 0.05, 2.0, "reference time per run time (1 = demonstrated pace)"},
    c.time_rate);
  v(FieldSpec{"ee_speed_cap", "m/s", T::kReal, 0.05, 1.7, "reference clock slows above this EE speed"},
    c.clock.ee_speed_cap);
  v(FieldSpec{"base_speed_cap", "m/s", T::kReal, 0.05, 1.5, "reference clock slows above this base speed"},
    c.clock.base_speed_cap);
  v(FieldSpec{"yaw_rate_cap", "rad/s", T::kReal, 0.05, 3.0, "reference clock slows above this yaw rate"},
    c.clock.yaw_rate_cap);
  v(FieldSpec{"rate_accel", "1/s", T::kReal, 0.1, 100.0, "largest change of the reference clock's rate per s"},
    c.clock.rate_accel);
  v(FieldSpec{"lag_tolerance", "m", T::kReal, 0.005, 1.0, "EE lag behind its reference that slows the clock"},
    c.clock.lag_tolerance);
  v(FieldSpec{"tkmp_length_scale", "s", T::kReal, 0.0, 60.0, "T-KMP kernel length (0 = the model's)"},
    c.tkmp_length_scale);
  v(FieldSpec{"mkmp_length_scale", "m", T::kReal, 0.0, 10.0, "M-KMP kernel length (0 = the model's)"},
    c.mkmp_length_scale);
  v(FieldSpec{"base_tracking", "on|off", T::kFlag, 0, 1, "HQP level 2 tracks the learned base pose"}, c.base_tracking);
  v(FieldSpec{"base_weight", "-", T::kReal, 1e-3, 1e3, "HQP level-2 weight of the base-pose rows"}, c.base_weight);
  v(FieldSpec{"posture_weight", "-", T::kReal, 1e-3, 1e3, "HQP level-2 weight of the arm-posture rows"},
    c.posture_weight);
  v(FieldSpec{"limit_margin", "-", T::kReal, 0.0, 0.49, "joint velocity/acceleration limits kept in reserve"},
    c.limit_margin);
  v(FieldSpec{"impedance_kp", "Nm/rad", T::kJoints, 0.1, 5000.0, "eq. 8 joint stiffness (1 value or 7)"},
    c.impedance_kp);
  v(FieldSpec{"impedance_kd", "Nm s/rad", T::kJoints, 0.01, 500.0, "eq. 8 joint damping (1 value or 7)"},
    c.impedance_kd);
  v(FieldSpec{"mount_x", "m", T::kReal, -1.0, 1.0, "arm base in the base frame, x"}, c.mount.x);
  v(FieldSpec{"mount_y", "m", T::kReal, -1.0, 1.0, "arm base in the base frame, y"}, c.mount.y);
  v(FieldSpec{"mount_z", "m", T::kReal, 0.0, 2.0, "arm base in the base frame, z"}, c.mount.z);
  v(FieldSpec{"footprint_length", "m", T::kReal, 0.1, 3.0, "base footprint along x_B"}, c.footprint.length);
  v(FieldSpec{"footprint_width", "m", T::kReal, 0.1, 3.0, "base footprint along y_B"}, c.footprint.width);
  v(FieldSpec{"base_clearance", "m", T::kReal, 0.0, 1.0, "placed base footprint to every obstacle"}, c.base_clearance);
  v.obstacles(c.obstacles);
}

/// Which check of a skill configuration (or skill file) failed.
enum class SkillProblem : std::uint8_t {
  kNone = 0,
  kNullInput,           ///< data == nullptr (kInvalidArgument)
  kTruncated,           ///< fewer bytes than the header or the declared size (kTruncated)
  kBadMagic,            ///< not "WBLS" (kCorrupt)
  kBadFileSize,         ///< declared size disagrees with the layout (kCorrupt)
  kBadChecksum,         ///< CRC-32 mismatch (kCorrupt)
  kReservedNotZero,     ///< a reserved header field is not 0 (kCorrupt)
  kUnsupportedVersion,  ///< format version other than this build's (kVersionMismatch)
  kNonFinite,           ///< NaN or Inf (kInvalidArgument)
  kOutOfRange,          ///< a value outside its field's [min, max] (kInvalidConfig)
  kNotAFlag,            ///< a flag that is neither 0 nor 1 (kInvalidConfig)
  kBadObstacle,         ///< an obstacle count or box that fails world::validate (kInvalidConfig)
  /// a kernel-length override the model's reference points cannot carry (model/plausibility.hpp: at least
  /// kMinLengthToSpacing x their spacing, at most kMaxLengthToExtent x their extent) (kInvalidConfig)
  kKernelLengthForModel,
};

[[nodiscard]] constexpr const char* to_string(SkillProblem p) noexcept {
  switch (p) {
    case SkillProblem::kNone: return "none";
    case SkillProblem::kNullInput: return "null input";
    case SkillProblem::kTruncated: return "truncated";
    case SkillProblem::kBadMagic: return "bad magic";
    case SkillProblem::kBadFileSize: return "bad file size";
    case SkillProblem::kBadChecksum: return "bad checksum";
    case SkillProblem::kReservedNotZero: return "reserved field not zero";
    case SkillProblem::kUnsupportedVersion: return "unsupported format version";
    case SkillProblem::kNonFinite: return "non-finite value";
    case SkillProblem::kOutOfRange: return "value out of range";
    case SkillProblem::kNotAFlag: return "flag not 0 or 1";
    case SkillProblem::kBadObstacle: return "invalid obstacle";
    case SkillProblem::kKernelLengthForModel: return "kernel length does not fit the model's reference points";
  }
  return "unknown";
}

/// Why a configuration or a file was refused: the problem, the field key (a static string, e.g. "time_rate",
/// "obstacle", "header.crc32"), the obstacle index (-1 otherwise), the byte offset in a file, and the allowed range
/// or expected value vs the value found.
struct SkillError {
  SkillProblem problem = SkillProblem::kNone;
  const char* field = "";
  int index = -1;
  std::size_t offset = 0;
  double min = 0.0;
  double max = 0.0;
  double found = 0.0;
};

/// Checks every field against the table (and the obstacle map against world::validate). kOk, or kInvalidConfig /
/// kInvalidArgument (NaN/Inf) with *err naming the first field at fault.
[[nodiscard]] Status validate(const SkillConfig& config, SkillError* err = nullptr) noexcept;

/// The skill's workspace (wbl/control/workspace.hpp, frame W) from its obstacle map: the walls enclose the room
/// (world::paper_lab()), so with walls it is their bounding box (x/y to their outer faces; EE z from the floor, 0 m,
/// to the highest wall top) intersected with the model plausibility default (control::Workspace{}); with no wall,
/// the default. Tables stand inside the room and do not bound it (a map of tables alone would otherwise confine the
/// robot to a table's footprint). The controller gets it as ControllerConfig::workspace (Skill::init) and the goal
/// policy refuses a target outside it (GoalRefusal::kOutsideWorkspace), so both bound the same box. The result may
/// be empty (walls beyond the default box): control::validate refuses it, and so does Skill::init.
[[nodiscard]] control::Workspace skill_workspace(const world::ObstacleMap& obstacles) noexcept;

}  // namespace wbl::skill
