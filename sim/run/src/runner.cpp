#include "wbl/sim/run/runner.hpp"

#include "wbl/sim/run/init_text.hpp"
#include "wbl/sim/run/row_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace wbl::sim::run {
namespace {

hal::TimeUs to_us(double t) { return static_cast<hal::TimeUs>(std::llround(t * 1e6)); }

}  // namespace

bool make_run_skill(const Scenario& scenario, const std::string& model_path, RunSkill& out, std::string* error) {
  skill::SkillConfig base{};
  if (!scenario.skill.empty()) {
    if (!load_skill(scenario.skill, base, error)) return false;
    out.file = scenario.skill;
  } else {
    if (!load_model_skill(model_path, base, &out.file, error)) return false;
    if (out.file.empty()) out.file = "built-in defaults";
  }
  out.config = base;
  if (!apply_overrides(scenario, out.config, error)) return false;
  if (!check_world(scenario, out.config, error)) return false;
  out.overrides = describe_differences(out.config, base);
  return true;
}

Runner::Runner() = default;
Runner::~Runner() = default;

bool Runner::setup(const Scenario& scenario, const model::ModelImage& model, const std::string& model_path,
                   const RunOptions& options, std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    return false;
  };
  scenario_ = scenario;
  options_ = options;
  model_path_ = model_path;
  tick_ = 0;
  next_move_ = 0;
  last_object_sequence_ = 0;
  last_move_index_ = -1;
  log_.clear();
  hash_ = LogHash{};
  events_.clear();

  RunSkill rs;
  if (!make_run_skill(scenario, model_path, rs, error)) return false;
  skill_config_ = rs.config;
  overrides_ = rs.overrides;
  skill_file_ = rs.file;

  // The plant and the world: the same robot geometry and obstacle map as the skill's.
  SimConfig cfg = SimConfig::defaults();
  cfg.step_us = options.step_us;
  cfg.base_start = scenario.base_start;
  cfg.object_start = scenario.object_start;
  cfg.arm_lag_s = scenario.arm_lag;
  cfg.arm_model = scenario.dynamic_arm ? ArmModel::kDynamic : ArmModel::kKinematic;
  if (scenario.payload >= 0.0) cfg.arm_dynamics.payload.mass = scenario.payload;
  cfg.mount = skill_config_.mount;
  cfg.base_length = skill_config_.footprint.length;
  cfg.base_width = skill_config_.footprint.width;
  cfg.obstacles = skill_config_.obstacles;
  if (const Status st = sim_.configure(cfg); !ok(st)) {
    const char* field = "?";
    (void)cfg.validate(&field);
    return fail(scenario.file + ": simulator configuration: " + to_string(st) + ", field " + field);
  }

  // The skill (firmware): KMPs built from the model with the configured kernels.
  if (!tkmp_) tkmp_ = std::make_unique<kmp::Tkmp>();
  if (!mkmp_) mkmp_ = std::make_unique<kmp::Mkmp>();
  if (!skill_) skill_ = std::make_unique<skill::Skill>();
  skill::InitError ie;
  if (const Status st = skill_->init(skill_config_, model, *tkmp_, *mkmp_, &ie); !ok(st)) {
    std::string msg = describe(ie, model_path, &scenario);
    return fail(msg);
  }
  skill::SkillInput in{};
  in.now = sim_.clock().now_us();
  if (!ok(sim_.base_io().read(in.base)) || !ok(sim_.arm_io().read(in.arm))) return fail("HAL read: I/O error");
  if (const Status st = skill_->start(in); !ok(st)) return fail(std::string("skill start: ") + to_string(st));

  // The person's place request comes first (it is known before the task starts).
  if (scenario.has_place) sim_.request_place(scenario.place, scenario.place_via > 0.0 ? to_us(scenario.place_via) : 0);
  const double dt = double(options.step_us) * 1e-6;
  n_ticks_ = static_cast<std::size_t>(std::llround(scenario.duration / dt));
  if (options.keep_log) log_.reserve(n_ticks_);
  events_.reserve(scenario.moves.size() + 4);  // start object, place, every move: no allocation during the run
  return true;
}

