#include "wbl/robot/robot_run.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <thread>

#include "wbl/gateway/can_hal.hpp"
#include "wbl/kmp/kmp.hpp"
#include "wbl/rt/async_reference.hpp"
#include "wbl/rt/fake_clock.hpp"
#include "wbl/rt/posix_rt.hpp"
#include "wbl/sim/run/init_text.hpp"
#include "wbl/sim/run/row_writer.hpp"
#include "wbl/sim/run/runner.hpp"
#include "wbl/sim/scenario_perception.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::robot {
namespace {

/// A TargetInput whose source is bound after the tick is built (the person reads the tick's clock).
struct TargetPort final : hal::TargetInput {
  hal::TargetInput* source = nullptr;
  Status read(hal::TargetObservation& out) noexcept override {
    return source != nullptr ? source->read(out) : Status::kNotFound;
  }
};

}  // namespace

struct RobotRun::Impl {
  sim::Scenario scenario{};
  std::string model_path;
  RobotRunOptions options{};
  sim::run::RunSkill run_skill{};
  // The skill and its storage (the KMPs are ~25 MB: heap at setup, never in the loop).
  std::unique_ptr<kmp::Tkmp> tkmp, tkmp_b;
  std::unique_ptr<kmp::Mkmp> mkmp;
  std::unique_ptr<skill::Skill> skill;
  std::unique_ptr<rt::AsyncReactiveReference> async;
  std::atomic<bool> worker_stop{false};
  std::thread worker;
  // Time: simulated (lock-step) or CLOCK_MONOTONIC.
  rt::FakeClock sim_clock{};
  rt::MonotonicClock mono_clock{};
  rt::AbsoluteSleeper mono_sleeper{};
  std::unique_ptr<rt::HalClockAdapter> link_clock;
  // The link, the person, the tick, the loop.
  std::unique_ptr<gateway::CanHal> can;
  TargetPort target{};
  std::unique_ptr<sim::ScenarioPerception> perception;
  std::unique_ptr<rt::ControlTick> body;
  rt::LoopRunner loop{};
  hal::TimeUs start_us = 0;
  std::vector<sim::run::RunEvent> events;
  std::uint32_t object_sequence = 0;
  Vec3 object = Vec3::Zero();
  sim::run::TickRow row{};
};

RobotRun::RobotRun() : impl_(std::make_unique<Impl>()) {}

RobotRun::~RobotRun() {
  if (impl_->worker.joinable()) {
    impl_->worker_stop.store(true);
    impl_->async->wake_worker();
    impl_->worker.join();
  }
}

bool RobotRun::setup(const sim::Scenario& scenario, const model::ModelImage& model, const std::string& model_path,
                     const RobotRunOptions& options, std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  Impl& m = *impl_;
  m.scenario = scenario;
  m.model_path = model_path;
  m.options = options;
  // 1. The skill, before the link (its KMP build may take long on a loaded machine).
  if (!sim::run::make_run_skill(m.scenario, model_path, m.run_skill, error)) return false;
  m.tkmp = std::make_unique<kmp::Tkmp>();
  m.mkmp = std::make_unique<kmp::Mkmp>();
  m.skill = std::make_unique<skill::Skill>();
  skill::InitError ie;
  if (const Status st = m.skill->init(m.run_skill.config, model, *m.tkmp, *m.mkmp, &ie); !ok(st)) {
    std::string msg = sim::run::describe(ie, model_path, &m.scenario);
    return fail(msg);
  }
  if (options.async_update) {
    m.tkmp_b = std::make_unique<kmp::Tkmp>();
    m.async = std::make_unique<rt::AsyncReactiveReference>();
    if (!ok(m.tkmp_b->init(m.tkmp->config(), model.tkmp)) ||
        !ok(m.async->init(kmp::ReactiveReference::Config{}, *m.tkmp, *m.tkmp_b, *m.mkmp))) {
      return fail("asynchronous reference: T-KMP init failed");
    }
    m.skill->use_reference_port(*m.async);
  }
  // 2. The link: CLEAR, heartbeat and the first state (reading services the link while it waits).
  rt::Clock& clock = options.lockstep ? static_cast<rt::Clock&>(m.sim_clock) : m.mono_clock;
  m.link_clock = std::make_unique<rt::HalClockAdapter>(clock);
  m.can = options.transport != nullptr
              ? gateway::open_can_hal(*options.transport, options.lockstep, *m.link_clock, options.wait_state_s, error)
              : gateway::open_can_hal(options.iface, options.lockstep, *m.link_clock, options.wait_state_s, error);
  if (!m.can) return false;
  // 3. Start at the measured state, then the tick.
  skill::SkillInput in{};
  if (!ok(m.can->client->read(in.base)) || !ok(m.can->client->read(in.arm))) {
    return fail("no valid state from the gateway on " + options.iface + " (" +
                gateway::describe(*m.can) + ")");
  }
  m.start_us = m.link_clock->now_us();
  in.now = m.start_us;
  if (const Status st = m.skill->start(in); !ok(st)) return fail(std::string("skill start: ") + to_string(st));
  m.body = std::make_unique<rt::ControlTick>(m.can->client->base(), m.can->client->arm(), m.target, *m.skill, this);
  rt::ControlTickConfig tc;
  tc.start_us = m.start_us;
  if (!ok(m.body->configure(tc))) return fail("control tick configuration");
  m.perception = std::make_unique<sim::ScenarioPerception>(m.scenario, m.body->tick_clock(), m.start_us);
  m.target.source = m.perception.get();
  rt::LoopConfig lc;
  lc.max_ticks = static_cast<std::int64_t>(std::llround(m.scenario.duration / kControlPeriodS));
  if (!ok(m.loop.configure(lc))) return fail("loop configuration");
  log_.clear();
  if (options.keep_log) log_.reserve_in_memory(static_cast<std::size_t>(lc.max_ticks));  // no file I/O here
  hash_ = sim::run::LogHash{};
  m.events.clear();
  m.events.reserve(m.scenario.moves.size() + 4);
  if (m.async) {
    m.worker = std::thread([&m] { m.async->run_worker(m.worker_stop); });
  }
  return true;
}

