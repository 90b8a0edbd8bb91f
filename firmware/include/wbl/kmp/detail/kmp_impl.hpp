#pragma once
/// @file kmp_impl.hpp
/// Member definitions of wbl::kmp::Kmp (included by kmp.hpp; the project's sizes are instantiated once in
/// firmware/src/kmp/kmp_instantiations.cpp). Notation: n = count*O rows of the base system, A = K + lambda Sigma
/// = L L^T, B_m = K(reference, via m)[:, observed rows], F_m = L^-1 B_m, S = C + lambda Sigma_via - F^T F.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "wbl/index.hpp"
#include "wbl/kmp/detail/dense.hpp"

namespace wbl::kmp {

namespace kmp_detail {

template <typename M>
[[nodiscard]] bool all_finite(const M& m) noexcept {
  for (int j = 0; j < m.cols(); ++j)
    for (int i = 0; i < m.rows(); ++i)
      if (!std::isfinite(m.coeff(i, j))) return false;
  return true;
}

[[nodiscard]] inline bool positive_finite(double v) noexcept { return std::isfinite(v) && v > 0.0; }

/// Lower Cholesky of the leading m x m block of a small fixed matrix (own routine: see dense.hpp for why).
template <int O>
[[nodiscard]] bool small_spd(const Eigen::Matrix<double, O, O>& a, int m) noexcept {
  std::array<double, to_index(O) * O> l{};
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) l[to_index(j) * O + i] = a.coeff(i, j);
  return detail::cholesky_lower(l.data(), m, O);
}

}  // namespace kmp_detail

#define WBL_KMP_TEMPLATE template <int I, int O, int R, int V, int P>
#define WBL_KMP Kmp<I, O, R, V, P>

WBL_KMP_TEMPLATE
typename WBL_KMP::KernelScalars WBL_KMP::scalars(double d) const noexcept {
  const double g = std::exp(-d * d * inv_2l2_);
  if constexpr (P == 0) {
    return {g, 0.0, 0.0, 0.0};
  } else {
    if (config_.derivative_kernel == DerivativeKernel::kAnalytic) {
      // k = exp(-d^2/(2l^2)), d = a - b: dk/db = d/l^2 k, dk/da = -d/l^2 k, d2k/dadb = (1/l^2 - d^2/l^4) k.
      const double kb = d * inv_l2_ * g;
      return {g, kb, -kb, (inv_l2_ - d * d * inv_l2_ * inv_l2_) * g};
    }
    // robInfLib kernel_extend.m: forward differences; k(a, b+dt) = g(d-dt), k(a+dt, b) = g(d+dt).
    const double dt = config_.fd_dt;
    const double gm = std::exp(-(d - dt) * (d - dt) * inv_2l2_);
    const double gp = std::exp(-(d + dt) * (d + dt) * inv_2l2_);
    return {g, (gm - g) / dt, (gp - g) / dt, (2.0 * g - gm - gp) / (dt * dt)};
  }
}

WBL_KMP_TEMPLATE
double WBL_KMP::sq_dist(const Input& a, const Input& b) const noexcept {
  double s = 0.0;
  for (int i = 0; i < I; ++i) {
    const double d = a.coeff(i) - b.coeff(i);
    s += d * d;
  }
  return s;
}

WBL_KMP_TEMPLATE
typename WBL_KMP::OutputCov WBL_KMP::kext(const Input& a, const Input& b) const noexcept {
  OutputCov k = OutputCov::Zero();
  if constexpr (P == 0) {
    const double g = std::exp(-sq_dist(a, b) * inv_2l2_);
    for (int r = 0; r < O; ++r) k.coeffRef(r, r) = g;
  } else {
    const KernelScalars ks = scalars(a.coeff(0) - b.coeff(0));
    for (int d = 0; d < P; ++d) {
      k.coeffRef(d, d) = ks.k;
      k.coeffRef(d, P + d) = ks.kb;
      k.coeffRef(P + d, d) = ks.ka;
      k.coeffRef(P + d, P + d) = ks.kab;
    }
    for (int r = 2 * P; r < O; ++r) k.coeffRef(r, r) = ks.k;
  }
  return k;
}

WBL_KMP_TEMPLATE
typename WBL_KMP::Output WBL_KMP::prior_at(const Input& s) const noexcept {
  Output f;
  for (int r = 0; r < O; ++r) {
    double v = prior_.offset.coeff(r);
    for (int c = 0; c < I; ++c) v += prior_.gain.coeff(r, c) * s.coeff(c);
    f.coeffRef(r) = v;
  }
  return f;
}

WBL_KMP_TEMPLATE
void WBL_KMP::window(const Input& s, int& lo, int& hi) const noexcept {
  if constexpr (I == 1) {
    const double* b = t_.data();
    lo = static_cast<int>(std::lower_bound(b, b + count_, s.coeff(0) - cutoff_) - b);
    hi = static_cast<int>(std::upper_bound(b, b + count_, s.coeff(0) + cutoff_) - b);
  } else {
    lo = 0;
    hi = count_;
  }
}

// ---- init ------------------------------------------------------------------------------------------------------

