#include "wbl/learning/learn.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "wbl/learning/gmr.hpp"
#include "wbl/model/plausibility.hpp"

namespace wbl::learning {

std::vector<Eigen::Matrix<double, kJointDim, 1>> joint_data(const std::vector<RobotDemo>& demos) {
  std::vector<Eigen::Matrix<double, kJointDim, 1>> data;
  for (const auto& d : demos) {
    for (const auto& s : d.samples) {
      Eigen::Matrix<double, kJointDim, 1> x;
      x << s.t, s.ee_position, s.ee_velocity, s.base;
      data.push_back(x);
    }
  }
  return data;
}

void learn_model(const std::vector<demos::Demo>& raw, const LearnOptions& o, model::ModelImage& out,
                 LearnReport* report) {
  if (raw.empty()) throw std::invalid_argument("learn_model: no demonstrations");
  if (o.tkmp_points < 2 || o.tkmp_points > kTkmpReferenceCapacity) {
    throw std::invalid_argument("learn_model: tkmp_points must be in [2, " + std::to_string(kTkmpReferenceCapacity) +
                                "], got " + std::to_string(o.tkmp_points));
  }
  if (o.mkmp_max_points < 2 || o.mkmp_max_points > kMkmpReferenceCapacity) {
    throw std::invalid_argument("learn_model: mkmp_max_points must be in [2, " +
                                std::to_string(kMkmpReferenceCapacity) + "], got " +
                                std::to_string(o.mkmp_max_points));
  }
  if (o.gmm_components < static_cast<int>(model::plausible::kMinGmmComponents) ||
      o.gmm_components > static_cast<int>(model::plausible::kMaxGmmComponents)) {
    throw std::invalid_argument("learn_model: gmm_components must be in [" +
                                std::to_string(model::plausible::kMinGmmComponents) + ", " +
                                std::to_string(model::plausible::kMaxGmmComponents) + "], got " +
                                std::to_string(o.gmm_components));
  }
  LearnReport rep;
  const demos::Scene& sc = o.scene;

  // ---- mapping and events -------------------------------------------------------------------------------------
  std::vector<RobotDemo> demos;
  for (const auto& d : raw) demos.push_back(map_to_robot(d, sc.arm_mount_x));
  double t_min = 1e300, dur_sum = 0.0;
  for (const auto& d : demos) {
    if (d.samples.size() < demos::demo_limits::kMinSamples) {
      throw std::invalid_argument("learn_model: demo " + demo_label(d) + " has fewer than " +
                                  std::to_string(demos::demo_limits::kMinSamples) + " samples");
    }
    if (d.samples.front().t != 0.0) {
      throw std::invalid_argument("learn_model: demo " + demo_label(d) + " must start at t = 0");
    }
    if (!(d.samples.back().t <= model::plausible::kMaxTimeSpan)) {
      throw std::invalid_argument("learn_model: demo " + demo_label(d) + " lasts longer than the model's span");
    }
    t_min = std::min(t_min, d.samples.back().t);
    dur_sum += d.samples.back().t;
    rep.events.push_back(detect_events(d, sc.pick_a, sc.place_b));
  }
  rep.span_end = t_min;

  // ---- GMM on [t, xi] -------------------------------------------------------------------------------------------
  const auto data = joint_data(demos);
  Gmm<kJointDim> gmm = init_time_based<kJointDim>(data, o.gmm_components, o.em.variance_floor);
  rep.em = fit_em<kJointDim>(data, gmm, o.em);

  // ---- T-KMP reference: GMR on t ----------------------------------------------------------------------------------
  const Gmr<1, kTkmpOutputDim> gmr_t(gmm, o.gmr_jitter);
  out.tkmp = {};
  out.tkmp.count = o.tkmp_points;
  for (int n = 0; n < o.tkmp_points; ++n) {
    auto& p = out.tkmp.points[static_cast<std::size_t>(n)];
    p.s(0) = t_min * static_cast<double>(n) / static_cast<double>(o.tkmp_points - 1);
    gmr_t.predict(p.s, p.mu, p.sigma);
  }
  out.tkmp_hyper = o.tkmp_hyper;

  // ---- M-KMP reference: GMR of base | EE position on the marginal GMM ---------------------------------------------
  // Dense GMR mean EE path (at the demo rate), then inputs at equal arc-length spacing along it.
  std::vector<Vec3> path;
  const double dt = 0.01;
  // t_min is in (0, kMaxTimeSpan] (checked above), so the count fits an int; computed in double first regardless.
  const double dense_steps = std::floor(t_min / dt);
  if (!(dense_steps >= 1.0 && dense_steps <= model::plausible::kMaxTimeSpan / dt)) {
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "learn_model: the shortest demonstration lasts %g s: outside [%g, %g] s (timestamps not in seconds?)",
                  t_min, dt, model::plausible::kMaxTimeSpan);
    throw std::invalid_argument(msg);
  }
  const int n_dense = static_cast<int>(dense_steps) + 1;
  for (int i = 0; i < n_dense; ++i) {
    TkmpOutput mu;
    TkmpCov cov;
    gmr_t.predict(Eigen::Matrix<double, 1, 1>(std::min(i * dt, t_min)), mu, cov);
    path.push_back(mu.head<3>());
  }
  std::vector<double> arc(path.size(), 0.0);
  for (std::size_t i = 1; i < path.size(); ++i) arc[i] = arc[i - 1] + (path[i] - path[i - 1]).norm();
  rep.ee_path_length = arc.back();
  const double spacing = arc.back() / (o.mkmp_max_points - 1);
  rep.mkmp_spacing = spacing;
  std::vector<Vec3> inputs;
  for (int k = 0; k < o.mkmp_max_points; ++k) {
    const double target = std::min(k * spacing, arc.back());
    const auto it = std::lower_bound(arc.begin(), arc.end(), target);
    std::size_t j = static_cast<std::size_t>(std::distance(arc.begin(), it));
    if (j >= path.size()) j = path.size() - 1;
    Vec3 p = path[j];
    if (j > 0 && arc[j] > arc[j - 1]) {  // linear interpolation between dense samples
      const double u = (target - arc[j - 1]) / (arc[j] - arc[j - 1]);
      p = path[j - 1] + u * (path[j] - path[j - 1]);
    }
    if (!inputs.empty() && (p - inputs.back()).norm() < 1e-6) continue;  // zero-length path segments
    inputs.push_back(p);
  }
  const auto gmm_eb = reorder<6>(gmm, std::array<int, 6>{1, 2, 3, 7, 8, 9});
  const Gmr<3, 3> gmr_m(gmm_eb, o.gmr_jitter);
  out.mkmp = {};
  out.mkmp.count = static_cast<int>(inputs.size());
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    auto& p = out.mkmp.points[k];
    p.s = inputs[k];
    gmr_m.predict(p.s, p.mu, p.sigma);
  }
  out.mkmp_hyper = o.mkmp_hyper;

  // ---- M-KMP prior: demonstrated target -> base relative pose during the manipulation -----------------------------
  Vec3 c = Vec3::Zero();
  int n_c = 0;
  for (std::size_t m = 0; m < demos.size(); ++m) {
    const auto& e = rep.events[m];
    for (const auto& s : demos[m].samples) {
      if (s.t < e.t_pick - o.prior_window || s.t > e.t_place + o.prior_window) continue;
      c += s.base - Vec3(s.ee_position(0), s.ee_position(1), 0.0);
      ++n_c;
    }
  }
  if (n_c == 0) throw std::runtime_error("learn_model: no samples in the manipulation window");
  rep.prior_samples = n_c;
  out.mkmp_prior.offset = c / n_c;
  out.mkmp_prior.gain.setZero();
  out.mkmp_prior.gain(0, 0) = 1.0;
  out.mkmp_prior.gain(1, 1) = 1.0;

  // ---- task metadata ----------------------------------------------------------------------------------------------
  model::TaskMetadata tm;
  const double inv_m = 1.0 / static_cast<double>(demos.size());
  for (const auto& e : rep.events) {
    tm.t_pick += e.t_pick * inv_m;
    tm.t_place += e.t_place * inv_m;
    tm.contact_velocity += e.contact_velocity * inv_m;
    tm.base_at_pick += e.base_at_pick * inv_m;
    tm.base_at_place += e.base_at_place * inv_m;
  }
  tm.duration = dur_sum * inv_m;
  tm.pick_position = sc.pick_a;
  tm.place_position = sc.place_b;
  tm.arm_mount_x = sc.arm_mount_x;
  tm.demo_count = static_cast<std::uint32_t>(demos.size());
  tm.gmm_components = static_cast<std::uint32_t>(o.gmm_components);
  if (!(tm.t_place < t_min)) throw std::runtime_error("learn_model: mean t_place is after the shortest demo's end");
  out.task = tm;
  if (report) *report = std::move(rep);
}

}  // namespace wbl::learning
