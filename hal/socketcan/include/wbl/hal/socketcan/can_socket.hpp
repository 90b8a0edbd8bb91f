#pragma once
/// @file can_socket.hpp
/// Linux SocketCAN raw socket (Linux Documentation/networking/can.rst): CAN_RAW, non-blocking, CAN FD
/// (CAN_RAW_FD_FRAMES, with the
/// ENOPROTOOPT / MTU fallback to classic), exact single-ID filters (mask includes EFF and RTR bits, so they are
/// fast-pathed and never match EFF/RTR frames), error frames (CAN_RAW_ERR_FILTER), receive timestamps
/// (SO_TIMESTAMPNS), kernel drop detection (SO_RXQ_OVFL: cumulative, compared with the previous value), batched
/// receive (recvmmsg, MSG_DONTWAIT) and ENOBUFS handled by a bounded retry. open() does all setup; send/receive
/// never allocate.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wbl/hal/socketcan/can_transport.hpp"

namespace wbl::hal::socketcan {

inline constexpr std::size_t kMaxFilters = 16;
inline constexpr std::size_t kRxBatch = 32;    ///< frames per recvmmsg call
inline constexpr std::size_t kIfNameCap = 16;  ///< IFNAMSIZ

struct CanSocketConfig {
  std::array<char, kIfNameCap> iface{};  ///< interface name, e.g. "vcan0" (set with set_iface)
  bool want_fd = true;                   ///< enable CAN FD if the kernel and the interface (MTU 72) support it
  std::array<std::uint32_t, kMaxFilters> filter_ids{};  ///< exact 11-bit IDs to receive
  std::size_t filter_count = 0;                         ///< 0 = receive every ID
  bool receive_all = false;             ///< with filter_count == 0: true = all IDs, false = no data frames at all
  std::uint32_t err_mask = 0;           ///< CAN_ERR_* classes to receive as error frames (0 = none)
  bool loopback = true;                 ///< CAN_RAW_LOOPBACK: other local sockets see our frames
  bool recv_own = false;                ///< CAN_RAW_RECV_OWN_MSGS
  int rcvbuf_bytes = 0;                 ///< SO_RCVBUF (0 = kernel default)
  std::uint8_t enobufs_retries = 3;     ///< bounded retry on ENOBUFS/EAGAIN
  std::uint32_t enobufs_wait_us = 100;  ///< [us] pause before each retry (worst case retries * wait per frame)

  /// Copies `name` (truncated to 15 characters).
  void set_iface(const char* name) noexcept;
  /// Appends an exact filter; false when kMaxFilters are in use.
  bool add_filter(std::uint32_t id) noexcept;
};

class CanSocket final : public CanTransport {
 public:
  CanSocket() noexcept;
  ~CanSocket() override;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  /// Opens and configures the socket. kIoError (errno kept in last_errno()) if the interface or CAN is missing.
  [[nodiscard]] Status open(const CanSocketConfig& cfg) noexcept;
  void close() noexcept;
  [[nodiscard]] bool is_open() const noexcept { return fd_ >= 0; }
  /// True if FD frames can be sent and received (kernel option accepted and interface MTU 72).
  [[nodiscard]] bool fd_enabled() const noexcept { return fd_enabled_; }
  [[nodiscard]] int last_errno() const noexcept { return last_errno_; }
  [[nodiscard]] int native_handle() const noexcept { return fd_; }

  [[nodiscard]] Status send(const protocol::CanFrame& f) noexcept override;
  [[nodiscard]] Status receive(RxFrame* out, std::size_t cap, std::size_t& n) noexcept override;
  [[nodiscard]] Status wait_readable(std::uint32_t timeout_us) noexcept override;
  [[nodiscard]] const TransportStats& stats() const noexcept override { return stats_; }
  /// Last SO_RXQ_OVFL value seen (the kernel's cumulative drop count for this socket).
  [[nodiscard]] std::uint32_t kernel_dropcount() const noexcept { return last_dropcount_; }

 private:
  struct Buffers;  // mmsghdr/iovec/cmsg/canfd_frame arrays, kept out of the header (no kernel headers here)
  int fd_ = -1;
  bool fd_enabled_ = false;
  int last_errno_ = 0;
  std::uint8_t retries_ = 3;
  std::uint32_t retry_wait_us_ = 100;
  std::uint32_t last_dropcount_ = 0;
  TransportStats stats_{};
  alignas(16) std::array<unsigned char, 8192> buf_storage_{};  // holds Buffers (checked by static_assert in .cpp)
  Buffers* buf_ = nullptr;
};

}  // namespace wbl::hal::socketcan
