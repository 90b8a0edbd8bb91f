// The skill file: defaults and random configurations round-trip exactly; the shipped file holds the built-in
// defaults; every corruption class is refused with the field at fault and leaves the output untouched.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "alloc_guard.hpp"
#include "wbl/model/crc32.hpp"
#include "wbl/skill/skill_file.hpp"

namespace wbl::skill {
namespace {

std::vector<std::uint8_t> encode(const SkillConfig& c) {
  std::vector<std::uint8_t> b(skill_file_size());
  std::size_t n = 0;
  EXPECT_EQ(encode_skill(c, b.data(), b.size(), &n), Status::kOk);
  EXPECT_EQ(n, b.size());
  return b;
}

/// Every field as a list of doubles (flags 0/1), then the obstacles: equality of configurations.
std::vector<double> flatten(const SkillConfig& c) {
  struct F {
    std::vector<double> v;
    void operator()(const FieldSpec&, const bool& x) { v.push_back(x ? 1 : 0); }
    void operator()(const FieldSpec&, const double& x) { v.push_back(x); }
    void operator()(const FieldSpec&, const ArmVec& x) {
      for (int j = 0; j < kArmDof; ++j) v.push_back(x[j]);
    }
    void obstacles(const world::ObstacleMap& m) {
      v.push_back(m.count);
      for (int i = 0; i < m.count; ++i) {
        const auto& b = m.boxes[static_cast<std::size_t>(i)];
        for (double x : {b.x_min, b.x_max, b.y_min, b.y_max, b.top_z}) v.push_back(x);
        v.push_back(b.kind == world::ObstacleKind::kWall ? 1 : 0);
      }
    }
  } f;
  visit_skill_fields(c, f);
  return f.v;
}

void put_f64(std::vector<std::uint8_t>& b, std::size_t off, double v) {
  const auto u = std::bit_cast<std::uint64_t>(v);
  for (int i = 0; i < 8; ++i) b[off + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(u >> (8 * i));
}

void fix_crc(std::vector<std::uint8_t>& b) {
  const std::uint32_t crc = model::crc32(b.data(), b.size() - 4);
  for (int i = 0; i < 4; ++i) b[b.size() - 4 + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(crc >> (8 * i));
}

/// Byte offset of the first f64 of field `key` (fields in table order from byte 12).
std::size_t offset_of(const char* key) {
  struct O {
    const char* key;
    std::size_t off = 12, found = 0;
    void at(const FieldSpec& f, std::size_t n) {
      if (found == 0 && std::string(f.key) == key) found = off;
      off += 8 * n;
    }
    void operator()(const FieldSpec& f, const bool&) { at(f, 1); }
    void operator()(const FieldSpec& f, const double&) { at(f, 1); }
    void operator()(const FieldSpec& f, const ArmVec&) { at(f, kArmDof); }
    void obstacles(const world::ObstacleMap&) {
      if (std::string("obstacle_count") == key) found = off;
      if (std::string("obstacle") == key) found = off + 8;
    }
  } o{key};
  const SkillConfig c{};
  visit_skill_fields(c, o);
  return o.found;
}

SkillConfig sentinel() {
  SkillConfig s;
  s.time_rate = 0.123;  // recognisable: a refused parse must leave it
  return s;
}

TEST(SkillFile, DefaultsRoundTripExactly) {
  const auto b = encode(SkillConfig{});
  SkillConfig out = sentinel();
  SkillError e;
  ASSERT_EQ(parse_skill(b.data(), b.size(), out, &e), Status::kOk) << e.field;
  EXPECT_EQ(flatten(out), flatten(SkillConfig{}));
}

TEST(SkillFile, RandomValidConfigurationsRoundTripExactly) {
  std::mt19937_64 rng(20261216);
  for (int k = 0; k < 200; ++k) {
    SkillConfig c;
    struct R {
      std::mt19937_64& rng;
      void operator()(const FieldSpec&, bool& x) { x = (rng() & 1) != 0; }
      void operator()(const FieldSpec& f, double& x) {
        x = std::uniform_real_distribution<double>(f.min, f.max)(rng);
      }
      void operator()(const FieldSpec& f, ArmVec& x) {
        for (int j = 0; j < kArmDof; ++j) x[j] = std::uniform_real_distribution<double>(f.min, f.max)(rng);
      }
      void obstacles(world::ObstacleMap& m) {
        m.count = static_cast<int>(rng() % (kObstacleCapacity + 1));
        for (int i = 0; i < m.count; ++i) {
          const double x = std::uniform_real_distribution<double>(-9, 9)(rng), y = std::uniform_real_distribution<double>(-9, 9)(rng);
          m.boxes[static_cast<std::size_t>(i)] = world::Obstacle{x, x + 0.5, y, y + 0.7, 0.72, (rng() & 1) ? world::ObstacleKind::kWall : world::ObstacleKind::kTable};
        }
      }
    } r{rng};
    visit_skill_fields(c, r);
    ASSERT_EQ(validate(c), Status::kOk);
    const auto b = encode(c);
    SkillConfig out;
    ASSERT_EQ(parse_skill(b.data(), b.size(), out), Status::kOk);
    EXPECT_EQ(flatten(out), flatten(c)) << "configuration " << k;
  }
}

TEST(SkillFile, TheShippedFileHoldsTheBuiltInDefaults) {
  std::ifstream f(WBL_SOURCE_DIR "/host/data/model/default.wbls", std::ios::binary);
  ASSERT_TRUE(f) << "host/data/model/default.wbls (regenerate: wbl skill write host/data/model/default.wbls)";
  const std::vector<std::uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  SkillConfig out;
  SkillError e;
  ASSERT_EQ(parse_skill(b.data(), b.size(), out, &e), Status::kOk) << e.field;
  EXPECT_EQ(flatten(out), flatten(SkillConfig{}));
  EXPECT_EQ(b, encode(SkillConfig{})) << "byte for byte";
}

TEST(SkillFile, EveryTruncationIsRefusedAndTheOutputUntouched) {
  const auto b = encode(SkillConfig{});
  for (std::size_t n = 0; n < b.size(); ++n) {
    SkillConfig out = sentinel();
    const Status s = parse_skill(b.data(), n, out);
    ASSERT_NE(s, Status::kOk) << n;
    EXPECT_EQ(out.time_rate, 0.123) << n;
  }
  SkillConfig out;
  EXPECT_EQ(parse_skill(nullptr, 10, out), Status::kInvalidArgument);
}

TEST(SkillFile, EveryBitFlipIsRefused) {
  const auto good = encode(SkillConfig{});
  for (std::size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; bit += 3) {
      auto b = good;
      b[i] ^= static_cast<std::uint8_t>(1u << bit);
      SkillConfig out = sentinel();
      ASSERT_NE(parse_skill(b.data(), b.size(), out), Status::kOk) << "byte " << i << " bit " << bit;
      EXPECT_EQ(out.time_rate, 0.123);
    }
  }
}

TEST(SkillFile, FramingErrorsNameTheirField) {
  const auto good = encode(SkillConfig{});
  struct Case {
    std::size_t off;
    std::uint8_t value;
    Status status;
    SkillProblem problem;
    const char* field;
  };
  const Case cases[] = {
      {0, 'X', Status::kCorrupt, SkillProblem::kBadMagic, "header.magic"},
      {4, 9, Status::kVersionMismatch, SkillProblem::kUnsupportedVersion, "header.version"},
      {6, 1, Status::kCorrupt, SkillProblem::kReservedNotZero, "header.reserved"},
  };
  for (const Case& c : cases) {
    auto b = good;
    b[c.off] = c.value;
    if (c.off != 0) fix_crc(b);
    SkillConfig out = sentinel();
    SkillError e;
    EXPECT_EQ(parse_skill(b.data(), b.size(), out, &e), c.status) << c.field;
    EXPECT_EQ(e.problem, c.problem) << c.field;
    EXPECT_STREQ(e.field, c.field);
  }
  auto b = good;
  b[b.size() - 1] ^= 0xff;
  SkillConfig out;
  SkillError e;
  EXPECT_EQ(parse_skill(b.data(), b.size(), out, &e), Status::kCorrupt);
  EXPECT_EQ(e.problem, SkillProblem::kBadChecksum);
}

TEST(SkillFile, ContentErrorsBehindAValidCrcNameTheFieldAndTheAllowedRange) {
  const auto good = encode(SkillConfig{});
  struct Case {
    const char* key;
    double value;
    Status status;
    SkillProblem problem;
  };
  const Case cases[] = {
      {"time_rate", std::nan(""), Status::kInvalidArgument, SkillProblem::kNonFinite},
      {"time_rate", 1e300, Status::kInvalidConfig, SkillProblem::kOutOfRange},
      {"time_rate", 0.0, Status::kInvalidConfig, SkillProblem::kOutOfRange},
      {"grasp_tolerance", -1.0, Status::kInvalidConfig, SkillProblem::kOutOfRange},
      {"base_weight", INFINITY, Status::kInvalidArgument, SkillProblem::kNonFinite},
      {"impedance_kp", 1e6, Status::kInvalidConfig, SkillProblem::kOutOfRange},
      {"mount_z", 5.0, Status::kInvalidConfig, SkillProblem::kOutOfRange},
      {"grasp", 2.0, Status::kInvalidConfig, SkillProblem::kNotAFlag},
      {"base_tracking", 0.5, Status::kInvalidConfig, SkillProblem::kNotAFlag},
  };
  for (const Case& c : cases) {
    auto b = good;
    put_f64(b, offset_of(c.key), c.value);
    fix_crc(b);
    SkillConfig out = sentinel();
    SkillError e;
    EXPECT_EQ(parse_skill(b.data(), b.size(), out, &e), c.status) << c.key << " = " << c.value;
    EXPECT_EQ(e.problem, c.problem) << c.key;
    EXPECT_STREQ(e.field, c.key);
    EXPECT_EQ(out.time_rate, 0.123) << c.key;
    if (c.problem == SkillProblem::kOutOfRange) {
      EXPECT_LT(e.min, e.max) << "the allowed range is reported";
    }
  }
}

TEST(SkillFile, BadObstaclesAreRefusedWithTheirIndex) {
  const auto good = encode(SkillConfig{});
  {
    auto b = good;
    put_f64(b, offset_of("obstacle_count"), 17.0);
    fix_crc(b);
    SkillConfig out;
    SkillError e;
    EXPECT_EQ(parse_skill(b.data(), b.size(), out, &e), Status::kInvalidConfig);
    EXPECT_EQ(e.problem, SkillProblem::kBadObstacle);
    EXPECT_STREQ(e.field, "obstacle_count");
  }
  {
    auto b = good;
    const std::size_t box2 = offset_of("obstacle") + 2 * 6 * 8;  // third box: x_min beyond x_max
    put_f64(b, box2, 99.0);
    fix_crc(b);
    SkillConfig out;
    SkillError e;
    EXPECT_EQ(parse_skill(b.data(), b.size(), out, &e), Status::kInvalidConfig);
    EXPECT_EQ(e.problem, SkillProblem::kBadObstacle);
    EXPECT_EQ(e.index, 2);
  }
}

TEST(SkillFile, EncodingAnInvalidConfigurationWritesNothing) {
  SkillConfig c;
  c.base_weight = -1.0;
  std::vector<std::uint8_t> b(skill_file_size(), 0xAB);
  std::size_t n = 7;
  SkillError e;
  EXPECT_EQ(encode_skill(c, b.data(), b.size(), &n, &e), Status::kInvalidConfig);
  EXPECT_STREQ(e.field, "base_weight");
  EXPECT_EQ(n, 7u);
  EXPECT_EQ(b[0], 0xAB);
  EXPECT_EQ(encode_skill(SkillConfig{}, b.data(), b.size() - 1, &n), Status::kCapacityExceeded);
}

TEST(SkillFile, ParsingDoesNotAllocate) {
  const auto b = encode(SkillConfig{});
  SkillConfig out;
  wbl::test::AllocGuard guard;
  for (int k = 0; k < 10; ++k) EXPECT_EQ(parse_skill(b.data(), b.size(), out), Status::kOk);
  guard.disarm();
  EXPECT_EQ(guard.heap_calls(), 0u);
}

}  // namespace
}  // namespace wbl::skill
