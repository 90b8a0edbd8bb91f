#include <array>
#include <atomic>
#include <thread>

#include "tick_source.hpp"
#include "wbl/rt/async_reference.hpp"
#include "wbl/rt/control_tick.hpp"
#include "wbl/rt/synthetic_task.hpp"
#include "wbl/skill/skill.hpp"

namespace wbl::rt::budget {
namespace {

// ~20 MB each: static storage (the production code does the same).
kmp::Tkmp g_tkmp;
kmp::Tkmp g_tkmp_b;  // the async reference's second instance
kmp::Mkmp g_mkmp;
model::ModelImage g_image;
skill::Skill g_skill;

class SyntheticSource final : public TickSource {
 public:
  SyntheticSource(long ticks, bool async) : ticks_(static_cast<std::size_t>(ticks)), async_(async) {}

  bool init(std::string* error) {
    synthetic::make_model_image(g_image);
    if (!ok(g_skill.init(synthetic::skill_config(), g_image, g_tkmp, g_mkmp))) {
      *error = "synthetic skill init failed";
      return false;
    }
    if (async_) {
      if (!ok(g_tkmp_b.init(g_tkmp.config(), g_image.tkmp)) ||
          !ok(async_ref_.init(kmp::ReactiveReference::Config{}, g_tkmp, g_tkmp_b, g_mkmp))) {
        *error = "synthetic async reference init failed";
        return false;
      }
      g_skill.use_reference_port(async_ref_);
    }
    skill::SkillInput in{};
    in.base = plant_.base_state;
    in.arm = plant_.arm_state;
    if (!ok(g_skill.start(in))) {
      *error = "synthetic skill start failed";
      return false;
    }
    body_ = std::make_unique<ControlTick>(plant_.base(), plant_.arm(), target_, g_skill);
    if (!ok(body_->configure(ControlTickConfig{}))) {
      *error = "ControlTick configure failed";
      return false;
    }
    return true;
  }

  std::string name() const override { return async_ ? "synthetic (async update)" : "synthetic (inline update)"; }
  std::size_t tick_count() const override { return ticks_; }
  std::size_t index() const override { return k_; }
  bool done() const override { return k_ >= ticks_; }
  void control_tick() override {
    TickInfo info;
    info.index = info.slot = static_cast<std::int64_t>(k_);
    info.period = kNanosPerMilli;
    info.release = info.wake = static_cast<Nanos>(k_ + 1) * kNanosPerMilli;
    body_->tick(info);
  }
  void after_tick() override {
    // The worker thread, deterministically: it finishes within the period (measured separately: wbl bench).
    if (async_ && !worker_.joinable()) {
      while (async_ref_.worker_poll()) {
      }
    }
    plant_.step(1e-3);
    static constexpr std::array<std::size_t, 3> kMoveTicks{2000, 8000, 14000};
    static const std::array<Vec3, 3> kTargets{Vec3(2.2, 0.9, 0.85), Vec3(2.4, 0.7, 0.9), Vec3(2.6, 0.8, 0.88)};
    for (std::size_t i = 0; i < kMoveTicks.size(); ++i) {
      if (k_ == kMoveTicks[i]) target_.move(kTargets[i], plant_.now_us, kViaTimeUs);
    }
    ++k_;
  }
  void start_worker_thread() override {
    if (async_ && !worker_.joinable()) worker_ = std::thread([this] { async_ref_.run_worker(stop_); });
  }
  ~SyntheticSource() override {
    if (worker_.joinable()) {
      stop_.store(true);
      async_ref_.wake_worker();
      worker_.join();
    }
  }
  bool last_was_update() const override {
    return body_->last_output().goal_event && body_->last_output().event.changed;
  }
  int last_hqp_iterations() const override { return body_->last_output().control.hqp_iterations; }
  int hqp_iteration_bound() const override { return g_skill.controller().config().hqp.max_iterations; }

 private:
  std::size_t ticks_;
  bool async_;
  std::size_t k_ = 0;
  static constexpr hal::TimeUs kViaTimeUs = 20'000'000;  // every move: reach by t = 20 s
  AsyncReactiveReference async_ref_{};
  synthetic::Plant plant_{};
  synthetic::ScriptedTarget target_{};
  std::unique_ptr<ControlTick> body_;
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace

kmp::Tkmp& synthetic_tkmp() noexcept { return g_tkmp; }
const kmp::Mkmp& synthetic_mkmp() noexcept { return g_mkmp; }

std::unique_ptr<TickSource> make_synthetic_source(long ticks, bool async, std::string* error) {
  auto s = std::make_unique<SyntheticSource>(ticks, async);
  if (!s->init(error)) return nullptr;
  return s;
}

}  // namespace wbl::rt::budget
