#include "wbl/skill/skill_file.hpp"

#include <bit>
#include <cmath>

#include "wbl/index.hpp"
#include "wbl/model/crc32.hpp"

namespace wbl::skill {
namespace {

constexpr std::uint8_t kMagic[4] = {'W', 'B', 'L', 'S'};
constexpr std::size_t kOffVersion = 4, kOffReserved = 6, kOffFileSize = 8, kPreambleSize = 12, kCrcSize = 4;
constexpr std::size_t kBoxReals = 6;  // x_min, x_max, y_min, y_max, top_z, kind

std::uint16_t rd_u16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}
std::uint32_t rd_u32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
double rd_f64(const std::uint8_t* p) noexcept {
  std::uint64_t u = 0;
  for (int i = 7; i >= 0; --i) u = (u << 8) | p[i];
  return std::bit_cast<double>(u);
}
void wr_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void wr_u32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
void wr_f64(std::uint8_t* p, double v) noexcept {
  const auto u = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(u >> (8 * i));
}

/// Counts the scalar fields of the table.
struct FieldCounter {
  std::size_t n = 0;
  void operator()(const FieldSpec&, const bool&) noexcept { ++n; }
  void operator()(const FieldSpec&, const double&) noexcept { ++n; }
  void operator()(const FieldSpec&, const ArmVec&) noexcept { n += kArmDof; }
  void obstacles(const world::ObstacleMap&) noexcept {}
};

std::size_t scalar_count() noexcept {
  const SkillConfig c{};
  FieldCounter fc;
  visit_skill_fields(c, fc);
  return fc.n;
}

/// Reads the fields in table order; stops at the first malformed one (the range checks are validate()'s).
struct Reader {
  const std::uint8_t* d;
  std::size_t off = kPreambleSize;
  SkillError* err;
  Status status = Status::kOk;

  bool failed() const noexcept { return status != Status::kOk; }
  void fail(Status s, SkillProblem p, const char* field, double found, int index = -1) noexcept {
    status = s;
    if (err != nullptr) {
      *err = SkillError{};
      err->problem = p;
      err->field = field;
      err->index = index;
      err->offset = off;
      err->found = found;
    }
  }
  void operator()(const FieldSpec& f, bool& v) noexcept {
    if (failed()) return;
    const double x = rd_f64(d + off);
    if (!std::isfinite(x)) return fail(Status::kInvalidArgument, SkillProblem::kNonFinite, f.key, x);
    if (x != 0.0 && x != 1.0) return fail(Status::kInvalidConfig, SkillProblem::kNotAFlag, f.key, x);
    v = x == 1.0;
    off += 8;
  }
  void operator()(const FieldSpec& f, double& v) noexcept {
    if (failed()) return;
    v = rd_f64(d + off);
    if (!std::isfinite(v)) return fail(Status::kInvalidArgument, SkillProblem::kNonFinite, f.key, v);
    off += 8;
  }
  void operator()(const FieldSpec& f, ArmVec& v) noexcept {
    for (int j = 0; j < kArmDof; ++j) (*this)(f, v.coeffRef(j));
  }
  void obstacles(world::ObstacleMap& m) noexcept {
    if (failed()) return;
    const double count = rd_f64(d + off);
    if (!std::isfinite(count) || count < 0.0 || count > kObstacleCapacity || count != std::floor(count)) {
      return fail(Status::kInvalidConfig, SkillProblem::kBadObstacle, "obstacle_count", count);
    }
    m.count = static_cast<int>(count);
    off += 8;
    for (int i = 0; i < kObstacleCapacity; ++i) {
      double v[kBoxReals];
      for (std::size_t k = 0; k < kBoxReals; ++k) {
        v[k] = rd_f64(d + off + 8 * k);
        if (!std::isfinite(v[k])) return fail(Status::kInvalidArgument, SkillProblem::kNonFinite, "obstacle", v[k], i);
      }
      if (v[5] != 0.0 && v[5] != 1.0)
        return fail(Status::kInvalidConfig, SkillProblem::kBadObstacle, "obstacle", v[5], i);
      world::Obstacle& b = m.boxes[to_index(i)];
      b = world::Obstacle{v[0], v[1], v[2],
                          v[3], v[4], v[5] == 0.0 ? world::ObstacleKind::kTable : world::ObstacleKind::kWall};
      off += 8 * kBoxReals;
    }
  }
};

/// Writes the fields in table order.
struct Writer {
  std::uint8_t* d;
  std::size_t off = kPreambleSize;
  void operator()(const FieldSpec&, const bool& v) noexcept {
    wr_f64(d + off, v ? 1.0 : 0.0);
    off += 8;
  }
  void operator()(const FieldSpec&, const double& v) noexcept {
    wr_f64(d + off, v);
    off += 8;
  }
  void operator()(const FieldSpec& f, const ArmVec& v) noexcept {
    for (int j = 0; j < kArmDof; ++j) (*this)(f, v.coeff(j));
  }
  void obstacles(const world::ObstacleMap& m) noexcept {
    wr_f64(d + off, static_cast<double>(m.count));
    off += 8;
    for (int i = 0; i < kObstacleCapacity; ++i) {
      // Unused slots are written as zeros so equal configurations give equal files.
      const world::Obstacle b = i < m.count ? m.boxes[to_index(i)] : world::Obstacle{};
      const double v[kBoxReals] = {b.x_min, b.x_max, b.y_min,
                                   b.y_max, b.top_z, b.kind == world::ObstacleKind::kWall ? 1.0 : 0.0};
      for (std::size_t k = 0; k < kBoxReals; ++k) wr_f64(d + off + 8 * k, v[k]);
      off += 8 * kBoxReals;
    }
  }
};

}  // namespace

