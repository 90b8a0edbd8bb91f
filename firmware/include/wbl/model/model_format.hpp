#pragma once
/// @file model_format.hpp
/// Byte layout of a wbl model file, format version 1 (spec with rationale: tools/learning/MODEL_FORMAT.md).
/// Shared by the firmware parser (parse_model) and the offline writer (tools/learning). All integers little-endian,
/// all reals IEEE-754 binary64 little-endian. Offsets in bytes from the start of the file.
///
/// Frozen across ALL versions (so any reader can check framing and integrity before it knows the layout):
///   [0, 4) magic "WBLM", [4, 6) u16 format version, [6, 8) u16 reserved = 0, [8, 12) u32 file size in bytes
///   (including the CRC), last 4 bytes: u32 CRC-32 (crc32.hpp) of bytes [0, file size - 4).
/// Version 1 after the preamble: a fixed header (offsets below), then tkmp_count T-KMP records, then mkmp_count
/// M-KMP records, then the CRC. A record is s (I reals), mu (O reals), the upper triangle of Sigma row by row
/// (O(O+1)/2 reals: (0,0), (0,1) .. (0,O-1), (1,1) ..).
#include <cstddef>
#include <cstdint>

namespace wbl::model::format {

inline constexpr std::uint8_t kMagic[4] = {'W', 'B', 'L', 'M'};
inline constexpr std::uint16_t kVersion = 1;

// ---- preamble (frozen) ---------------------------------------------------------------------------------------------
inline constexpr std::size_t kOffMagic = 0;      ///< u8[4]
inline constexpr std::size_t kOffVersion = 4;    ///< u16
inline constexpr std::size_t kOffReserved0 = 6;  ///< u16, 0
inline constexpr std::size_t kOffFileSize = 8;   ///< u32
inline constexpr std::size_t kPreambleSize = 12;
inline constexpr std::size_t kCrcSize = 4;

// ---- header, version 1 -------------------------------------------------------------------------------------------
inline constexpr std::size_t kOffTkmpInputDim = 12;      ///< u16 (build: kTkmpInputDim)
inline constexpr std::size_t kOffTkmpOutputDim = 14;     ///< u16 (kTkmpOutputDim)
inline constexpr std::size_t kOffTkmpCapacity = 16;      ///< u16 writer's kTkmpReferenceCapacity (informational)
inline constexpr std::size_t kOffTkmpCount = 18;         ///< u16 T-KMP reference points in the file
inline constexpr std::size_t kOffMkmpInputDim = 20;      ///< u16 (kMkmpInputDim)
inline constexpr std::size_t kOffMkmpOutputDim = 22;     ///< u16 (kMkmpOutputDim)
inline constexpr std::size_t kOffMkmpCapacity = 24;      ///< u16 writer's kMkmpReferenceCapacity (informational)
inline constexpr std::size_t kOffMkmpCount = 26;         ///< u16 M-KMP reference points in the file
inline constexpr std::size_t kOffDemoCount = 28;         ///< u32
inline constexpr std::size_t kOffGmmComponents = 32;     ///< u32
inline constexpr std::size_t kOffReserved1 = 36;         ///< u32, 0
inline constexpr std::size_t kOffTkmpHyper = 40;         ///< f64 length_scale [s], lambda1, lambda2
inline constexpr std::size_t kOffMkmpHyper = 64;         ///< f64 length_scale [m], lambda1, lambda2
inline constexpr std::size_t kOffPriorOffset = 88;       ///< f64[3] f0(0) [m, m, rad]
inline constexpr std::size_t kOffPriorGain = 112;        ///< f64[3x3] row-major df0/dEE
inline constexpr std::size_t kOffTask = 184;             ///< f64: t_pick, t_place, duration [s]
inline constexpr std::size_t kOffPickPosition = 208;     ///< f64[3] [m]
inline constexpr std::size_t kOffPlacePosition = 232;    ///< f64[3] [m]
inline constexpr std::size_t kOffContactVelocity = 256;  ///< f64[3] [m/s]
inline constexpr std::size_t kOffBaseAtPick = 280;       ///< f64[3] [m, m, rad]
inline constexpr std::size_t kOffBaseAtPlace = 304;      ///< f64[3] [m, m, rad]
inline constexpr std::size_t kOffArmMountX = 328;        ///< f64 [m]
inline constexpr std::size_t kHeaderSize = 336;          ///< first record

/// Largest file a host tool reads as a model (the wbl::io::read_file cap): 1 MiB, 15x the largest model any build
/// with the default capacities accepts (68 948 bytes). A bigger file is not a model and is refused before it is read.
inline constexpr std::size_t kMaxHostFileBytes = std::size_t{1} << 20;

/// Reals in one record of a model with input dimension `in` and output dimension `out`.
[[nodiscard]] constexpr std::size_t record_reals(std::size_t in, std::size_t out) noexcept {
  return in + out + out * (out + 1) / 2;
}
/// Byte size of a version-1 file with the given dimensions and counts.
[[nodiscard]] constexpr std::size_t file_size(std::size_t t_in, std::size_t t_out, std::size_t t_count,
                                              std::size_t m_in, std::size_t m_out, std::size_t m_count) noexcept {
  return kHeaderSize + 8 * (t_count * record_reals(t_in, t_out) + m_count * record_reals(m_in, m_out)) + kCrcSize;
}

}  // namespace wbl::model::format
