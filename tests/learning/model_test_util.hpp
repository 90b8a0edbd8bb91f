#pragma once
// Helpers shared by the learning tests: synthetic models, raw file crafting, "object untouched" snapshots.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <new>
#include <random>
#include <vector>

#include "wbl/model/crc32.hpp"
#include "wbl/model/model.hpp"
#include "wbl/model/model_format.hpp"

namespace wbl::test {

/// A ModelImage in raw storage pre-filled with a byte pattern, so "not written" can be checked with memcmp over
/// the whole object (padding included).
class PatternedImage {
 public:
  PatternedImage() : raw_(new unsigned char[sizeof(model::ModelImage) + alignof(model::ModelImage)]) {
    void* p = raw_.get();
    std::size_t space = sizeof(model::ModelImage) + alignof(model::ModelImage);
    p = std::align(alignof(model::ModelImage), sizeof(model::ModelImage), p, space);
    std::memset(p, 0x5A, sizeof(model::ModelImage));
    img_ = new (p) model::ModelImage;  // default member initialisers write some fields; snapshot after
    snapshot_.assign(reinterpret_cast<const unsigned char*>(img_),
                     reinterpret_cast<const unsigned char*>(img_) + sizeof(model::ModelImage));
  }
  model::ModelImage& get() { return *img_; }
  [[nodiscard]] bool untouched() const {
    return std::memcmp(img_, snapshot_.data(), sizeof(model::ModelImage)) == 0;
  }

