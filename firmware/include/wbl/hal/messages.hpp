#pragma once
/// @file messages.hpp
/// Typed POD messages between the firmware core and the outside world (simulator, SocketCAN gateway, perception).
/// Every message is trivially copyable (it may be memcpy'd, queued lock-free or put on a wire) and carries the time
/// its content refers to. Units and frames are in each field's comment.
///
/// Frames:
///   W (world)  : fixed, z up; the demonstrations, tables and targets are expressed in W.
///   B (base)   : mobile-base frame, origin at the base centre on the floor, x forward, z up.
///   R (arm)    : Panda link0 frame, at (mount_x, 0, mount_z) in B (paper §3.2.1: mount_x = 0.3875 m).
/// Time: microseconds on the robot's monotonic clock (hal::Clock), never wall-clock time.
#include <array>
#include <cstdint>
#include <type_traits>

#include "wbl/config.hpp"

namespace wbl::hal {

using TimeUs = std::uint64_t;  ///< [us] monotonic (hal::Clock)
using ArmArray = std::array<double, kArmDof>;

/// Velocity command to the holonomic base. The base controller applies its own shaping (speed/acceleration limits).
struct BaseCommand {
  TimeUs timestamp;   ///< [us] when the command was computed
  double vx;          ///< [m/s] forward velocity, frame B
  double vy;          ///< [m/s] lateral velocity, frame B
  double wz;          ///< [rad/s] yaw rate
  std::uint8_t stop;  ///< 1 = stop now (zero velocity, no ramp), overrides vx/vy/wz
};

/// Base odometry.
struct BaseState {
  TimeUs timestamp;    ///< [us] time of the measurement (timestamp_sample in PX4 terms)
  double x, y, yaw;    ///< [m, m, rad] pose of B in W (yaw unwrapped, continuous)
  double vx, vy, wz;   ///< [m/s, m/s, rad/s] measured twist, frame B
  std::uint8_t valid;  ///< 0 = no odometry (not started, fault); content must not be used
};

/// Arm joint command for the joint impedance law (paper eq. 8), evaluated by the arm side at 1 kHz.
struct ArmCommand {
  TimeUs timestamp;      ///< [us]
  ArmArray q;            ///< [rad] desired joint positions q_a*
  ArmArray dq;           ///< [rad/s] desired joint velocities dq_a*
  ArmArray tau;          ///< [Nm] commanded joint torques (impedance + gravity), link-side
  std::uint8_t hold;     ///< 1 = hold the current position (safe state), ignore q/dq/tau
  std::uint8_t gripper;  ///< 1 = close the gripper (grasp), 0 = open it; applied on change (the Franka Hand)
};

/// Arm joint state.
struct ArmState {
  TimeUs timestamp;    ///< [us] time of the measurement
  ArmArray q;          ///< [rad]
  ArmArray dq;         ///< [rad/s]
  ArmArray tau;        ///< [Nm] measured link-side torques
  std::uint8_t valid;  ///< 0 = no state
};

/// What a target observation is about (TargetObservation::role).
enum class TargetRole : std::uint8_t {
  kObject = 0,  ///< the object to reach or pick (the bottle in the paper, tracked by OptiTrack)
  kPlace = 1,   ///< where the held object is to be put down (the paper's point B)
};

/// What the person wants done with an object target (TargetObservation::intent).
enum class TargetIntent : std::uint8_t {
  kDefault = 0,  ///< the skill decides: pick if it is a pick-and-place skill and holds nothing, else reach
  kReach = 1,    ///< go there, do not grasp (the paper's first move in §3.3.2, every move in §3.3.3)
  kPick = 2,     ///< grasp it there with the demonstrated contact velocity
};

/// A task target as perception (and the operator) report it: the object, or the place point.
struct TargetObservation {
  TimeUs timestamp;        ///< [us] time of the observation
  std::uint32_t sequence;  ///< increments each time this role's target changes (a new goal for Algorithm 1)
  double x, y, z;          ///< [m] position of the object's reference point (grasp height), frame W
  std::uint8_t valid;      ///< 0 = not tracked
  std::uint8_t role;       ///< TargetRole
  std::uint8_t intent;     ///< TargetIntent (kObject only)
  TimeUs via_time;         ///< [us] requested arrival on the same clock as timestamp; 0 = the skill chooses
};

static_assert(std::is_trivially_copyable_v<BaseCommand> && std::is_standard_layout_v<BaseCommand>);
static_assert(std::is_trivially_copyable_v<BaseState> && std::is_standard_layout_v<BaseState>);
static_assert(std::is_trivially_copyable_v<ArmCommand> && std::is_standard_layout_v<ArmCommand>);
static_assert(std::is_trivially_copyable_v<ArmState> && std::is_standard_layout_v<ArmState>);
static_assert(std::is_trivially_copyable_v<TargetObservation> && std::is_standard_layout_v<TargetObservation>);

}  // namespace wbl::hal
