#pragma once
/// @file observation_queue.hpp
/// A fixed-capacity FIFO of target observations: what perception has reported and the skill has not read yet
/// (hal::TargetInput reads the oldest first). When full, the oldest is dropped and counted: a person faster than
/// the control rate loses the intermediate positions, never the latest.
#include <array>
#include <cstdint>

#include "wbl/hal/messages.hpp"

namespace wbl::sim {

class ObservationQueue {
 public:
  static constexpr int kCapacity = 16;

  void clear() noexcept { head_ = count_ = 0; dropped_ = 0; }
  void push(const hal::TargetObservation& obs) noexcept {
    if (count_ == kCapacity) {
      head_ = (head_ + 1) % kCapacity;
      --count_;
      ++dropped_;
    }
    items_[static_cast<std::size_t>((head_ + count_) % kCapacity)] = obs;
    ++count_;
  }
  /// The oldest observation; false if empty.
  bool pop(hal::TargetObservation& out) noexcept {
    if (count_ == 0) return false;
    out = items_[static_cast<std::size_t>(head_)];
    head_ = (head_ + 1) % kCapacity;
    --count_;
    return true;
  }
  [[nodiscard]] int size() const noexcept { return count_; }
  [[nodiscard]] std::uint32_t dropped() const noexcept { return dropped_; }

 private:
  std::array<hal::TargetObservation, kCapacity> items_{};
  int head_ = 0, count_ = 0;
  std::uint32_t dropped_ = 0;
};

/// The observation of an object moved to p by the person (role kObject) or of a place request (role kPlace).
[[nodiscard]] inline hal::TargetObservation make_observation(hal::TargetRole role, std::uint32_t sequence,
                                                             hal::TimeUs now, double x, double y, double z,
                                                             hal::TargetIntent intent, hal::TimeUs via_time) noexcept {
  hal::TargetObservation o{};
  o.timestamp = now;
  o.sequence = sequence;
  o.x = x;
  o.y = y;
  o.z = z;
  o.valid = 1;
  o.role = static_cast<std::uint8_t>(role);
  o.intent = static_cast<std::uint8_t>(intent);
  o.via_time = via_time;
  return o;
}

}  // namespace wbl::sim
