// Full controller step (FK + Jacobian, task stack, box, HQP, impedance + gravity) per 1 kHz tick, in closed loop
// with a velocity-perfect kinematic plant. Each benchmark iteration is one step, timed individually so that the
// median / p99 / p99.9 / max per step are reported as counters [us] (Google Benchmark's own time column is the mean).
//
// Run pinned:  taskset -c 1 build/<dir>/host/bench/wbl_bench_controller --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include "wbl/control/controller.hpp"
#include "wbl/dynamics/panda_gravity.hpp"
#include "wbl/kinematics/whole_body.hpp"

namespace {

using wbl::BaseVec;
using wbl::JointVec;
using wbl::Vec3;
namespace control = wbl::control;
namespace kin = wbl::kinematics;

inline double now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

struct Plant {
  JointVec q;
  JointVec dq = JointVec::Zero();
  wbl::hal::TimeUs now = 0;

  control::ControllerInput input(const wbl::ReferenceSample& ref) const {
    control::ControllerInput in;
    in.now = now;
    in.base.x = q[0];
    in.base.y = q[1];
    in.base.yaw = q[2];
    const BaseVec tw = kin::base_twist_from_rates(q[2], dq.head<3>());
    in.base.vx = tw[0];
    in.base.vy = tw[1];
    in.base.wz = tw[2];
    in.base.valid = 1;
    for (int i = 0; i < wbl::kArmDof; ++i) {
      in.arm.q[static_cast<std::size_t>(i)] = q[3 + i];
      in.arm.dq[static_cast<std::size_t>(i)] = dq[3 + i];
    }
    in.arm.valid = 1;
    in.reference = ref;
    return in;
  }
  void apply(const control::ControllerOutput& out) {
    dq = out.dq;
    q += dq * wbl::kControlPeriodS;
    now += wbl::kControlPeriodUs;
  }
};

enum class Scenario { kWalkAndReach, kSaturated, kSafeStop };

void report(benchmark::State& state, std::vector<double>& samples_ns, double iterations_sum, std::size_t n) {
  if (n == 0) return;
  std::sort(samples_ns.begin(), samples_ns.begin() + static_cast<long>(n));
  auto pct = [&](double p) { return samples_ns[std::min(n - 1, static_cast<std::size_t>(p * static_cast<double>(n)))] * 1e-3; };
  state.counters["median_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["p99.9_us"] = pct(0.999);
  state.counters["max_us"] = samples_ns[n - 1] * 1e-3;
  state.counters["hqp_iter_mean"] = iterations_sum / static_cast<double>(n);
}

void BM_ControllerStep(benchmark::State& state, Scenario scenario, bool base_tracking) {
  control::ControllerConfig cfg;
  cfg.base_tracking = base_tracking;
  control::Controller ctrl;
  if (control::ControllerConfigError error; !wbl::ok(ctrl.configure(cfg, &error))) {
    state.SkipWithError((std::string("configure failed, field ") + error.field).c_str());
    return;
  }
  Plant plant;
  plant.q << 0.0, 0.0, 0.0, control::ControllerConfig::ready_posture();
  if (!wbl::ok(ctrl.reset(plant.input({}).base, plant.input({}).arm))) {
    state.SkipWithError("reset failed");
    return;
  }
  kin::Pose ee0;
  kin::pose(cfg.mount, plant.q, cfg.ee_tip, ee0);
  std::mt19937_64 rng(0x5EED'BE4C'0001ULL);
  std::uniform_real_distribution<double> u(-1.0, 1.0);

  constexpr std::size_t kMaxSamples = 1u << 22;
  std::vector<double> samples(kMaxSamples);
  std::size_t n = 0;
  double iterations_sum = 0.0;
  control::ControllerOutput out;
  wbl::ReferenceSample ref;
  std::uint64_t k = 0;
  for (auto _ : state) {
    // Reference: a 26 s loco-manipulation cycle like the demo (walk 3 m forward and turn 1 rad while the EE moves
    // forward/sideways/down), or random far targets switched every 0.4 s (saturated), or NaN input (safe stop).
    const double t = static_cast<double>(k % 26000) * 1e-3;
    if (scenario == Scenario::kSaturated) {
      if (k % 400 == 0) {
        ref.ee_position = Vec3(plant.q[0] + 0.6 * u(rng), plant.q[1] + 0.6 * u(rng), 0.6 + 0.5 * u(rng));
        ref.ee_velocity = Vec3(0.3 * u(rng), 0.3 * u(rng), 0.3 * u(rng));
        ref.base_pose = BaseVec(plant.q[0] + 0.5 * u(rng), plant.q[1] + 0.5 * u(rng), 2.0 * u(rng));
      }
    } else {
      const double s = std::min(t / 20.0, 1.0);
      const double b = 10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s;
      const double db = (t < 20.0) ? (30 * s * s - 60 * s * s * s + 30 * s * s * s * s) / 20.0 : 0.0;
      ref.ee_position = ee0.position + b * Vec3(3.3, 0.45, -0.05);
      ref.ee_velocity = db * Vec3(3.3, 0.45, -0.05);
      ref.base_pose = b * BaseVec(2.87, 0.48, 1.05);
    }
    if (k % 26000 == 0 && scenario != Scenario::kSaturated) {
      plant.q << 0.0, 0.0, 0.0, control::ControllerConfig::ready_posture();
      plant.dq.setZero();
      (void)ctrl.reset(plant.input(ref).base, plant.input(ref).arm);
    }
    control::ControllerInput in = plant.input(ref);
    if (scenario == Scenario::kSafeStop) in.arm.q[2] = NAN;
    const double t0 = now_ns();
    const wbl::Status st = ctrl.step(in, out);
    const double t1 = now_ns();
    benchmark::DoNotOptimize(st);
    benchmark::DoNotOptimize(out);
    if (n < kMaxSamples) samples[n++] = t1 - t0;
    iterations_sum += out.hqp_iterations;
    if (scenario != Scenario::kSafeStop) plant.apply(out);
    ++k;
  }
  report(state, samples, iterations_sum, n);
}

void BM_KinematicsPoseJacobian(benchmark::State& state) {
  JointVec q;
  q << 0.1, -0.2, 0.3, control::ControllerConfig::ready_posture();
  kin::Pose p;
  wbl::WholeBodyJacobian j;
  const kin::MountConfig m;
  for (auto _ : state) {
    kin::pose_jacobian(m, q, kin::Tip::kHandTcp, p, j);
    benchmark::DoNotOptimize(j);
    q[5] += 1e-9;
  }
}

void BM_GravityTorque(benchmark::State& state) {
  wbl::ArmVec q = control::ControllerConfig::ready_posture();
  wbl::ArmVec tau;
  const wbl::dynamics::GravityModel model;
  for (auto _ : state) {
    wbl::dynamics::gravity_torque(model, q, tau);
    benchmark::DoNotOptimize(tau);
    q[1] += 1e-9;
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_ControllerStep, walk_and_reach_with_base, Scenario::kWalkAndReach, true)
    ->Iterations(200000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerStep, walk_and_reach_without_base, Scenario::kWalkAndReach, false)
    ->Iterations(200000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerStep, saturated_random_targets, Scenario::kSaturated, true)
    ->Iterations(200000)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerStep, safe_stop_nan_state, Scenario::kSafeStop, true)
    ->Iterations(200000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_KinematicsPoseJacobian)->Unit(benchmark::kNanosecond);
BENCHMARK(BM_GravityTorque)->Unit(benchmark::kNanosecond);

BENCHMARK_MAIN();