std::size_t skill_file_size() noexcept {
  return kPreambleSize + 8 * (scalar_count() + 1 + kBoxReals * kObstacleCapacity) + kCrcSize;
}

Status parse_skill(const std::uint8_t* data, std::size_t size, SkillConfig& out, SkillError* err) noexcept {
  auto fail = [err](Status s, SkillProblem p, const char* field, std::size_t offset, double expected,
                    double found) noexcept {
    if (err != nullptr) {
      *err = SkillError{};
      err->problem = p;
      err->field = field;
      err->offset = offset;
      err->min = expected;
      err->max = expected;
      err->found = found;
    }
    return s;
  };
  if (data == nullptr) return fail(Status::kInvalidArgument, SkillProblem::kNullInput, "data", 0, 0, 0);
  if (size < kPreambleSize) {
    return fail(Status::kTruncated, SkillProblem::kTruncated, "header", size, double(kPreambleSize), double(size));
  }
  for (std::size_t i = 0; i < 4; ++i) {
    if (data[i] != kMagic[i]) return fail(Status::kCorrupt, SkillProblem::kBadMagic, "header.magic", i, 0, data[i]);
  }
  const std::size_t declared = rd_u32(data + kOffFileSize);
  if (declared > size || declared < kPreambleSize + kCrcSize) {
    return fail(Status::kTruncated, SkillProblem::kTruncated, "header.file_size", kOffFileSize, double(declared),
                double(size));
  }
  const std::uint32_t crc = model::crc32(data, declared - kCrcSize);
  const std::uint32_t stored = rd_u32(data + declared - kCrcSize);
  if (crc != stored) {
    return fail(Status::kCorrupt, SkillProblem::kBadChecksum, "crc32", declared - kCrcSize, crc, stored);
  }
  const std::uint16_t version = rd_u16(data + kOffVersion);
  if (version != kSkillFormatVersion) {
    return fail(Status::kVersionMismatch, SkillProblem::kUnsupportedVersion, "header.version", kOffVersion,
                kSkillFormatVersion, version);
  }
  if (rd_u16(data + kOffReserved) != 0) {
    return fail(Status::kCorrupt, SkillProblem::kReservedNotZero, "header.reserved", kOffReserved, 0,
                rd_u16(data + kOffReserved));
  }
  if (declared != skill_file_size()) {
    return fail(Status::kCorrupt, SkillProblem::kBadFileSize, "header.file_size", kOffFileSize,
                double(skill_file_size()), double(declared));
  }
  SkillConfig c{};
  Reader r{data, kPreambleSize, err};
  visit_skill_fields(c, r);
  if (r.failed()) return r.status;
  if (const Status s = validate(c, err); s != Status::kOk) return s;
  out = c;
  if (err != nullptr) *err = SkillError{};
  return Status::kOk;
}

Status encode_skill(const SkillConfig& config, std::uint8_t* out, std::size_t capacity, std::size_t* written,
                    SkillError* err) noexcept {
  if (const Status s = validate(config, err); s != Status::kOk) return s;
  const std::size_t size = skill_file_size();
  if (out == nullptr || capacity < size) return Status::kCapacityExceeded;
  for (std::size_t i = 0; i < 4; ++i) out[i] = kMagic[i];
  wr_u16(out + kOffVersion, kSkillFormatVersion);
  wr_u16(out + kOffReserved, 0);
  wr_u32(out + kOffFileSize, static_cast<std::uint32_t>(size));
  Writer w{out};
  visit_skill_fields(config, w);
  wr_u32(out + size - kCrcSize, model::crc32(out, size - kCrcSize));
  if (written != nullptr) *written = size;
  return Status::kOk;
}

}  // namespace wbl::skill
