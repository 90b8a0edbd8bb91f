#pragma once
/// @file interfaces.hpp
/// The narrow interfaces the firmware core runs behind. Implementations: sim/ (Box2D simulator, in-process),
/// hal/socketcan (the real base and arm gateway over CAN), and test fakes. All calls are RT-safe in the
/// implementations used on the 1 kHz path: no allocation, no blocking, bounded time.
#include "wbl/hal/messages.hpp"
#include "wbl/status.hpp"

namespace wbl::hal {

/// Monotonic time source. The simulator owns time in simulation; a real clock on the robot.
class Clock {
 public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual TimeUs now_us() const noexcept = 0;
};

/// Mobile base: velocity command in, odometry out.
class BaseIo {
 public:
  virtual ~BaseIo() = default;
  /// Latest odometry. kStale/kTimeout when none arrived within the implementation's timeout.
  virtual Status read(BaseState& out) noexcept = 0;
  virtual Status write(const BaseCommand& cmd) noexcept = 0;
};

/// Arm: joint command (q*, dq*, tau) in, joint state out.
class ArmIo {
 public:
  virtual ~ArmIo() = default;
  virtual Status read(ArmState& out) noexcept = 0;
  virtual Status write(const ArmCommand& cmd) noexcept = 0;
};

/// Target input from perception (and the operator who says what to do with the object).
class TargetInput {
 public:
  virtual ~TargetInput() = default;
  /// The oldest observation not read yet (each role's sequence number increments when its target changes);
  /// kNotFound when nothing new has arrived. The skill takes at most one per control tick.
  virtual Status read(TargetObservation& out) noexcept = 0;
};

}  // namespace wbl::hal