WBL_KMP_TEMPLATE
Status WBL_KMP::init(const Config& config, const Reference& reference, const Prior& prior) noexcept {
  const Status config_status = validate_config(config);
  if (config_status != Status::kOk) return config_status;
  const Status reference_status = validate_reference(config, reference, prior);
  if (reference_status != Status::kOk) return reference_status;
  // Everything validated: from here on the previous model is replaced.
  initialized_ = false;
  store_reference(config, reference, prior);
  if (!build_system(sys_[0], config.hyper.lambda1, reference, true)) return Status::kNotPositiveDefinite;
  if (separate_cov_ && !build_system(sys_[1], config.hyper.lambda2, reference, false)) {
    return Status::kNotPositiveDefinite;
  }
  cur_ = 0;
  load_reference_weights(0);
  n_active_ = 0;
  for (auto& sl : slots_) sl.id = kNoVia;
  initialized_ = true;
  return Status::kOk;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::validate_config(const Config& config) noexcept {
  using kmp_detail::positive_finite;
  const KmpHyperParams& h = config.hyper;
  if (!positive_finite(h.length_scale) || !positive_finite(h.lambda1) || !positive_finite(h.lambda2) ||
      !(config.kernel_cutoff >= 1.0) || !std::isfinite(config.kernel_cutoff) ||
      !(config.via_replace_tolerance >= 0.0) || !std::isfinite(config.via_replace_tolerance) ||
      !positive_finite(config.dont_care_variance) || !(config.symmetry_tolerance >= 0.0) ||
      !std::isfinite(config.symmetry_tolerance)) {
    return Status::kInvalidConfig;
  }
  if (P > 0 && config.derivative_kernel == DerivativeKernel::kFiniteDifference &&
      (!positive_finite(config.fd_dt) || !(config.fd_dt < h.length_scale))) {
    return Status::kInvalidConfig;
  }
  if (config.derivative_kernel != DerivativeKernel::kAnalytic &&
      config.derivative_kernel != DerivativeKernel::kFiniteDifference) {
    return Status::kInvalidConfig;
  }
  return Status::kOk;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::validate_reference(const Config& config, const Reference& reference, const Prior& prior) noexcept {
  const int count = reference.count;
  if (count < 1 || count > R) return Status::kSizeMismatch;
  if (!kmp_detail::all_finite(prior.offset) || !kmp_detail::all_finite(prior.gain)) return Status::kInvalidArgument;
  for (int i = 0; i < count; ++i) {
    const auto& p = reference.points[to_index(i)];
    if (!kmp_detail::all_finite(p.s) || !kmp_detail::all_finite(p.mu) || !kmp_detail::all_finite(p.sigma)) {
      return Status::kInvalidArgument;
    }
    if constexpr (I == 1) {
      if (i > 0 && !(p.s.coeff(0) > reference.points[to_index(i) - 1].s.coeff(0))) {
        return Status::kInvalidArgument;
      }
    }
    const double scale = p.sigma.cwiseAbs().maxCoeff();
    for (int r = 0; r < O; ++r)
      for (int c = 0; c < r; ++c)
        if (std::abs(p.sigma.coeff(r, c) - p.sigma.coeff(c, r)) > config.symmetry_tolerance * scale) {
          return Status::kInvalidArgument;
        }
    if (!kmp_detail::small_spd<O>(p.sigma, O)) return Status::kNotPositiveDefinite;
  }
  return Status::kOk;
}

WBL_KMP_TEMPLATE
void WBL_KMP::store_reference(const Config& config, const Reference& reference, const Prior& prior) noexcept {
  const KmpHyperParams& h = config.hyper;
  config_ = config;
  count_ = reference.count;
  n_ = count_ * O;
  const double l = h.length_scale;
  inv_l2_ = 1.0 / (l * l);
  inv_2l2_ = 0.5 * inv_l2_;
  cutoff_ = config.kernel_cutoff * l;
  prior_ = prior;
  separate_cov_ = h.lambda2 != h.lambda1;
  in_min_ = reference.points[0].s;
  in_max_ = reference.points[0].s;
  detect_uniform_grid(reference);
  for (int i = 0; i < count_; ++i) {
    const auto& p = reference.points[to_index(i)];
    s_[to_index(i)] = p.s;
    t_[to_index(i)] = p.s.coeff(0);
    in_min_ = in_min_.cwiseMin(p.s);
    in_max_ = in_max_.cwiseMax(p.s);
    const Output y = p.mu - prior_at(p.s);
    for (int r = 0; r < O; ++r) y_[to_index(i) * O + r] = y.coeff(r);
  }
}

WBL_KMP_TEMPLATE
void WBL_KMP::detect_uniform_grid(const Reference& reference) noexcept {
  uniform_ = false;
  if constexpr (I == 1) {
    // Uniform grid (to 1e-12 of the span): the query can replace per-point exps by a recurrence.
    const int count = reference.count;
    if (count >= 3) {
      const double t0 = reference.points[0].s.coeff(0);
      const double span = reference.points[to_index(count) - 1].s.coeff(0) - t0;
      grid_h_ = span / (count - 1);
      uniform_ = true;
      for (int i = 0; i < count && uniform_; ++i)
        uniform_ = std::abs(reference.points[to_index(i)].s.coeff(0) - (t0 + i * grid_h_)) <=
                   1e-12 * std::max(1.0, std::abs(span));
    }
  }
}

WBL_KMP_TEMPLATE
bool WBL_KMP::build_system(System& sys, double lambda, const Reference& reference, bool solve_alpha0) noexcept {
  sys.lambda = lambda;
  double* a = sys.linv.data();
  // Lower triangle of A = K + lambda Sigma, block by block; blocks beyond the cutoff are exact zeros.
  for (int j = 0; j < count_; ++j) {
    for (int i = j; i < count_; ++i) {
      const Input& si = s_[to_index(i)];
      const Input& sj = s_[to_index(j)];
      const bool far = sq_dist(si, sj) > cutoff_ * cutoff_;
      OutputCov blk = far ? OutputCov::Zero() : kext(si, sj);
      if (i == j) blk += sys.lambda * reference.points[to_index(i)].sigma;
      for (int c = 0; c < O; ++c)
        for (int r = 0; r < O; ++r) a[to_index(j * O + c) * kSysDim + to_index(i * O + r)] = blk.coeff(r, c);
    }
  }
  if (!detail::cholesky_lower(a, n_, kSysDim)) return false;
  if (solve_alpha0) {
    // alpha0 by substitution with the factor (backward stable), before the factor is inverted.
    for (int k = 0; k < n_; ++k) alpha0_[to_index(k)] = y_[to_index(k)];
    detail::forward_subst(a, n_, kSysDim, alpha0_.data());
    detail::backward_subst_t(a, n_, kSysDim, alpha0_.data());
  }
  detail::invert_lower(a, n_, kSysDim);
  return true;
}

WBL_KMP_TEMPLATE
void WBL_KMP::load_reference_weights(int buf) noexcept {
  double* alpha = alpha_[to_index(buf)].data();
  for (int k = 0; k < n_; ++k) alpha[k] = alpha0_[to_index(k)];
}

// ---- queries ---------------------------------------------------------------------------------------------------

WBL_KMP_TEMPLATE
typename WBL_KMP::Output WBL_KMP::mean_unclamped(const Input& s) const noexcept {
  std::array<double, O> acc{};
  const double* al = alpha_[to_index(cur_)].data();
  auto add = [&acc, this](const Input& q, const Input& pt, double dt_or_unused, const double* w) {
    if constexpr (P == 0) {
      (void)dt_or_unused;
      const double d2 = sq_dist(q, pt);
      if (I > 1 && d2 > cutoff_ * cutoff_) return;
      const double g = std::exp(-d2 * inv_2l2_);
      for (int r = 0; r < O; ++r) acc[to_index(r)] += g * w[r];
    } else {
      (void)pt;
      const KernelScalars ks = scalars(dt_or_unused);
      for (int d = 0; d < P; ++d) {
        acc[to_index(d)] += ks.k * w[d] + ks.kb * w[P + d];
        acc[to_index(P + d)] += ks.ka * w[d] + ks.kab * w[P + d];
      }
      for (int r = 2 * P; r < O; ++r) acc[to_index(r)] += ks.k * w[r];
    }
  };
  int lo = 0, hi = 0;
  window(s, lo, hi);
  const double q0 = s.coeff(0);
  if constexpr (P > 0) {
    if (uniform_ && config_.derivative_kernel == DerivativeKernel::kAnalytic && hi > lo) {
      // d_i = q - t_i falls by h per point: g_{i+1} = g_i r_i with r_i = exp((2 d_i h - h^2)/(2 l^2)) and
      // r_{i+1} = r_i exp(-h^2/l^2). Two exps per query instead of one per point; the relative rounding grows by
      // ~eps per step (< 1e-13 over a window). g >= exp(-cutoff^2/2) at the window start, so nothing underflows.
      const double h = grid_h_;
      const double d0 = q0 - t_[to_index(lo)];
      double g = std::exp(-d0 * d0 * inv_2l2_);
      double r = std::exp((2.0 * d0 * h - h * h) * inv_2l2_);
      const double c = std::exp(-h * h * inv_l2_);
      for (int i = lo; i < hi; ++i) {
        const double d = q0 - t_[to_index(i)];
        const double* w = al + to_index(i) * O;
        const double kb = d * inv_l2_ * g;
        const double kab = (inv_l2_ - d * d * inv_l2_ * inv_l2_) * g;
        for (int dd = 0; dd < P; ++dd) {
          acc[to_index(dd)] += g * w[dd] + kb * w[P + dd];
          acc[to_index(P + dd)] += -kb * w[dd] + kab * w[P + dd];
        }
        for (int rr = 2 * P; rr < O; ++rr) acc[to_index(rr)] += g * w[rr];
        g *= r;
        r *= c;
      }
      lo = hi;
    }
  }
  for (int i = lo; i < hi; ++i) {
    add(s, s_[to_index(i)], q0 - t_[to_index(i)], al + to_index(i) * O);
  }
  for (int k = 0; k < n_active_; ++k) {
    const int slot = active_[to_index(k)];
    const SlotData& sl = slots_[to_index(slot)];
    add(s, sl.s, q0 - sl.s.coeff(0), al + kSysDim + to_index(slot) * O);
  }
  Output out = prior_at(s);
  for (int r = 0; r < O; ++r) out.coeffRef(r) += acc[to_index(r)];
  return out;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::predict_mean(const Input& s, Output& mean, QueryInfo* info) const noexcept {
  if (!initialized_) return Status::kNotInitialized;
  if (!kmp_detail::all_finite(s)) return Status::kInvalidArgument;
  QueryInfo qi{};
  Input q = s;  // NOLINT(performance-unnecessary-copy-initialization): clamped in place below when I == 1
  if constexpr (I == 1) {
    if (q.coeff(0) < in_min_.coeff(0) || q.coeff(0) > in_max_.coeff(0)) {
      qi.clamped = true;
      qi.outside_span = true;
      q.coeffRef(0) = std::clamp(q.coeff(0), in_min_.coeff(0), in_max_.coeff(0));
    }
  } else {
    for (int i = 0; i < I; ++i)
      if (q.coeff(i) < in_min_.coeff(i) || q.coeff(i) > in_max_.coeff(i)) qi.outside_span = true;
  }
  mean = mean_unclamped(q);
  if (info != nullptr) *info = qi;
  return Status::kOk;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::predict(const Input& s, Output& mean, OutputCov& cov, QueryInfo* info) const noexcept {
  QueryInfo qi{};
  const Status st = predict_mean(s, mean, &qi);
  if (st != Status::kOk) return st;
  Input q = s;  // NOLINT(performance-unnecessary-copy-initialization): clamped in place below when I == 1
  if constexpr (I == 1) q.coeffRef(0) = std::clamp(q.coeff(0), in_min_.coeff(0), in_max_.coeff(0));
  const System& sys = cov_system();
  // The query point as a fully observed virtual via: k*^T = B_q.
  SlotData vq{};
  vq.s = q;
  vq.m = O;
  vq.first = first_row(q);
  for (int r = 0; r < O; ++r) {
    vq.obs[to_index(r)] = static_cast<std::int8_t>(r);
    vq.compact[to_index(r)] = static_cast<std::int8_t>(r);
  }
  const SlotData* vp = &vq;
  double* hp = h_.data();
  mul_linv_b(sys, &vp, &hp, 1);  // H = L^-1 k*^T
  OutputCov quad;
  for (int c = 0; c < O; ++c)
    for (int r = 0; r < O; ++r)
      quad.coeffRef(r, c) =
          detail::dot(h_.data() + to_index(r) * kSysDim + vq.first, h_.data() + to_index(c) * kSysDim + vq.first,
                      n_ - vq.first);  // k* A^-1 k*^T
  if (n_active_ > 0) {
    // + W^T S^-1 W with W = B^T A^-1 k*^T - k_via^T = F^T H - k_via^T; S^-1 applied through its factor.
    std::array<double, to_index(kViaRows) * O> w{};
    int off = 0;
    for (int k = 0; k < n_active_; ++k) {
      const int slot = active_[to_index(k)];
      const SlotData& sl = slots_[to_index(slot)];
      const OutputCov kvq = kext(sl.s, q);
      const int f0 = std::max(sl.first, vq.first);
      for (int ci = 0; ci < sl.m; ++ci)
        for (int c = 0; c < O; ++c)
          w[to_index(c) * kViaRows + off + ci] =
              detail::dot(f_col(sys, slot, ci) + f0, h_.data() + to_index(c) * kSysDim + f0, n_ - f0) -
              kvq.coeff(sl.obs[to_index(ci)], c);
      off += sl.m;
    }
    const double* l = sys.schur[to_index(cur_)].data();
    for (int c = 0; c < O; ++c) detail::forward_subst(l, off, kViaRows, w.data() + to_index(c) * kViaRows);
    for (int c = 0; c < O; ++c)
      for (int r = 0; r < O; ++r)
        quad.coeffRef(r, c) += detail::dot(w.data() + to_index(r) * kViaRows, w.data() + to_index(c) * kViaRows, off);
  }
  const double scale = static_cast<double>(count_ + n_active_) / config_.hyper.lambda2;
  const OutputCov d = scale * (kext(q, q) - quad);
  cov = 0.5 * (d + d.transpose());
  if (info != nullptr) *info = qi;
  return Status::kOk;
}

// ---- sparse kernel-column products ----------------------------------------------------------------------------

WBL_KMP_TEMPLATE
void WBL_KMP::mul_linv_b(const System& sys, const SlotData* const* slots, double* const* outs,
                         int count) const noexcept {
  for (int t = 0; t < count; ++t)
    for (int ci = 0; ci < slots[t]->m; ++ci)
      std::fill_n(outs[t] + to_index(ci) * kSysDim + slots[t]->first, n_ - slots[t]->first, 0.0);
  const double* linv = sys.linv.data();
  std::array<KernelScalars, kKmpMaxViaEditsPerUpdate> ks{};
  std::array<bool, kKmpMaxViaEditsPerUpdate> near{};
  for (int i = 0; i < count_; ++i) {
    const Input& si = s_[to_index(i)];
    bool any = false;
    for (int t = 0; t < count; ++t) {
      const std::size_t tu = to_index(t);
      near[tu] = sq_dist(si, slots[t]->s) <= cutoff_ * cutoff_;
      if (near[tu]) {
        // B[i O + r, c] = kext(s_i, s_via)[r, c], d = s_i - s_via.
        ks[tu] = P == 0 ? KernelScalars{std::exp(-sq_dist(si, slots[t]->s) * inv_2l2_), 0.0, 0.0, 0.0}
                        : scalars(si.coeff(0) - slots[t]->s.coeff(0));
        any = true;
      }
    }
    if (!any) continue;
    for (int r = 0; r < O; ++r) {
      // Column j of L^-1 is zero above row j: only rows j..n-1 contribute.
      const int j = i * O + r;
      const double* col = linv + to_index(j) * kSysDim + j;
      const int len = n_ - j;
      for (int t = 0; t < count; ++t) {
        const std::size_t tu = to_index(t);
        if (!near[tu]) continue;
        const SlotData& sl = *slots[t];
        double* base = outs[t];
        auto out_col = [base, j](int ci) { return base + to_index(ci) * kSysDim + j; };
        if (P > 0 && r < 2 * P) {
          // Row p_d couples to via columns p_d (k) and v_d (dk/db); row v_d to p_d (dk/da) and v_d (d2k/dadb).
          const int d = r < P ? r : r - P;
          const double vp = r < P ? ks[tu].k : ks[tu].ka;
          const double vv = r < P ? ks[tu].kb : ks[tu].kab;
          const std::int8_t cp = sl.compact[to_index(d)];
          const std::int8_t cv = sl.compact[to_index(P + d)];
          if (cp >= 0 && cv >= 0) {
            detail::axpy2(out_col(cp), vp, out_col(cv), vv, col, len);
          } else if (cp >= 0) {
            detail::axpy(out_col(cp), vp, col, len);
          } else if (cv >= 0) {
            detail::axpy(out_col(cv), vv, col, len);
          }
        } else {
          const std::int8_t c = sl.compact[to_index(r)];
          if (c >= 0) detail::axpy(out_col(c), ks[tu].k, col, len);
        }
      }
    }
  }
}

WBL_KMP_TEMPLATE
void WBL_KMP::bt_times(const SlotData& a, const double* x, int columns, double* out, int lda) const noexcept {
  for (int col = 0; col < columns; ++col)
    for (int ci = 0; ci < a.m; ++ci) out[to_index(col) * lda + ci] = 0.0;
  for (int i = 0; i < count_; ++i) {
    const Input& si = s_[to_index(i)];
    const double d2 = sq_dist(si, a.s);
    if (d2 > cutoff_ * cutoff_) continue;
    const KernelScalars ks =
        P == 0 ? KernelScalars{std::exp(-d2 * inv_2l2_), 0.0, 0.0, 0.0} : scalars(si.coeff(0) - a.s.coeff(0));
    const std::size_t row0 = to_index(i) * O;
    for (int ci = 0; ci < a.m; ++ci) {
      const std::int8_t c = a.obs[to_index(ci)];
      // Non-zeros of column c of B_a in block i: rows (r1, v1) and optionally (r2, v2).
      int r1 = c, r2 = -1;
      double v1 = ks.k, v2 = 0.0;
      if (P > 0 && c < P) {
        r2 = c + P;
        v2 = ks.ka;
      } else if (P > 0 && c < 2 * P) {
        r1 = c - P;
        v1 = ks.kb;
        r2 = c;
        v2 = ks.kab;
      }
      for (int col = 0; col < columns; ++col) {
        const double* xc = x + to_index(col) * kSysDim + row0;
        double v = v1 * xc[r1];
        if (r2 >= 0) v += v2 * xc[r2];
        out[to_index(col) * lda + ci] += v;
      }
    }
  }
}

// ---- via-points ------------------------------------------------------------------------------------------------

WBL_KMP_TEMPLATE
int WBL_KMP::first_row(const Input& s) const noexcept {
  // Same predicate as mul_linv_b's: L^-1 is lower triangular, so F = L^-1 B is zero above the first non-zero row
  // of B. All reads of F start here (saves the zero head in dots, axpys and the fill).
  for (int i = 0; i < count_; ++i)
    if (sq_dist(s_[to_index(i)], s) <= cutoff_ * cutoff_) return i * O;
  return n_;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::validate_via(const Via& via) const noexcept {
  if (!kmp_detail::all_finite(via.s) || !kmp_detail::all_finite(via.mu) || !kmp_detail::all_finite(via.sigma)) {
    return Status::kInvalidArgument;
  }
  std::array<int, O> obs{};
  int m = 0;
  for (int r = 0; r < O; ++r)
    if (((via.observed >> r) & 1u) != 0u && via.sigma.coeff(r, r) < config_.dont_care_variance) obs[to_index(m++)] = r;
  if (m == 0) return Status::kInvalidArgument;
  OutputCov so = OutputCov::Zero();
  double scale = 0.0;
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < m; ++b) {
      so.coeffRef(a, b) = via.sigma.coeff(obs[to_index(a)], obs[to_index(b)]);
      scale = std::max(scale, std::abs(so.coeff(a, b)));
    }
  for (int a = 0; a < m; ++a)
    for (int b = 0; b < a; ++b)
      if (std::abs(so.coeff(a, b) - so.coeff(b, a)) > config_.symmetry_tolerance * scale)
        return Status::kInvalidArgument;
  if (!kmp_detail::small_spd<O>(so, m)) return Status::kNotPositiveDefinite;
  if constexpr (I == 1) {
    if (via.s.coeff(0) < in_min_.coeff(0) || via.s.coeff(0) > in_max_.coeff(0)) return Status::kOutOfDomain;
  }
  return Status::kOk;
}

WBL_KMP_TEMPLATE
void WBL_KMP::fill_slot(SlotData& slot, const Via& via) const noexcept {
  slot.s = via.s;
  slot.mu_raw = via.mu;
  slot.sigma_raw = via.sigma;
  slot.observed_raw = via.observed;
  const Output y = via.mu - prior_at(via.s);
  slot.m = 0;
  for (int r = 0; r < O; ++r) {
    const bool o = ((via.observed >> r) & 1u) != 0u && via.sigma.coeff(r, r) < config_.dont_care_variance;
    slot.compact[to_index(r)] = static_cast<std::int8_t>(o ? slot.m : -1);
    slot.y.coeffRef(r) = o ? y.coeff(r) : 0.0;
    if (o) slot.obs[to_index(slot.m++)] = static_cast<std::int8_t>(r);
  }
  slot.sigma_obs.setZero();
  for (int a = 0; a < slot.m; ++a)
    for (int b = 0; b < slot.m; ++b)
      slot.sigma_obs.coeffRef(a, b) = via.sigma.coeff(slot.obs[to_index(a)], slot.obs[to_index(b)]);
  slot.first = first_row(via.s);
  slot.id = kNoVia;
}

WBL_KMP_TEMPLATE
bool WBL_KMP::factor_schur(System& sys, const int* list, int n, int buf) noexcept {
  double* l = sys.schur[to_index(buf)].data();
  std::array<int, V> off{};
  int m_total = 0;
  for (int k = 0; k < n; ++k) {
    off[to_index(k)] = m_total;
    m_total += slots_[to_index(list[k])].m;
  }
  // Lower triangle of S = K(via, via)[obs, obs] + lambda Sigma_via - B^T A^-1 B from the cached cross blocks.
  for (int q = 0; q < n; ++q) {
    const SlotData& sb = slots_[to_index(list[q])];
    for (int p = q; p < n; ++p) {
      const SlotData& sa = slots_[to_index(list[p])];
      const OutputCov kab = kext(sa.s, sb.s);
      const double* cr = cross_block(sys, list[p], list[q]);
      for (int cj = 0; cj < sb.m; ++cj)
        for (int ci = 0; ci < sa.m; ++ci) {
          double v = kab.coeff(sa.obs[to_index(ci)], sb.obs[to_index(cj)]) - cr[to_index(cj) * O + ci];
          if (p == q) v += sys.lambda * sa.sigma_obs.coeff(ci, cj);
          l[to_index(off[to_index(q)] + cj) * kViaRows + to_index(off[to_index(p)] + ci)] = v;
        }
    }
  }
  // A pivot below 1e-13 of its diagonal means two via-points pin (nearly) the same degrees of freedom to different
  // values: reject rather than produce huge weights. Legit pins (variance >= 1e-10 of the kernel scale, via-points
  // >= 10 ms apart) stay many orders above it.
  return detail::cholesky_lower(l, m_total, kViaRows, 1e-13);
}

WBL_KMP_TEMPLATE
int WBL_KMP::slot_of(ViaId id) const noexcept {
  if (id == kNoVia) return -1;
  const int slot = static_cast<int>(id & 0xFFu) - 1;
  if (slot < 0 || slot >= kSlots) return -1;
  for (int k = 0; k < n_active_; ++k)
    if (active_[to_index(k)] == slot) return slots_[to_index(slot)].id == id ? slot : -1;
  return -1;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::apply(const Edit* edits, int count, ViaId* ids_out) noexcept {
  if (!initialized_) return Status::kNotInitialized;
  const Status valid = validate_edits(edits, count);
  if (valid != Status::kOk) return valid;
  // New active list on scratch; new via-points go into slots the committed state does not reference.
  PendingUpdate up{};
  const Status built = build_active_list(edits, count, up);
  if (built != Status::kOk) return built;
  const int nxt = 1 - cur_;
  if (up.n_list > 0) {
    // Per system: F columns and cross blocks of the new slots, then the Schur complement into the inactive factor.
    collect_live_slots(up);
    const int n_sys = separate_cov_ ? 2 : 1;
    for (int si = 0; si < n_sys; ++si) {
      System& sys = sys_[to_index(si)];
      compute_new_blocks(sys, si == 0, up);
      if (!factor_schur(sys, up.list.data(), up.n_list, nxt)) return Status::kNotPositiveDefinite;
    }
    // alpha_via = S^-1 (y_via - B^T alpha0), alpha_ref = alpha0 - L^-T (F alpha_via).
    ViaSolution x{};
    solve_via_weights(up, nxt, x);
    store_weights(up, x, nxt);
  } else {
    load_reference_weights(nxt);
  }
  // Commit: the first write to the committed state.
  commit_update(up, count, ids_out, nxt);
  return Status::kOk;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::validate_edits(const Edit* edits, int count) const noexcept {
  if (edits == nullptr || count < 1 || count > kKmpMaxViaEditsPerUpdate) return Status::kInvalidArgument;
  for (int e = 0; e < count; ++e) {
    if (edits[e].kind == ViaEditKind::kRemove) continue;
    if (edits[e].kind != ViaEditKind::kUpsert && edits[e].kind != ViaEditKind::kReplace)
      return Status::kInvalidArgument;
    const Status st = validate_via(edits[e].via);
    if (st != Status::kOk) return st;
  }
  return Status::kOk;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::build_active_list(const Edit* edits, int count, PendingUpdate& up) noexcept {
  up.n_list = n_active_;
  for (int k = 0; k < n_active_; ++k) up.list[to_index(k)] = active_[to_index(k)];
  for (int k = 0; k < n_active_; ++k) up.taken[to_index(active_[to_index(k)])] = true;
  up.n_new = 0;
  for (int e = 0; e < count; ++e) {
    const Edit& ed = edits[e];
    up.edit_slot[to_index(e)] = -1;
    if (ed.kind == ViaEditKind::kRemove || ed.kind == ViaEditKind::kReplace) {
      const int pos = find_listed(up, ed.target);
      if (pos < 0) return Status::kNotFound;
      up.erase(pos);
      if (ed.kind == ViaEditKind::kRemove) continue;
    } else {
      // kUpsert: replace the nearest via-point within the tolerance (committed or added by an earlier edit).
      const int near = find_listed_near(up, ed.via.s);
      if (near >= 0) up.erase(near);
    }
    if (up.n_list >= V) return Status::kCapacityExceeded;
    int f = 0;
    while (up.taken[to_index(f)]) ++f;  // terminates: <= V committed + <= kMaxEdits added < kSlots
    up.taken[to_index(f)] = true;
    fill_slot(slots_[to_index(f)], ed.via);
    up.list[to_index(up.n_list++)] = f;
    up.new_slot[to_index(up.n_new++)] = f;
    up.edit_slot[to_index(e)] = f;
  }
  return Status::kOk;
}

WBL_KMP_TEMPLATE
int WBL_KMP::find_listed(const PendingUpdate& up, ViaId id) const noexcept {
  const int slot = slot_of(id);
  if (slot < 0) return -1;
  for (int k = 0; k < up.n_list; ++k)
    if (up.list[to_index(k)] == slot) return k;
  return -1;
}

WBL_KMP_TEMPLATE
int WBL_KMP::find_listed_near(const PendingUpdate& up, const Input& s) const noexcept {
  int best = -1;
  double best_d2 = config_.via_replace_tolerance * config_.via_replace_tolerance;
  for (int k = 0; k < up.n_list; ++k) {
    const double d2 = sq_dist(slots_[to_index(up.list[to_index(k)])].s, s);
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = k;
    }
  }
  return best;
}

WBL_KMP_TEMPLATE
void WBL_KMP::collect_live_slots(PendingUpdate& up) const noexcept {
  // New slots that an earlier edit of this call already replaced are not in the list: drop them.
  up.n_live = 0;
  for (int t = 0; t < up.n_new; ++t) {
    const int f = up.new_slot[to_index(t)];
    if (!up.listed(f)) continue;
    up.live_data[to_index(up.n_live)] = &slots_[to_index(f)];
    up.live_slot[to_index(up.n_live++)] = f;
  }
}

WBL_KMP_TEMPLATE
void WBL_KMP::compute_new_blocks(System& sys, bool base_system, const PendingUpdate& up) noexcept {
  std::array<double*, kKmpMaxViaEditsPerUpdate> outs{};
  for (int t = 0; t < up.n_live; ++t) {
    outs[to_index(t)] = f_col(sys, up.live_slot[to_index(t)], 0);
  }
  if (up.n_live > 0) mul_linv_b(sys, up.live_data.data(), outs.data(), up.n_live);
  for (int t = 0; t < up.n_live; ++t) {
    const int a = up.live_slot[to_index(t)];
    const SlotData& sa = slots_[to_index(a)];
    if (base_system) bt_times(sa, alpha0_.data(), 1, b_alpha0_.data() + to_index(a) * O, O);
    for (int k = 0; k < up.n_list; ++k) {
      const int b = up.list[to_index(k)];
      const SlotData& sb = slots_[to_index(b)];
      // F_a^T F_b over the rows where both can be non-zero; the mirror block F_b^T F_a is its transpose.
      double* ab = cross_block(sys, a, b);
      const int f0 = std::max(sa.first, sb.first);
      for (int cj = 0; cj < sb.m; ++cj)
        for (int ci = 0; ci < sa.m; ++ci)
          ab[to_index(cj) * O + ci] = detail::dot(f_col(sys, a, ci) + f0, f_col(sys, b, cj) + f0, n_ - f0);
      if (b != a) {
        double* ba = cross_block(sys, b, a);
        for (int cj = 0; cj < sb.m; ++cj)
          for (int ci = 0; ci < sa.m; ++ci) ba[to_index(ci) * O + cj] = ab[to_index(cj) * O + ci];
      }
    }
  }
}

WBL_KMP_TEMPLATE
void WBL_KMP::solve_via_weights(const PendingUpdate& up, int buf, ViaSolution& x) const noexcept {
  int m_total = 0;
  for (int k = 0; k < up.n_list; ++k) {
    const int slot = up.list[to_index(k)];
    const SlotData& sl = slots_[to_index(slot)];
    const double* b_alpha0 = b_alpha0_.data() + to_index(slot) * O;
    for (int ci = 0; ci < sl.m; ++ci) x[to_index(m_total + ci)] = sl.y.coeff(sl.obs[to_index(ci)]) - b_alpha0[ci];
    m_total += sl.m;
  }
  const double* l0 = sys_[0].schur[to_index(buf)].data();
  detail::forward_subst(l0, m_total, kViaRows, x.data());
  detail::backward_subst_t(l0, m_total, kViaRows, x.data());
}

WBL_KMP_TEMPLATE
void WBL_KMP::store_weights(const PendingUpdate& up, const ViaSolution& x, int buf) noexcept {
  double* alpha_next = alpha_[to_index(buf)].data();
  // u = F alpha_via is zero above the first row any listed F column can reach.
  int u_first = n_;
  for (int k = 0; k < up.n_list; ++k) u_first = std::min(u_first, slots_[to_index(up.list[to_index(k)])].first);
  std::fill_n(u_.data() + u_first, n_ - u_first, 0.0);
  int off = 0;
  for (int k = 0; k < up.n_list; ++k) {
    const int slot = up.list[to_index(k)];
    const SlotData& sl = slots_[to_index(slot)];
    double* wv = alpha_next + kSysDim + to_index(slot) * O;
    for (int r = 0; r < O; ++r) wv[r] = 0.0;
    for (int ci = 0; ci < sl.m; ++ci) {
      const double xa = x[to_index(off + ci)];
      wv[sl.obs[to_index(ci)]] = xa;
      detail::axpy(u_.data() + sl.first, xa, f_col(sys_[0], slot, ci) + sl.first, n_ - sl.first);
    }
    off += sl.m;
  }
  detail::lower_t_matvec(sys_[0].linv.data(), n_, kSysDim, u_.data(), alpha_next, u_first);
  for (int k = 0; k < n_; ++k) alpha_next[k] = alpha0_[to_index(k)] - alpha_next[k];
}

WBL_KMP_TEMPLATE
void WBL_KMP::commit_update(const PendingUpdate& up, int count, ViaId* ids_out, int buf) noexcept {
  for (int e = 0; e < count; ++e) {
    const int f = up.edit_slot[to_index(e)];
    ViaId id = kNoVia;
    if (f >= 0 && up.listed(f)) {
      id = (static_cast<ViaId>(next_serial_) << 8) | static_cast<ViaId>(f + 1);
      next_serial_ = (next_serial_ + 1u) & 0xFFFFFFu;
      if (next_serial_ == 0u) next_serial_ = 1u;
      slots_[to_index(f)].id = id;
    }
    if (ids_out != nullptr) ids_out[e] = id;
  }
  for (int k = 0; k < up.n_list; ++k) active_[to_index(k)] = up.list[to_index(k)];
  n_active_ = up.n_list;
  cur_ = buf;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::insert_via(const Via& via, ViaId* id) noexcept {
  Edit e;
  e.kind = ViaEditKind::kUpsert;
  e.via = via;
  return apply(&e, 1, id);
}

WBL_KMP_TEMPLATE
Status WBL_KMP::replace_via(ViaId id, const Via& via, ViaId* new_id) noexcept {
  Edit e;
  e.kind = ViaEditKind::kReplace;
  e.target = id;
  e.via = via;
  return apply(&e, 1, new_id);
}

WBL_KMP_TEMPLATE
Status WBL_KMP::remove_via(ViaId id) noexcept {
  Edit e;
  e.kind = ViaEditKind::kRemove;
  e.target = id;
  return apply(&e, 1, nullptr);
}

WBL_KMP_TEMPLATE
Status WBL_KMP::remove_via_at(const Input& s) noexcept {
  if (!initialized_) return Status::kNotInitialized;
  if (!kmp_detail::all_finite(s)) return Status::kInvalidArgument;
  const ViaId id = find_via(s);
  if (id == kNoVia) return Status::kNotFound;
  return remove_via(id);
}

WBL_KMP_TEMPLATE
void WBL_KMP::clear_vias() noexcept {
  if (!initialized_) return;
  const int nxt = 1 - cur_;
  load_reference_weights(nxt);
  n_active_ = 0;
  cur_ = nxt;
}

WBL_KMP_TEMPLATE
ViaId WBL_KMP::via_id(int i) const noexcept {
  if (i < 0 || i >= n_active_) return kNoVia;
  return slots_[to_index(active_[to_index(i)])].id;
}

WBL_KMP_TEMPLATE
Status WBL_KMP::get_via(ViaId id, Via& out) const noexcept {
  const int slot = slot_of(id);
  if (slot < 0) return Status::kNotFound;
  const SlotData& sl = slots_[to_index(slot)];
  out.s = sl.s;
  out.mu = sl.mu_raw;
  out.sigma = sl.sigma_raw;
  out.observed = sl.observed_raw;
  return Status::kOk;
}

WBL_KMP_TEMPLATE
ViaId WBL_KMP::find_via(const Input& s) const noexcept {
  ViaId best = kNoVia;
  double best_d2 = config_.via_replace_tolerance * config_.via_replace_tolerance;
  for (int k = 0; k < n_active_; ++k) {
    const SlotData& sl = slots_[to_index(active_[to_index(k)])];
    const double d2 = sq_dist(sl.s, s);
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = sl.id;
    }
  }
  return best;
}

#undef WBL_KMP
#undef WBL_KMP_TEMPLATE

}  // namespace wbl::kmp