rt::RunExit RobotRun::run() {
  Impl& m = *impl_;
  rt::Clock& clock = m.options.lockstep ? static_cast<rt::Clock&>(m.sim_clock) : m.mono_clock;
  rt::Sleeper& sleeper = m.options.lockstep ? static_cast<rt::Sleeper&>(m.sim_clock) : m.mono_sleeper;
  const rt::RunExit exit = m.loop.run(clock, sleeper, *m.body);
  (void)m.can->client->request_stop();  // end of the run: the gateway stops the base and holds the arm
  return exit;
}

void RobotRun::request_stop() noexcept { impl_->loop.request_stop(); }

void RobotRun::on_tick(const rt::TickInfo&, const skill::SkillInput& in, const skill::SkillOutput& out) noexcept {
  Impl& m = *impl_;
  const double t = static_cast<double>(in.now - m.start_us) * 1e-6;
  if (in.have_target && in.target.role == static_cast<std::uint8_t>(hal::TargetRole::kObject)) {
    m.object = Vec3(in.target.x, in.target.y, in.target.z);
    m.object_sequence = in.target.sequence;
  }
  if (out.goal_event && m.events.size() < m.events.capacity()) m.events.push_back(sim::run::run_event(t, out, m.run_skill.config.time_rate));
  const sim::run::PlantView view =
      sim::run::measured_view(m.run_skill.config.mount, in, m.object, m.object_sequence, out.holding);
  sim::run::fill_row(m.row, t, m.run_skill.config.mount, in, out, view);
  bool touching = false;
  for (int b = 0; b < m.run_skill.config.obstacles.count; ++b) {
    touching = touching || sim::footprint_overlaps(view.base_pose, m.run_skill.config.footprint,
                                                   m.run_skill.config.obstacles.boxes[static_cast<std::size_t>(b)]);
  }
  m.row[sim::run::k_touching] = touching ? 1.0 : 0.0;
  hash_.add(m.row);
  if (m.options.keep_log) (void)log_.push(m.row);  // refused past the reserved rows
}

sim::run::RunRecord RobotRun::record() const {
  const Impl& m = *impl_;
  sim::run::RunRecord r;
  r.scenario = &m.scenario;
  r.model_path = m.model_path;
  r.skill_file = m.run_skill.file;
  r.world = "CAN " + m.options.iface + (m.options.lockstep ? " (lock-step)" : " (real time)");
  r.config = m.run_skill.config;
  r.task = m.skill->task();
  r.overrides = m.run_skill.overrides;
  r.log = &log_;
  r.log_hash = hash_.hex();
  r.events = m.events;
  r.counters = m.skill->counters();
  r.ticks = static_cast<std::size_t>(m.body->stats().ticks);
  r.plant_known = false;
  return r;
}

const rt::RunStats& RobotRun::loop_stats() const noexcept { return impl_->loop.stats(); }
const rt::ControlTickStats& RobotRun::tick_stats() const noexcept { return impl_->body->stats(); }
std::string RobotRun::link_summary() const { return gateway::describe(*impl_->can); }
std::uint16_t RobotRun::link_faults() const noexcept { return impl_->can->client->faults(); }
const hal::socketcan::GatewayClient& RobotRun::client() const noexcept { return *impl_->can->client; }

}  // namespace wbl::robot
