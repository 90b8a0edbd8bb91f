#pragma once
/// @file scenario_perception.hpp
/// The scenario's person as perception reports it, for a controller that does not run the simulator in-process
/// (the robot runner against the gateway emulator, whose plant moves the object at the same times): the object at
/// the start, the place request, then every move at its time. The observations are exactly those the simulator's
/// own perception queues (Simulator::move_object / request_place), in the same order, so the skill sees the same
/// inputs in both worlds. Times on `clock` relative to `start` (the run's t = 0).
#include "wbl/hal/interfaces.hpp"
#include "wbl/sim/observation_queue.hpp"
#include "wbl/sim/scenario.hpp"

namespace wbl::sim {

class ScenarioPerception final : public hal::TargetInput {
 public:
  ScenarioPerception(const Scenario& scenario, const hal::Clock& clock, hal::TimeUs start) noexcept;
  /// Queues the moves due at the clock's time, then returns the oldest unread observation (kNotFound if none).
  Status read(hal::TargetObservation& out) noexcept override;

 private:
  const Scenario& scenario_;
  const hal::Clock& clock_;
  hal::TimeUs start_;
  std::size_t next_move_ = 0;
  std::uint32_t sequence_ = 0;
  ObservationQueue queue_{};
};

}  // namespace wbl::sim
