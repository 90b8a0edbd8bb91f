#pragma once
/// @file bus_load.hpp
/// Worst-case on-wire length of CAN CC and CAN FD frames (11-bit IDs), with worst-case dynamic bit stuffing, and the
/// bus load of the message table (PROTOCOL.md §3).
///   CC: 47 + 8n + floor((34 + 8n - 1) / 4) bits (SOF..CRC stuffable; = can-utils canframelen worst case, 135 @ n=8)
///   FD: nominal phase SOF..BRS (17 bits + up to 4 stuff bits) + CRC delimiter, ACK, ACK delimiter, EOF, IFS (13);
///       data phase ESI, DLC, data (stuffable, continuing the arbitration stuffing), stuff count (4), CRC (17 if n <=
///       16 else 21) and its fixed stuff bits (6 or 7).
#include <cstdint>

#include "wbl/protocol/catalog.hpp"

namespace wbl::protocol {

struct FrameBits {
  std::uint32_t nominal = 0;  ///< bits at the arbitration bit rate
  std::uint32_t data = 0;     ///< bits at the data bit rate (FD with BRS)
};

[[nodiscard]] constexpr FrameBits cc_frame_bits_worst(std::uint32_t n) noexcept {
  return {47u + 8u * n + (34u + 8u * n - 1u) / 4u, 0u};
}

[[nodiscard]] constexpr FrameBits fd_frame_bits_worst(std::uint32_t n) noexcept {
  const std::uint32_t stuffable = 22u + 8u * n;  // SOF..data field
  const std::uint32_t stuff_total = (stuffable - 1u) / 4u;
  const std::uint32_t stuff_nominal = (17u - 1u) / 4u;  // the ones that can fall before the BRS sample point
  const std::uint32_t crc = n <= 16 ? 17u : 21u;
  const std::uint32_t fixed_stuff = n <= 16 ? 6u : 7u;
  return {17u + stuff_nominal + 13u, 1u + 4u + 8u * n + (stuff_total - stuff_nominal) + 4u + crc + fixed_stuff};
}

/// [us] worst-case time one frame of `m` occupies the bus.
[[nodiscard]] constexpr double frame_time_us(const MessageSpec& m, double nominal_bps = kNominalBitrate,
                                             double data_bps = kDataBitrate) noexcept {
  const FrameBits b = m.fd ? fd_frame_bits_worst(m.length) : cc_frame_bits_worst(m.length);
  return 1e6 * (static_cast<double>(b.nominal) / nominal_bps + static_cast<double>(b.data) / data_bps);
}

/// Worst-case bus load (0..1) of the whole table, every message at its budget period.
[[nodiscard]] constexpr double table_bus_load(double nominal_bps = kNominalBitrate,
                                              double data_bps = kDataBitrate) noexcept {
  double load = 0.0;
  for (const MessageSpec& m : kMessages) {
    load += frame_time_us(m, nominal_bps, data_bps) / static_cast<double>(m.budget_period_us);
  }
  return load;
}

}  // namespace wbl::protocol
