/// @file hqp_problem_gen.cpp
/// The seeded HQP problem generator's heavy parts (see wbl/bench/hqp_problem_gen.hpp).
#include "wbl/bench/hqp_problem_gen.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace wbl::hqp::testing {

Jac whole_body_jacobian(const Vec10& q, Eigen::Vector3d* tcp) {
  static constexpr double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  static constexpr double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  static constexpr double al[8] = {0, -M_PI / 2, M_PI / 2, M_PI / 2, -M_PI / 2, M_PI / 2, M_PI / 2, 0};
  const double cy = std::cos(q(2)), sy = std::sin(q(2));
  Eigen::Matrix4d t = Eigen::Matrix4d::Identity();
  t.block<3, 3>(0, 0) << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  t.block<3, 1>(0, 3) = Eigen::Vector3d(q(0), q(1), 0) + t.block<3, 3>(0, 0) * Eigen::Vector3d(0.3875, 0, 0.508);
  std::array<Eigen::Vector3d, 7> z{}, o{};
  for (int i = 0; i < 8; ++i) {
    const double th = i < 7 ? q(3 + i) : 0.0;
    Eigen::Matrix4d ti;
    const double ca = std::cos(al[i]), sa = std::sin(al[i]), ct = std::cos(th), st = std::sin(th);
    ti << ct, -st, 0, a[i], st * ca, ct * ca, -sa, -sa * d[i], st * sa, ct * sa, ca, ca * d[i], 0, 0, 0, 1;
    t = t * ti;
    if (i < 7) {
      z[static_cast<std::size_t>(i)] = t.block<3, 1>(0, 2);
      o[static_cast<std::size_t>(i)] = t.block<3, 1>(0, 3);
    }
  }
  const Eigen::Vector3d p = t.block<3, 1>(0, 3) + t.block<3, 3>(0, 0) * Eigen::Vector3d(0, 0, 0.1034);  // hand TCP
  if (tcp != nullptr) *tcp = p;
  Jac j = Jac::Zero();
  j(0, 0) = 1.0;
  j(1, 1) = 1.0;
  j(0, 2) = -(p(1) - q(1));
  j(1, 2) = p(0) - q(0);
  j(5, 2) = 1.0;
  for (int i = 0; i < 7; ++i) {
    j.block<3, 1>(0, 3 + i) = z[static_cast<std::size_t>(i)].cross(p - o[static_cast<std::size_t>(i)]);
    j.block<3, 1>(3, 3 + i) = z[static_cast<std::size_t>(i)];
  }
  return j;
}

void merged_box(const Vec10& q, const Vec10& qd_prev, Vec10& lo, Vec10& hi) {
  for (int i = 0; i < 10; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    lo(i) = std::max(-kVMax[ui], qd_prev(i) - kAMax[ui] * kDt);
    hi(i) = std::min(kVMax[ui], qd_prev(i) + kAMax[ui] * kDt);
    if (i >= 3) {
      lo(i) = std::max(lo(i), (kQMin[ui - 3] - q(i)) / kDt);
      hi(i) = std::min(hi(i), (kQMax[ui - 3] - q(i)) / kDt);
    }
  }
}

void Generator::state(Sample& s) {
  for (;;) {
    s.q(0) = uni(-3, 3);
    s.q(1) = uni(-3, 3);
    s.q(2) = uni(-M_PI, M_PI);
    for (int i = 0; i < 7; ++i) s.q(3 + i) = uni(kQMin[static_cast<std::size_t>(i)] + 0.05, kQMax[static_cast<std::size_t>(i)] - 0.05);
    for (int i = 0; i < 10; ++i) {
      const double v = kVMax[static_cast<std::size_t>(i)];
      const double u = uni(0, 1);
      s.qd_prev(i) = u < 0.015 ? v : (u < 0.03 ? -v : uni(-0.6, 0.6) * v);  // 3 % of joints at the speed limit
    }
    if (uni(0, 1) < 0.1) {  // 10 % of problems: one arm joint within two steps of a position limit
      const int j = static_cast<int>(uni(0, 7));
      const auto uj = static_cast<std::size_t>(j);
      const double delta = uni(0, 2.0 * kVMax[uj + 3] * kDt);
      const bool upper = uni(0, 1) < 0.5;
      s.q(3 + j) = upper ? kQMax[uj] - delta : kQMin[uj] + delta;
      const double reach = delta / kDt;  // keep the box consistent: the joint can still stop within the limit
      s.qd_prev(3 + j) = (upper ? 1.0 : -1.0) * uni(0, 1) * std::min(reach, kVMax[uj + 3]);
    }
    const Jac j = whole_body_jacobian(s.q);
    const Eigen::Matrix<double, 6, 6> jjt = j * j.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(jjt, Eigen::EigenvaluesOnly);
    if (std::sqrt(std::max(0.0, es.eigenvalues()(0))) < 0.02) continue;
    s.p.level<0>().a = j;
    merged_box(s.q, s.qd_prev, s.p.lo, s.p.hi);
    return;
  }
}

void Generator::targets(Sample& s, Family f) {
  const Jac& j = s.p.level<0>().a;
  Vec10 xf;
  if (f == Family::kSaturated) {
    const double k = uni(1.0, 4.0);
    for (int i = 0; i < 10; ++i) xf(i) = s.qd_prev(i) + k * kAMax[static_cast<std::size_t>(i)] * kDt * gauss();
  } else {
    for (int i = 0; i < 10; ++i) xf(i) = s.p.lo(i) + uni(0, 1) * (s.p.hi(i) - s.p.lo(i));
  }
  s.p.level<0>().b = j * xf;
  const double sc = std::exp(uni(std::log(0.05), std::log(30.0)));
  auto& l2 = s.p.level<1>();
  l2.a.setIdentity();
  for (int i = 0; i < 10; ++i) l2.b(i) = s.qd_prev(i) + sc * kAMax[static_cast<std::size_t>(i)] * kDt * gauss();
  if (f == Family::kAblation) {
    l2.a.topRows<3>().setZero();
    l2.b.head<3>().setZero();
  }
  s.p.x_tie.setZero();
}

}  // namespace wbl::hqp::testing
