#pragma once
/// @file frame.hpp
/// A CAN CC / CAN FD frame as the pure protocol code sees it: no kernel headers, so the codec builds for bare metal.
/// The SocketCAN backend converts to and from `struct can_frame` / `struct canfd_frame`.
#include <array>
#include <cstdint>

namespace wbl::protocol {

inline constexpr std::uint8_t kCanCcMaxLen = 8;         ///< [byte] classic CAN payload
inline constexpr std::uint8_t kCanFdMaxLen = 64;        ///< [byte] CAN FD payload
inline constexpr std::uint32_t kSffMask = 0x7FFu;       ///< 11-bit identifier
inline constexpr std::uint32_t kEffMask = 0x1FFFFFFFu;  ///< 29-bit identifier

/// Frame flags (bit set in CanFrame::flags).
namespace frame_flag {
inline constexpr std::uint8_t kFd = 0x01;        ///< CAN FD frame (FDF)
inline constexpr std::uint8_t kBrs = 0x02;       ///< FD bit-rate switch
inline constexpr std::uint8_t kEsi = 0x04;       ///< FD error-state indicator
inline constexpr std::uint8_t kExtended = 0x08;  ///< 29-bit identifier
inline constexpr std::uint8_t kRtr = 0x10;       ///< remote request (CC only)
inline constexpr std::uint8_t kError = 0x20;     ///< error frame reported by the CAN driver (not on the wire)
}  // namespace frame_flag

struct CanFrame {
  std::uint32_t id = 0;    ///< identifier without flags (11 or 29 bit)
  std::uint8_t len = 0;    ///< [byte] payload length (0..8 CC; 0..8,12,16,20,24,32,48,64 FD)
  std::uint8_t flags = 0;  ///< frame_flag bits
  std::array<std::uint8_t, kCanFdMaxLen> data{};

  [[nodiscard]] constexpr bool is_fd() const noexcept { return (flags & frame_flag::kFd) != 0; }
  [[nodiscard]] constexpr bool is_extended() const noexcept { return (flags & frame_flag::kExtended) != 0; }
};

/// True if `len` is a payload length the CAN FD DLC can express (0..8, 12, 16, 20, 24, 32, 48, 64).
[[nodiscard]] constexpr bool is_valid_fd_len(std::uint8_t len) noexcept {
  return len <= 8 || len == 12 || len == 16 || len == 20 || len == 24 || len == 32 || len == 48 || len == 64;
}

}  // namespace wbl::protocol
