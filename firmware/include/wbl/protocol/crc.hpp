#pragma once
/// @file crc.hpp
/// The two frame checksums of the gateway protocol (PROTOCOL.md §4), bitwise (no tables: 64 bytes at most per frame).
///   CRC-8/SAE-J1850   poly 0x1D,   init 0xFF,   xorout 0xFF   (AUTOSAR E2E P01/P11; check("123456789") = 0x4B)
///   CRC-16/CCITT-FALSE poly 0x1021, init 0xFFFF, xorout 0x0000 (check("123456789") = 0x29B1)
/// Classic frames carry the CRC-8, FD frames the CRC-16. Both are computed over the data ID (the 11-bit CAN ID as two
/// little-endian bytes) followed by every payload byte except the checksum itself (E2E "implicit data ID").
#include <cstddef>
#include <cstdint>

namespace wbl::protocol {

[[nodiscard]] constexpr std::uint8_t crc8_j1850_update(std::uint8_t crc, const std::uint8_t* data,
                                                       std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<std::uint8_t>(crc ^ data[i]);
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x80u) != 0 ? static_cast<std::uint8_t>((crc << 1) ^ 0x1Du) : static_cast<std::uint8_t>(crc << 1);
    }
  }
  return crc;
}

[[nodiscard]] constexpr std::uint16_t crc16_ccitt_update(std::uint16_t crc, const std::uint8_t* data,
                                                         std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ (static_cast<std::uint16_t>(data[i]) << 8));
    for (int b = 0; b < 8; ++b) {
      crc = (crc & 0x8000u) != 0 ? static_cast<std::uint16_t>((crc << 1) ^ 0x1021u)
                                 : static_cast<std::uint16_t>(crc << 1);
    }
  }
  return crc;
}

/// CRC-8/SAE-J1850 of a whole buffer.
[[nodiscard]] constexpr std::uint8_t crc8_j1850(const std::uint8_t* data, std::size_t n) noexcept {
  return static_cast<std::uint8_t>(crc8_j1850_update(0xFFu, data, n) ^ 0xFFu);
}

/// CRC-16/CCITT-FALSE of a whole buffer.
[[nodiscard]] constexpr std::uint16_t crc16_ccitt(const std::uint8_t* data, std::size_t n) noexcept {
  return crc16_ccitt_update(0xFFFFu, data, n);
}

}  // namespace wbl::protocol
