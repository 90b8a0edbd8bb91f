#pragma once
/// @file skill_file.hpp
/// The skill file (`.wbls`): a SkillConfig as a versioned, CRC-checked little-endian binary, the same framing as the
/// model file (tools/learning/MODEL_FORMAT.md), specified in tools/learning/SKILL_FORMAT.md.
///
///   [0, 4) magic "WBLS", [4, 6) u16 format version, [6, 8) u16 reserved = 0, [8, 12) u32 file size (CRC included),
///   then every field of visit_skill_fields() in table order as an f64 (flags 0/1), then the obstacle map as
///   f64 count and kObstacleCapacity boxes of 6 f64 (x_min, x_max, y_min, y_max, top_z, kind), then the u32 CRC-32
///   of all bytes before it.
/// The layout is fixed by the field table, so a file has exactly skill_file_size() bytes.
///
/// parse_skill() does not allocate, does not throw and leaves `out` untouched unless the whole file is valid.
#include <cstddef>
#include <cstdint>

#include "wbl/skill/skill_config.hpp"
#include "wbl/status.hpp"

namespace wbl::skill {

inline constexpr std::uint16_t kSkillFormatVersion = 2;  ///< 2: reference clock fields

/// Bytes of a skill file of this build's format version.
[[nodiscard]] std::size_t skill_file_size() noexcept;

/// Decodes and validates a skill file of `size` bytes (bytes past the declared size are ignored). Order of checks:
/// preamble length (kTruncated) -> magic (kCorrupt) -> declared size vs available (kTruncated) -> CRC-32 (kCorrupt)
/// -> version (kVersionMismatch) -> reserved and size (kCorrupt) -> every field: finite (kInvalidArgument), range
/// and flags (kInvalidConfig), the obstacle map (kInvalidConfig). *err names the first failure.
[[nodiscard]] Status parse_skill(const std::uint8_t* data, std::size_t size, SkillConfig& out,
                                 SkillError* err = nullptr) noexcept;

/// Writes `config` (validated first: nothing is written unless it is valid) into `out` (capacity bytes, at least
/// skill_file_size()); *written = the file size. kInvalidConfig/kInvalidArgument from validate(), or
/// kCapacityExceeded.
[[nodiscard]] Status encode_skill(const SkillConfig& config, std::uint8_t* out, std::size_t capacity,
                                  std::size_t* written, SkillError* err = nullptr) noexcept;

}  // namespace wbl::skill
