#pragma once
/// @file reference_port.hpp
/// What the skill needs from the reactive reference (paper Algorithm 1): start it at the robot's state, adopt a
/// finished update, sample xi(tau), request an update. The skill decides WHEN an update happens (Skill::update(),
/// anchored at the next tick's reference time); the port decides only WHERE it is computed:
///  - InlineReference (below): ReactiveReference::set_goal inside the call, the default in simulation and on the
///    robot;
///  - a worker-thread implementation on the robot PC (host/rt AsyncReactiveReference): the call queues the update
///    and begin_tick() switches to it at its anchor tick (lock-free hand-off).
/// Either way the same ticks see the same reference when the worker keeps up, so simulation and robot agree.
#include "wbl/kmp/reactive_reference.hpp"
#include "wbl/reference_sample.hpp"
#include "wbl/status.hpp"

namespace wbl::skill {

class ReferencePort {
 public:
  virtual ~ReferencePort() = default;
  /// KMP "new initial point": the reference starts at the robot's actual EE position and base pose at tau0
  /// (ReactiveReference::start). Removes every goal. Not for the control tick (before the loop).
  [[nodiscard]] virtual Status start(double tau0, const Vec3& ee0, const BaseVec& base0) noexcept = 0;
  /// Start of a tick at reference time tau [s]: adopt a finished update whose anchor time has come.
  /// True if the reference changed at this tick.
  virtual bool begin_tick(double tau) noexcept = 0;
  /// xi(tau) of the reference in force; the EE velocity is d p / d tau.
  [[nodiscard]] virtual Status sample(double tau, ReferenceSample& out) const noexcept = 0;
  /// Algorithm 1 steps 1-5 for `goal`, continuity anchor at tau_anchor [s] (the reference time at which the new
  /// reference takes over). Synchronous ports: done on return (kOk = applied, *result filled). Asynchronous: queued
  /// (kOk = accepted; the outcome is reported by the implementation).
  [[nodiscard]] virtual Status update(double tau_anchor, const kmp::Goal& goal, kmp::GoalResult* result) noexcept = 0;
  /// True if update() completes before it returns.
  [[nodiscard]] virtual bool synchronous() const noexcept = 0;
  /// True if no requested update is still outstanding (every request applied or rejected, and the reference in
  /// force is the newest): a follow-up update requested now cannot supersede one the skill still counts on.
  [[nodiscard]] virtual bool idle() const noexcept = 0;
};

/// set_goal() inside the call.
class InlineReference final : public ReferencePort {
 public:
  explicit InlineReference(kmp::ReactiveReference& r) noexcept : ref_(r) {}
  [[nodiscard]] Status start(double tau0, const Vec3& ee0, const BaseVec& base0) noexcept override {
    return ref_.start(tau0, ee0, base0);
  }
  bool begin_tick(double) noexcept override { return false; }
  [[nodiscard]] Status sample(double tau, ReferenceSample& out) const noexcept override {
    return ref_.sample(tau, out);
  }
  [[nodiscard]] Status update(double tau_anchor, const kmp::Goal& goal, kmp::GoalResult* result) noexcept override {
    return ref_.set_goal(tau_anchor, goal, result);
  }
  [[nodiscard]] bool synchronous() const noexcept override { return true; }
  [[nodiscard]] bool idle() const noexcept override { return true; }

 private:
  kmp::ReactiveReference& ref_;
};

}  // namespace wbl::skill
