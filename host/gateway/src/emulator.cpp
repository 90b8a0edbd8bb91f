#include "wbl/gateway/emulator.hpp"

#include "wbl/rt/loop_runner.hpp"
#include "wbl/rt/posix_rt.hpp"

#include <time.h>

#include <cmath>
#include <cstdio>

#include "wbl/gateway/link_text.hpp"

namespace wbl::gateway {

namespace p = protocol;

namespace {
std::int64_t mono_ns() {
  struct timespec ts {};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
}  // namespace

void EmulatorConfig::apply_scenario(const sim::Scenario& s) {
  sim.base_start = s.base_start;
  sim.object_start = s.object_start;
  sim.arm_lag_s = s.arm_lag;
  sim.arm_model = s.dynamic_arm ? sim::ArmModel::kDynamic : sim::ArmModel::kKinematic;
  if (s.payload >= 0.0) sim.arm_dynamics.payload.mass = s.payload;
  if (s.obstacles_given) sim.obstacles = s.obstacles;  // the scenario's world (else the paper's lab)
  has_place = s.has_place;
  place = s.place;
  place_via = s.place_via;
  moves = s.moves;
  duration_s = s.duration;
}

bool EmulatorSummary::write(const std::string& path) const {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "t_end = %.6f\nsteps = %llu\n", t_end, static_cast<unsigned long long>(steps));
  std::fprintf(f, "base_pose = %.9f %.9f %.9f\n", base_pose[0], base_pose[1], base_pose[2]);
  std::fprintf(f, "ee_position = %.9f %.9f %.9f\n", ee_position[0], ee_position[1], ee_position[2]);
  std::fprintf(f, "object_position = %.9f %.9f %.9f\n", object.position[0], object.position[1], object.position[2]);
  std::fprintf(f, "object_grasped = %d\nobject_placed = %d\n", object.grasped ? 1 : 0, object.placed ? 1 : 0);
  std::fprintf(f, "grasp_time = %.6f\nrelease_time = %.6f\n", object.grasp_time, object.release_time);
  std::fprintf(f, "grasp_ee_velocity = %.6f %.6f %.6f\n", object.grasp_ee_velocity[0], object.grasp_ee_velocity[1],
               object.grasp_ee_velocity[2]);
  std::fprintf(f, "min_object_distance_to_place = %.6f\n", min_object_distance_to_place);
  std::fprintf(f, "mode = %d\nlatch_reason = %u\nlatch_reasons = %s\n", static_cast<int>(mode), latch_reason,
               describe_latch_reasons(latch_reason).c_str());
  std::fprintf(f, "arm_cmds = %u\nbase_cmds = %u\nstops = %u\nclears = %u\ncorrupt = %u\nunknown = %u\n",
               gateway.arm_cmds, gateway.base_cmds, gateway.stops, gateway.clears, gateway.corrupt, gateway.unknown);
  std::fprintf(f, "repeated = %u\nlost = %u\nimplausible = %u\nconflicting = %u\n", gateway.repeated, gateway.lost,
               gateway.implausible, gateway.conflicting);
  if (!implausible.empty()) std::fprintf(f, "first_implausible = %s\n", implausible.c_str());
  std::fprintf(f, "frames_sent = %llu\nframes_received = %llu\ntx_errors = %llu\n",
               static_cast<unsigned long long>(frames_sent), static_cast<unsigned long long>(frames_received),
               static_cast<unsigned long long>(tx_errors));
  return std::fclose(f) == 0;
}

Status Emulator::configure(const EmulatorConfig& cfg) {
  cfg_ = cfg;
  Status st = sim_.configure(cfg.sim);
  if (st != Status::kOk) return st;
  if (cfg.has_place) sim_.request_place(cfg.place, cfg.place_via > 0.0 ? hal::TimeUs(std::llround(cfg.place_via * 1e6)) : 0);
  st = node_.configure(cfg.gateway);
  if (st != Status::kOk) return st;
  node_.reset(0);
  next_move_ = 0;
  steps_ = sent_ = received_ = tx_errors_ = 0;
  got_any_ = false;
  min_place_dist_ = 1e9;
  return Status::kOk;
}

void Emulator::send(const p::CanFrame& f) {
  if (bus_.send(f) == Status::kOk) {
    ++sent_;
  } else {
    ++tx_errors_;
  }
}

bool Emulator::drain(hal::TimeUs now) {
  bool stepped_cmd = false;
  for (int batch = 0; batch < 64; ++batch) {
    std::size_t n = 0;
    if (bus_.receive(rx_, sizeof(rx_) / sizeof(rx_[0]), n) != Status::kOk) break;
    for (std::size_t i = 0; i < n; ++i) {
      ++received_;
      got_any_ = true;
      const p::CanFrame& f = rx_[i].frame;
      if ((f.flags & p::frame_flag::kError) != 0) continue;  // the gateway's own bus diagnostics are out of scope
      const Status st = node_.on_frame(f, now);
      if (st == Status::kOk && f.id == p::msg_id::kArmCmd) stepped_cmd = true;
    }
    if (n < sizeof(rx_) / sizeof(rx_[0])) break;
  }
  return stepped_cmd;
}

void Emulator::scenario_events() {
  // The human moves the object at the scenario times (the same moves the controller's scenario reacts to).
  const double t = sim_.time_s();
  while (next_move_ < cfg_.moves.size() && cfg_.moves[next_move_].t <= t + 0.5e-6 * double(cfg_.sim.step_us)) {
    const sim::ScenarioMove& m = cfg_.moves[next_move_];
    sim_.move_object(m.position, m.intent, m.t_via > 0.0 ? hal::TimeUs(std::llround(m.t_via * 1e6)) : 0);
    ++next_move_;
  }
}

void Emulator::step_plant(hal::TimeUs now) {
  node_.step(now, out_);
  (void)sim_.base_io().write(out_.base);
  (void)sim_.arm_io().write(out_.arm);
  scenario_events();
  sim_.step();
  ++steps_;
  const Vec3& o = sim_.object().position;
  const double d = std::hypot(o[0] - cfg_.place[0], o[1] - cfg_.place[1]);
  if (sim_.object().placed && d < min_place_dist_) min_place_dist_ = d;
}

void Emulator::send_states(hal::TimeUs now, bool force) {
  p::CanFrame f{};
  // Odometry first: a lock-step controller waits for ARM_STATE, by then the odometry of the same step is there.
  if (node_.base_odom_due(now) || force) {
    hal::BaseState bs{};
    (void)sim_.base_io().read(bs);
    if (node_.make_base_odom(bs, f) == Status::kOk) send(f);
  }
  if (node_.arm_state_due(now) || force) {
    hal::ArmState as{};
    (void)sim_.arm_io().read(as);
    if (node_.make_arm_state(as, f) == Status::kOk) send(f);
  }
  if (node_.heartbeat_due(now) && node_.make_heartbeat(f) == Status::kOk) send(f);
}

void Emulator::send_state_now() { send_states(sim_.clock().now_us(), true); }

bool Emulator::lockstep_cycle(std::uint32_t wait_us) {
  hal::TimeUs now = sim_.clock().now_us();
  bool step = drain(now);
  if (!step && bus_.wait_readable(wait_us) == Status::kOk) step = drain(now);
  if (!step) return false;
  step_plant(now);
  send_states(sim_.clock().now_us(), false);
  return true;
}

Status Emulator::run(const volatile std::sig_atomic_t* stop) {
  const hal::TimeUs step_us = cfg_.sim.step_us;
  const auto done = [&]() {
    return (stop != nullptr && *stop != 0) || (cfg_.duration_s > 0.0 && sim_.time_s() >= cfg_.duration_s - 1e-9);
  };
  const std::int64_t idle_ns = static_cast<std::int64_t>(cfg_.idle_exit_s * 1e9);
  std::int64_t last_rx_wall = mono_ns();
  if (cfg_.lockstep) {
    send_states(sim_.clock().now_us(), true);
    std::int64_t last_send_wall = mono_ns();
    while (!done()) {
      const hal::TimeUs now = sim_.clock().now_us();
      const std::uint64_t before = received_;
      const bool step = drain(now);
      if (received_ != before) last_rx_wall = mono_ns();
      if (step) {
        step_plant(now);
        send_states(sim_.clock().now_us(), false);
        last_send_wall = mono_ns();
        continue;
      }
      const std::int64_t wall = mono_ns();
      if (got_any_ && idle_ns > 0 && wall - last_rx_wall > idle_ns) break;
      if (wall - last_send_wall > static_cast<std::int64_t>(cfg_.resend_wall_ms) * 1'000'000) {
        send_states(now, true);  // nobody is commanding: keep the (same-time) state visible
        last_send_wall = wall;
      }
      (void)bus_.wait_readable(static_cast<std::uint32_t>(cfg_.resend_wall_ms) * 1000u);
    }
    return Status::kOk;
  }
  // Real time: 1 kHz on the project's loop runner (absolute deadlines on CLOCK_MONOTONIC; late cycles are skipped,
  // never burst): the same pacing as the controller's loop.
  struct Body final : rt::TickBody {
    Emulator* emu;
    const volatile std::sig_atomic_t* stop;
    std::int64_t idle_ns;
    std::int64_t last_rx_wall;
    rt::TickAction tick(const rt::TickInfo& info) noexcept override {
      const auto now = static_cast<hal::TimeUs>(info.slot) * emu->cfg_.sim.step_us;
      const std::uint64_t before = emu->received_;
      (void)emu->drain(now);
      if (emu->received_ != before) last_rx_wall = info.wake;
      emu->step_plant(now);
      emu->send_states(now, false);
      const bool idle = emu->got_any_ && idle_ns > 0 && info.wake - last_rx_wall > idle_ns;
      const bool end = emu->cfg_.duration_s > 0.0 && emu->sim_.time_s() >= emu->cfg_.duration_s - 1e-9;
      return (stop != nullptr && *stop != 0) || idle || end ? rt::TickAction::kStop : rt::TickAction::kContinue;
    }
  } body;
  body.emu = this;
  body.stop = stop;
  body.idle_ns = idle_ns;
  rt::MonotonicClock clock;
  rt::AbsoluteSleeper sleeper;
  body.last_rx_wall = clock.now();
  rt::LoopRunner loop;
  rt::LoopConfig lc;
  lc.schedule.period = static_cast<rt::Nanos>(step_us) * rt::kNanosPerMicro;
  lc.schedule.watchdog_overruns = 0;  // the plant keeps stepping; the controller side supervises the link
  if (!ok(loop.configure(lc))) return Status::kInvalidConfig;
  (void)loop.run(clock, sleeper, body);
  return Status::kOk;
}

EmulatorSummary Emulator::summary() const {
  EmulatorSummary s{};
  s.t_end = sim_.time_s();
  s.steps = steps_;
  s.base_pose = sim_.base_pose();
  s.ee_position = sim_.ee_position();
  s.object = sim_.object();
  s.gateway = node_.stats();
  s.mode = node_.mode();
  s.latch_reason = node_.latch_reason();
  s.implausible = describe_finding(node_.implausible_kind(), node_.implausible_finding());
  s.frames_sent = sent_;
  s.frames_received = received_;
  s.tx_errors = tx_errors_;
  s.min_object_distance_to_place = min_place_dist_;
  return s;
}

}  // namespace wbl::gateway