void Runner::tick() noexcept {
  if (done()) return;
  const double t = sim_.time_s();
  // The person: moves the object at the scenario's times (perception reports it from this tick on).
  const double half_step = 0.5e-6 * double(options_.step_us);
  while (next_move_ < scenario_.moves.size() && scenario_.moves[next_move_].t <= t + half_step) {
    const ScenarioMove& m = scenario_.moves[next_move_];
    sim_.move_object(m.position, m.intent, m.t_via > 0.0 ? to_us(m.t_via) : 0);
    ++next_move_;
  }
  skill::SkillInput& in = in_;
  in = skill::SkillInput{};
  in.now = sim_.clock().now_us();
  (void)sim_.base_io().read(in.base);
  (void)sim_.arm_io().read(in.arm);
  in.have_target = ok(sim_.target_input().read(in.target));

  (void)skill_->control(in, out_);
  (void)sim_.base_io().write(out_.base);
  (void)sim_.arm_io().write(out_.arm);
  skill_->update(in, out_);
  if (out_.goal_event) events_.push_back(run_event(t, out_, skill_config_.time_rate));
  write_row();
}

void Runner::write_row() noexcept {
  const skill::SkillInput& in = in_;
  PlantView p;
  p.ee = sim_.ee_position();
  p.ee_velocity = sim_.ee_velocity();
  p.base_pose = sim_.base_pose();
  p.base_rates = sim_.base_rates();
  p.object = sim_.object().position;
  p.grasped = sim_.object().grasped;
  p.object_sequence = sim_.object().sequence;
  const BaseTwist& sp = sim_.base_setpoint();  // shaped at the previous step (what the base is doing now)
  p.shaped_vx = sp.vx;
  p.shaped_vy = sp.vy;
  p.shaped_wz = sp.wz;
  const BaseShaperFaults& sf = sim_.shaper_faults();
  p.shaper_faults = (sf.watchdog ? 1 : 0) | (sf.speed_limited ? 2 : 0) | (sf.accel_limited ? 4 : 0);
  p.clearance = sim_.contacts().clearance;
  TickRow& r = row_;
  fill_row(r, sim_.time_s(), sim_.config().mount, in, out_, p);
  const std::uint32_t touching_before = sim_.contacts().touching_ticks;
  sim_.step();
  r[k_touching] = sim_.contacts().touching_ticks > touching_before ? 1.0 : 0.0;
  hash_.add(r);
  if (options_.keep_log) (void)log_.push(r);  // a spill failure is in log_.error() (the summary fails)
  ++tick_;
}

RunEvent run_event(double t, const skill::SkillOutput& out, double nominal_rate) noexcept {
  RunEvent ev;
  ev.t = t;
  ev.goal = out.event;
  ev.t_via = out.event.due != 0
                 ? t + static_cast<double>(static_cast<std::int64_t>(out.event.due - out.event.now)) * 1e-6
                 : t + (out.event.tau_via - out.tau) / std::max(nominal_rate, 1e-9);
  // The object's observations: sequence 1 is the object at the start, sequence k + 2 the scenario's move k.
  if (out.event.role == hal::TargetRole::kObject) ev.move_index = static_cast<int>(out.event.sequence) - 2;
  return ev;
}

RunRecord Runner::record() const {
  RunRecord r;
  r.scenario = &scenario_;
  r.model_path = model_path_;
  r.skill_file = skill_file_;
  r.world = "simulation";
  r.config = skill_config_;
  r.task = skill_->task();
  r.overrides = overrides_;
  r.log = &log_;
  r.log_hash = hash_.hex();
  r.events = events_;
  r.counters = skill_->counters();
  r.ticks = tick_;
  r.plant_known = true;
  r.plant.contacts = sim_.contacts();
  r.plant.arm = sim_.arm_limits();
  r.plant.object = sim_.object();
  return r;
}

void Runner::run(void (*progress)(double, const Runner&, void*), void* user) {
  const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(1e6 / double(options_.step_us)));
  while (!done()) {
    tick();
    if (progress != nullptr && (tick_ % every == 0 || done())) progress(double(tick_) / double(n_ticks_), *this, user);
  }
}

}  // namespace wbl::sim::run
