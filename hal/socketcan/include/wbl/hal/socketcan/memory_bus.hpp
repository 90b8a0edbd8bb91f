#pragma once
/// @file memory_bus.hpp
/// An in-process CAN bus for socket-free tests (the Lely CANopen VirtualCanController idea): every frame one
/// endpoint sends is queued at every other endpoint (no loopback to the sender), in order, in fixed rings.
#include <array>
#include <cstddef>
#include <cstdint>

#include "wbl/hal/socketcan/can_transport.hpp"

namespace wbl::hal::socketcan {

class MemoryBus;

class MemoryEndpoint final : public CanTransport {
 public:
  static constexpr std::size_t kQueue = 512;
  [[nodiscard]] Status send(const protocol::CanFrame& f) noexcept override;
  [[nodiscard]] Status receive(RxFrame* out, std::size_t cap, std::size_t& n) noexcept override;
  [[nodiscard]] Status wait_readable(std::uint32_t timeout_us) noexcept override {
    (void)timeout_us;
    return count_ > 0 ? Status::kOk : Status::kTimeout;
  }
  [[nodiscard]] const TransportStats& stats() const noexcept override { return stats_; }
  /// Frames waiting in this endpoint's receive queue.
  [[nodiscard]] std::size_t pending() const noexcept { return count_; }
  /// Puts a frame into this endpoint's receive queue as if it came from the bus (fault injection).
  void inject(const protocol::CanFrame& f) noexcept;
  void clear() noexcept { head_ = count_ = 0; }

 private:
  friend class MemoryBus;
  MemoryBus* bus_ = nullptr;
  std::array<RxFrame, kQueue> q_{};
  std::size_t head_ = 0, count_ = 0;
  TransportStats stats_{};
};

class MemoryBus {
 public:
  static constexpr std::size_t kEndpoints = 4;
  MemoryBus() noexcept {
    for (auto& e : ep_) e.bus_ = this;
  }
  MemoryBus(const MemoryBus&) = delete;
  MemoryBus& operator=(const MemoryBus&) = delete;
  [[nodiscard]] MemoryEndpoint& endpoint(std::size_t i) noexcept { return ep_[i]; }
  /// Delivers `f` to every endpoint but `from`.
  void deliver(const MemoryEndpoint* from, const protocol::CanFrame& f) noexcept {
    for (auto& e : ep_) {
      if (&e != from) e.inject(f);
    }
  }

 private:
  std::array<MemoryEndpoint, kEndpoints> ep_{};
};

inline Status MemoryEndpoint::send(const protocol::CanFrame& f) noexcept {
  ++stats_.tx_frames;
  bus_->deliver(this, f);
  return Status::kOk;
}

inline void MemoryEndpoint::inject(const protocol::CanFrame& f) noexcept {
  if (count_ == kQueue) {
    ++stats_.rx_dropped;  // like a full kernel socket queue
    return;
  }
  q_[(head_ + count_) % kQueue].frame = f;
  ++count_;
}

inline Status MemoryEndpoint::receive(RxFrame* out, std::size_t cap, std::size_t& n) noexcept {
  n = 0;
  while (n < cap && count_ > 0) {
    out[n] = q_[head_];
    if ((out[n].frame.flags & protocol::frame_flag::kError) != 0) {
      ++stats_.rx_error_frames;
    } else {
      ++stats_.rx_frames;
    }
    head_ = (head_ + 1) % kQueue;
    --count_;
    ++n;
  }
  return Status::kOk;
}

}  // namespace wbl::hal::socketcan
