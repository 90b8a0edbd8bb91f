#pragma once
/// @file model.hpp
/// The learned model the firmware loads at init: T-KMP reference + hyper-parameters, M-KMP reference +
/// hyper-parameters + affine prior, and the task metadata, decoded from a versioned, CRC-checked little-endian
/// binary file (layout: model_format.hpp, spec: tools/learning/MODEL_FORMAT.md). Written offline by `wbl_learn`.
///
/// parse_model() does not allocate, does not throw, and leaves `out` untouched unless the whole file is valid: it
/// validates every field straight from the bytes first and decodes into `out` only afterwards.
/// ModelImage is ~110 KB: the caller owns it in static storage (never on a small stack).
#include <cstddef>
#include <cstdint>

#include "wbl/config.hpp"
#include "wbl/kmp/reference.hpp"
#include "wbl/status.hpp"
#include "wbl/types.hpp"

namespace wbl::model {

/// What the demonstrations say about the task (detected by wbl_learn; all frame W).
struct TaskMetadata {
  double t_pick = 0.0;                      ///< [s] mean time the wrist is at the pick point A
  double t_place = 0.0;                     ///< [s] mean time the wrist is at the place point B
  double duration = 0.0;                    ///< [s] mean demonstration duration
  Vec3 pick_position = Vec3::Zero();        ///< [m] A at the grasp height (object reference point)
  Vec3 place_position = Vec3::Zero();       ///< [m] B at the grasp height
  Vec3 contact_velocity = Vec3::Zero();     ///< [m/s] mean EE (wrist) velocity at t_pick
  BaseVec base_at_pick = BaseVec::Zero();   ///< [m, m, rad] mean base pose at t_pick (pelvis mapped to the base)
  BaseVec base_at_place = BaseVec::Zero();  ///< [m, m, rad] mean base pose at t_place
  double arm_mount_x = 0.0;                 ///< [m] pelvis -> base shift along the heading used when learning
  std::uint32_t demo_count = 0;             ///< demonstrations the model was learned from
  std::uint32_t gmm_components = 0;         ///< GMM states used for the T-KMP reference (provenance)
};

using TkmpReferenceSet = kmp::ReferenceSet<kTkmpInputDim, kTkmpOutputDim, kTkmpReferenceCapacity>;
using MkmpReferenceSet = kmp::ReferenceSet<kMkmpInputDim, kMkmpOutputDim, kMkmpReferenceCapacity>;
using MkmpPrior = kmp::AffinePrior<kMkmpInputDim, kMkmpOutputDim>;

/// Everything a model file holds, decoded. Covariances are exactly symmetric (stored as upper triangles).
struct ModelImage {
  kmp::KmpHyperParams tkmp_hyper{};  ///< length scale [s], lambda1, lambda2
  TkmpReferenceSet tkmp{};           ///< time [s] -> [EE p (m), EE v (m/s), base x, y (m), yaw (rad)], W
  kmp::KmpHyperParams mkmp_hyper{};  ///< length scale [m], lambda1, lambda2
  MkmpReferenceSet mkmp{};           ///< EE position [m, W] -> base pose [m, m, rad, W]; raw (not residual) units
  MkmpPrior mkmp_prior{};            ///< affine prior f0(EE) for the residual M-KMP (wbl/learning/learn.hpp)
  TaskMetadata task{};
};

/// Exactly which check failed (ModelError::problem). Each maps to one Status (see parse_model).
enum class ModelProblem : std::uint8_t {
  kNone = 0,
  kNullInput,            ///< data == nullptr (kInvalidArgument)
  kTruncated,            ///< fewer bytes than the preamble or than the declared file size (kTruncated)
  kBadMagic,             ///< first 4 bytes are not "WBLM" (kCorrupt)
  kBadFileSize,          ///< declared file size disagrees with the layout implied by the counts (kCorrupt)
  kBadChecksum,          ///< CRC-32 mismatch (kCorrupt)
  kReservedNotZero,      ///< a reserved field is not 0 (kCorrupt)
  kUnsupportedVersion,   ///< format version other than kModelFormatVersion (kVersionMismatch)
  kDimensionMismatch,    ///< input/output dimension differs from config.hpp (kSizeMismatch)
  kCountOutOfRange,      ///< reference count < 1 or > this build's capacity (kSizeMismatch)
  kNonFinite,            ///< NaN or Inf (kInvalidArgument)
  kNotPositiveDefinite,  ///< a covariance failed its Cholesky factorisation (kInvalidArgument)
  kInputsNotIncreasing,  ///< T-KMP times not strictly increasing (kInvalidArgument)
  kBadHyperParameter,    ///< length scale / lambda not > 0 or outside its plausible range, absolute or relative to
                         ///< the inputs' spacing and extent (plausibility.hpp) (kInvalidArgument)
  kBadMetadata,          ///< inconsistent task metadata, e.g. t_pick outside the T-KMP span (kInvalidArgument)
  kImplausibleValue,     ///< finite but outside its physically plausible range (plausibility.hpp): a position
                         ///< outside the workspace, a speed above the robot's, a negative time, a variance of
                         ///< 1e300 (kInvalidArgument)
  kIllConditioned,       ///< a covariance's condition bound trace(S) trace(S^-1) above the plausible maximum
                         ///< (kInvalidArgument)
  kInputsTooClose,       ///< two reference inputs closer than 1e-3 length scales: duplicates (kInvalidArgument)
};

[[nodiscard]] constexpr const char* to_string(ModelProblem p) noexcept {
  switch (p) {
    case ModelProblem::kNone: return "none";
    case ModelProblem::kNullInput: return "null input";
    case ModelProblem::kTruncated: return "truncated";
    case ModelProblem::kBadMagic: return "bad magic";
    case ModelProblem::kBadFileSize: return "bad file size";
    case ModelProblem::kBadChecksum: return "bad checksum";
    case ModelProblem::kReservedNotZero: return "reserved field not zero";
    case ModelProblem::kUnsupportedVersion: return "unsupported format version";
    case ModelProblem::kDimensionMismatch: return "dimension mismatch";
    case ModelProblem::kCountOutOfRange: return "reference count out of range";
    case ModelProblem::kNonFinite: return "non-finite value";
    case ModelProblem::kNotPositiveDefinite: return "covariance not positive definite";
    case ModelProblem::kInputsNotIncreasing: return "inputs not strictly increasing";
    case ModelProblem::kBadHyperParameter: return "bad hyper-parameter";
    case ModelProblem::kBadMetadata: return "inconsistent task metadata";
    case ModelProblem::kImplausibleValue: return "value outside its plausible range";
    case ModelProblem::kIllConditioned: return "covariance ill-conditioned";
    case ModelProblem::kInputsTooClose: return "reference inputs too close (duplicates)";
  }
  return "unknown";
}

/// Why a file was refused: the problem, the field (a static string such as "tkmp.sigma" or "header.crc32"), the
/// reference-point index (-1 if not a per-point field), the byte offset of the field in the file, and the expected
/// vs found value where that makes sense (e.g. version 1 vs 2, CRC, dimension 9 vs 6, bytes needed vs available;
/// for a range check the bound that was crossed vs the value, e.g. 1.7 m/s vs 1e6 m/s).
struct ModelError {
  ModelProblem problem = ModelProblem::kNone;
  const char* field = "";
  int index = -1;
  std::size_t offset = 0;
  double expected = 0.0;
  double found = 0.0;
};

/// Decodes and validates a model file held in memory (`size` bytes; bytes after the declared file size are
/// ignored, e.g. the rest of a flash partition). Order of checks (the first failure is reported):
///   preamble length (kTruncated) -> magic (kCorrupt) -> declared size vs available (kTruncated) -> CRC-32 (kCorrupt)
///   -> format version (kVersionMismatch) -> reserved fields and size/layout consistency (kCorrupt) -> dimensions and
///   counts vs config.hpp (kSizeMismatch) -> values (kInvalidArgument): hyper-parameters (finite, > 0, lambda
///   range), NaN/Inf in the header, per record (NaN/Inf, strictly increasing times, covariance Cholesky, variance
///   range, condition bound, value ranges), T-KMP path speeds, kernel lengths (absolute, duplicates, relative to the
///   spacing and extent) for the T-KMP then the M-KMP, the M-KMP prior, the task metadata. Ranges:
///   plausibility.hpp; the full table: tools/learning/MODEL_FORMAT.md.
/// On any failure `out` is not written and *err (if non-null) says why; on success *err is reset to kNone.
[[nodiscard]] Status parse_model(const std::uint8_t* data, std::size_t size, ModelImage& out,
                                 ModelError* err = nullptr) noexcept;

}  // namespace wbl::model
