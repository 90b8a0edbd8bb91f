#include "wbl/sim/scenario_perception.hpp"

#include <cmath>

namespace wbl::sim {
namespace {
hal::TimeUs us(double t) { return static_cast<hal::TimeUs>(std::llround(t * 1e6)); }
}  // namespace

ScenarioPerception::ScenarioPerception(const Scenario& scenario, const hal::Clock& clock, hal::TimeUs start) noexcept
    : scenario_(scenario), clock_(clock), start_(start) {
  const Vec3& o = scenario.object_start;
  queue_.push(make_observation(hal::TargetRole::kObject, ++sequence_, start, o[0], o[1], o[2],
                               hal::TargetIntent::kDefault, 0));
  if (scenario.has_place) {
    const Vec3& p = scenario.place;
    queue_.push(make_observation(hal::TargetRole::kPlace, 1, start, p[0], p[1], p[2], hal::TargetIntent::kDefault,
                                 scenario.place_via > 0.0 ? start + us(scenario.place_via) : 0));
  }
}

Status ScenarioPerception::read(hal::TargetObservation& out) noexcept {
  const hal::TimeUs now = clock_.now_us();
  const hal::TimeUs t = now > start_ ? now - start_ : 0;
  // The same "due" rule as the simulator's runner: a move at t_m is seen by the first tick at t >= t_m - half a tick.
  while (next_move_ < scenario_.moves.size() && us(scenario_.moves[next_move_].t) <= t + 500) {
    const ScenarioMove& m = scenario_.moves[next_move_++];
    queue_.push(make_observation(hal::TargetRole::kObject, ++sequence_, now, m.position[0], m.position[1],
                                 m.position[2], m.intent, m.t_via > 0.0 ? start_ + us(m.t_via) : 0));
  }
  return queue_.pop(out) ? Status::kOk : Status::kNotFound;
}

}  // namespace wbl::sim