 private:
  std::unique_ptr<unsigned char[]> raw_;
  model::ModelImage* img_ = nullptr;
  std::vector<unsigned char> snapshot_;
};

inline void put_u16(std::vector<std::uint8_t>& b, std::size_t off, std::uint16_t v) {
  b[off] = static_cast<std::uint8_t>(v);
  b[off + 1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32(std::vector<std::uint8_t>& b, std::size_t off, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}
inline std::uint32_t get_u32(const std::vector<std::uint8_t>& b, std::size_t off) {
  return static_cast<std::uint32_t>(b[off]) | (static_cast<std::uint32_t>(b[off + 1]) << 8) |
         (static_cast<std::uint32_t>(b[off + 2]) << 16) | (static_cast<std::uint32_t>(b[off + 3]) << 24);
}
inline void put_f64(std::vector<std::uint8_t>& b, std::size_t off, double d) {
  std::uint64_t u;
  std::memcpy(&u, &d, 8);
  for (int i = 0; i < 8; ++i) b[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (8 * i));
}
/// Recomputes the trailing CRC (after deliberately editing a field), using the declared file size.
inline void fix_crc(std::vector<std::uint8_t>& b) {
  const std::uint32_t size = get_u32(b, model::format::kOffFileSize);
  put_u32(b, size - 4, model::crc32(b.data(), size - 4));
}

/// A self-consistent version-1 file with arbitrary dimensions/counts and all-zero values (valid framing and CRC),
/// for size-mismatch tests.
inline std::vector<std::uint8_t> raw_file(int t_in, int t_out, int t_count, int m_in, int m_out, int m_count) {
  namespace f = model::format;
  const std::size_t size = f::file_size(t_in, t_out, t_count, m_in, m_out, m_count);
  std::vector<std::uint8_t> b(size, 0);
  for (std::size_t i = 0; i < 4; ++i) b[i] = f::kMagic[i];
  put_u16(b, f::kOffVersion, f::kVersion);
  put_u32(b, f::kOffFileSize, static_cast<std::uint32_t>(size));
  put_u16(b, f::kOffTkmpInputDim, static_cast<std::uint16_t>(t_in));
  put_u16(b, f::kOffTkmpOutputDim, static_cast<std::uint16_t>(t_out));
  put_u16(b, f::kOffTkmpCount, static_cast<std::uint16_t>(t_count));
  put_u16(b, f::kOffMkmpInputDim, static_cast<std::uint16_t>(m_in));
  put_u16(b, f::kOffMkmpOutputDim, static_cast<std::uint16_t>(m_out));
  put_u16(b, f::kOffMkmpCount, static_cast<std::uint16_t>(m_count));
  fix_crc(b);
  return b;
}

/// A random but valid and physically plausible model (wbl/model/plausibility.hpp), seeded: increasing times 0.25 s
/// apart, means on random walks (EE path 0.35 m/s at most, EE velocity < 0.9 m/s, base < 0.3 m/s), SPD covariances
/// with variances ~1e-4 and condition < 20, M-KMP inputs along a path ~0.07 m apart (l = 0.1 m).
inline std::unique_ptr<model::ModelImage> random_model(std::uint64_t seed, int t_count = 100, int m_count = 50) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto m = std::make_unique<model::ModelImage>();
  m->tkmp_hyper = {0.5, 1.0, 1.0};
  m->mkmp_hyper = {0.1, 1.0, 2.0};
  m->tkmp.count = t_count;
  TkmpOutput walk;
  walk << 0.7, 0.0, 1.0, 0, 0, 0, 0.0, 0.0, 0.0;
  for (int n = 0; n < t_count; ++n) {
    auto& p = m->tkmp.points[static_cast<std::size_t>(n)];
    p.s(0) = 0.25 * n + 0.01 * (u(rng) + 1.0);
    for (int o = 0; o < kTkmpOutputDim; ++o) walk(o) += 0.05 * u(rng);
    p.mu = walk;
    for (int o = 3; o < 6; ++o) p.mu(o) = 0.5 * u(rng);  // velocities: not a walk
    TkmpCov a;
    for (int r = 0; r < kTkmpOutputDim; ++r)
      for (int c = 0; c < kTkmpOutputDim; ++c) a(r, c) = 0.01 * u(rng);
    const TkmpCov s = a * a.transpose() + 1e-4 * TkmpCov::Identity();
    p.sigma = 0.5 * (s + s.transpose());
  }
  m->mkmp.count = m_count;
  for (int n = 0; n < m_count; ++n) {
    auto& p = m->mkmp.points[static_cast<std::size_t>(n)];
    p.s = Vec3(0.5 + 0.07 * n, 0.3 * std::sin(0.2 * n) + 0.02 * u(rng), 1.0 + 0.02 * u(rng));
    for (int o = 0; o < 3; ++o) p.mu(o) = u(rng);
    Mat3 a;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) a(r, c) = 0.02 * u(rng);
    const Mat3 s = a * a.transpose() + 1e-5 * Mat3::Identity();
    p.sigma = 0.5 * (s + s.transpose());
  }
  m->mkmp_prior.offset = Vec3(-0.8, -0.1, 1.1);
  m->mkmp_prior.gain = Mat3::Zero();
  m->mkmp_prior.gain(0, 0) = 1.0;
  m->mkmp_prior.gain(1, 1) = 1.0;
  auto& t = m->task;
  t.t_pick = m->tkmp.points[static_cast<std::size_t>(t_count / 2)].s(0);
  t.t_place = m->tkmp.points[static_cast<std::size_t>(t_count - 5)].s(0);
  t.duration = m->tkmp.points[static_cast<std::size_t>(t_count - 1)].s(0) + 0.3;
  t.pick_position = Vec3(3.687, 0.423, 0.93);
  t.place_position = Vec3(3.73, 0.97, 0.93);
  t.contact_velocity = Vec3(0.056, 0.164, 0.072);
  t.base_at_pick = BaseVec(2.872, 0.480, 1.049);
  t.base_at_place = BaseVec(2.9, 0.62, 1.22);
  t.arm_mount_x = 0.3875;
  t.demo_count = 5;
  t.gmm_components = 24;
  return m;
}

/// Byte offset of T-KMP record n, and of its mu / sigma parts.
inline std::size_t tkmp_record(int n) {
  return model::format::kHeaderSize +
         8 * static_cast<std::size_t>(n) * model::format::record_reals(kTkmpInputDim, kTkmpOutputDim);
}
inline std::size_t mkmp_record(int t_count, int n) {
  return tkmp_record(t_count) +
         8 * static_cast<std::size_t>(n) * model::format::record_reals(kMkmpInputDim, kMkmpOutputDim);
}

}  // namespace wbl::test
