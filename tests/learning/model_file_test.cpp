// Model file format v1: writer (tools/learning) <-> firmware parser (firmware/src/model).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "alloc_guard.hpp"
#include "model_test_util.hpp"
#include "wbl/learning/model_writer.hpp"
#include "wbl/model/plausibility.hpp"

namespace {

using wbl::Status;
using wbl::model::ModelError;
using wbl::model::ModelProblem;
using wbl::model::parse_model;
namespace f = wbl::model::format;

constexpr std::uint64_t kModelFileSeed = 20260212;

std::vector<std::uint8_t> valid_bytes() {
  static const std::vector<std::uint8_t> bytes = wbl::learning::encode_model(*wbl::test::random_model(kModelFileSeed));
  return bytes;
}

struct ParseResult {
  Status status;
  ModelError err;
  bool untouched;
};

ParseResult parse(const std::vector<std::uint8_t>& b, std::size_t size) {
  wbl::test::PatternedImage img;
  ModelError err;
  const Status s = parse_model(b.data(), size, img.get(), &err);
  return {s, err, img.untouched()};
}
ParseResult parse(const std::vector<std::uint8_t>& b) { return parse(b, b.size()); }

bool bit_equal(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <typename M>
bool bit_equal(const M& a, const M& b) {
  for (int i = 0; i < a.size(); ++i) {
    if (!bit_equal(a.data()[i], b.data()[i])) return false;
  }
  return true;
}

TEST(ModelFile, Crc32MatchesTheStandardCheckValue) {
  const char* s = "123456789";
  EXPECT_EQ(wbl::model::crc32(reinterpret_cast<const std::uint8_t*>(s), 9), 0xCBF43926u);
  // Running CRC over two chunks equals the one-shot CRC.
  const auto* p = reinterpret_cast<const std::uint8_t*>(s);
  EXPECT_EQ(wbl::model::crc32(p + 4, 5, wbl::model::crc32(p, 4)), 0xCBF43926u);
}

TEST(ModelFile, LayoutIsLittleEndianAsSpecified) {
  const auto b = valid_bytes();
  EXPECT_EQ(std::memcmp(b.data(), "WBLM", 4), 0);
  EXPECT_EQ(b[4], 1);  // version 1, little-endian u16
  EXPECT_EQ(b[5], 0);
  EXPECT_EQ(wbl::test::get_u32(b, f::kOffFileSize), b.size());
  EXPECT_EQ(b.size(), f::file_size(1, 9, 100, 3, 3, 50));
  EXPECT_EQ(b[f::kOffTkmpOutputDim], 9);
  EXPECT_EQ(b[f::kOffTkmpCount], 100);
  EXPECT_EQ(b[f::kOffMkmpCount], 50);
  // First T-KMP input (a little-endian binary64) and the trailing CRC.
  const auto m = wbl::test::random_model(kModelFileSeed);
  double s0;
  std::uint64_t u = 0;
  for (int i = 7; i >= 0; --i) u = (u << 8) | b[f::kHeaderSize + static_cast<std::size_t>(i)];
  std::memcpy(&s0, &u, 8);
  EXPECT_TRUE(bit_equal(s0, m->tkmp.points[0].s(0)));
  EXPECT_EQ(wbl::test::get_u32(b, b.size() - 4), wbl::model::crc32(b.data(), b.size() - 4));
}

TEST(ModelFile, RoundTripIsBitExact) {
  const auto m = wbl::test::random_model(kModelFileSeed);
  const auto bytes = wbl::learning::encode_model(*m);
  auto out = std::make_unique<wbl::model::ModelImage>();
  ModelError err;
  ASSERT_EQ(parse_model(bytes.data(), bytes.size(), *out, &err), Status::kOk) << wbl::model::to_string(err.problem);
  EXPECT_EQ(err.problem, ModelProblem::kNone);
  ASSERT_EQ(out->tkmp.count, m->tkmp.count);
  ASSERT_EQ(out->mkmp.count, m->mkmp.count);
  for (int n = 0; n < m->tkmp.count; ++n) {
    const auto& a = m->tkmp.points[static_cast<std::size_t>(n)];
    const auto& b = out->tkmp.points[static_cast<std::size_t>(n)];
    EXPECT_TRUE(bit_equal(a.s, b.s) && bit_equal(a.mu, b.mu) && bit_equal(a.sigma, b.sigma)) << "tkmp point " << n;
  }
  for (int n = 0; n < m->mkmp.count; ++n) {
    const auto& a = m->mkmp.points[static_cast<std::size_t>(n)];
    const auto& b = out->mkmp.points[static_cast<std::size_t>(n)];
    EXPECT_TRUE(bit_equal(a.s, b.s) && bit_equal(a.mu, b.mu) && bit_equal(a.sigma, b.sigma)) << "mkmp point " << n;
  }
  EXPECT_TRUE(bit_equal(out->mkmp_prior.offset, m->mkmp_prior.offset));
  EXPECT_TRUE(bit_equal(out->mkmp_prior.gain, m->mkmp_prior.gain));
  EXPECT_TRUE(bit_equal(out->tkmp_hyper.length_scale, m->tkmp_hyper.length_scale));
  EXPECT_TRUE(bit_equal(out->mkmp_hyper.lambda2, m->mkmp_hyper.lambda2));
  EXPECT_TRUE(bit_equal(out->task.t_pick, m->task.t_pick));
  EXPECT_TRUE(bit_equal(out->task.contact_velocity, m->task.contact_velocity));
  EXPECT_TRUE(bit_equal(out->task.base_at_place, m->task.base_at_place));
  EXPECT_EQ(out->task.demo_count, 5u);
  EXPECT_EQ(out->task.gmm_components, 24u);
  // Re-encoding the decoded image reproduces the file byte for byte.
  EXPECT_EQ(wbl::learning::encode_model(*out), bytes);
}

TEST(ModelFile, TrailingBytesAfterTheDeclaredSizeAreIgnored) {
  auto b = valid_bytes();
  b.resize(b.size() + 100, 0xEE);
  EXPECT_EQ(parse(b).status, Status::kOk);
}

TEST(ModelFile, EveryFlippedByteIsRefusedAndLeavesTheImageUntouched) {
  auto b = valid_bytes();
  wbl::test::PatternedImage img;  // reused: a refused parse writes nothing, so the snapshot stays valid
  int checked = 0;
  for (std::size_t i = 0; i < b.size(); i += (i < f::kHeaderSize + 64 ? 1 : 13)) {
    const auto mask = static_cast<std::uint8_t>(1u << (i % 8));
    b[i] ^= mask;
    ModelError err;
    const Status status = parse_model(b.data(), b.size(), img.get(), &err);
    b[i] ^= mask;
    ASSERT_TRUE(img.untouched()) << "byte " << i;
    if (i >= f::kOffFileSize && i < f::kOffFileSize + 4) {
      // A corrupted size field either claims more bytes than available or moves the CRC.
      EXPECT_TRUE(status == Status::kTruncated || status == Status::kCorrupt) << "byte " << i;
    } else if (i < 4) {
      EXPECT_EQ(status, Status::kCorrupt);
      EXPECT_EQ(err.problem, ModelProblem::kBadMagic) << "byte " << i;
    } else {
      ASSERT_EQ(status, Status::kCorrupt) << "byte " << i;
      EXPECT_EQ(err.problem, ModelProblem::kBadChecksum) << "byte " << i;
    }
    ++checked;
  }
  EXPECT_GT(checked, 3000);
}

TEST(ModelFile, TruncationAtAnyOffsetIsRefusedAsTruncated) {
  const auto good = valid_bytes();
  for (std::size_t size = 0; size < good.size(); size += (size < 400 ? 1 : 211)) {
    const ParseResult r = parse(good, size);
    ASSERT_TRUE(r.untouched) << "size " << size;
    ASSERT_EQ(r.status, Status::kTruncated) << "size " << size;
    EXPECT_EQ(r.err.problem, ModelProblem::kTruncated);
    EXPECT_EQ(r.err.found, static_cast<double>(size));
  }
  const ParseResult last = parse(good, good.size() - 1);
  EXPECT_EQ(last.status, Status::kTruncated);
  EXPECT_EQ(last.err.expected, static_cast<double>(good.size()));
}

TEST(ModelFile, WrongMagicIsCorrupt) {
  auto b = valid_bytes();
  b[0] = 'X';
  const ParseResult r = parse(b);
  EXPECT_EQ(r.status, Status::kCorrupt);
  EXPECT_EQ(r.err.problem, ModelProblem::kBadMagic);
  EXPECT_STREQ(r.err.field, "header.magic");
  EXPECT_TRUE(r.untouched);
}

TEST(ModelFile, OtherFormatVersionWithValidCrcIsAVersionMismatch) {
  auto b = valid_bytes();
  wbl::test::put_u16(b, f::kOffVersion, 2);
  wbl::test::fix_crc(b);
  const ParseResult r = parse(b);
  EXPECT_EQ(r.status, Status::kVersionMismatch);
  EXPECT_EQ(r.err.problem, ModelProblem::kUnsupportedVersion);
  EXPECT_STREQ(r.err.field, "header.format_version");
  EXPECT_EQ(r.err.expected, 1.0);
  EXPECT_EQ(r.err.found, 2.0);
  EXPECT_TRUE(r.untouched);
}

TEST(ModelFile, ModelOfOtherSizesIsASizeMismatch) {
  struct Case {
    int t_in, t_out, t_count, m_in, m_out, m_count;
    ModelProblem problem;
    const char* field;
  };
  const Case cases[] = {
      {1, 6, 100, 3, 3, 50, ModelProblem::kDimensionMismatch, "tkmp.output_dim"},
      {2, 9, 100, 3, 3, 50, ModelProblem::kDimensionMismatch, "tkmp.input_dim"},
      {1, 9, 100, 2, 3, 50, ModelProblem::kDimensionMismatch, "mkmp.input_dim"},
      {1, 9, 100, 3, 4, 50, ModelProblem::kDimensionMismatch, "mkmp.output_dim"},
      {1, 9, wbl::kTkmpReferenceCapacity + 1, 3, 3, 50, ModelProblem::kCountOutOfRange, "tkmp.count"},
      {1, 9, 0, 3, 3, 50, ModelProblem::kCountOutOfRange, "tkmp.count"},
      {1, 9, 100, 3, 3, wbl::kMkmpReferenceCapacity + 1, ModelProblem::kCountOutOfRange, "mkmp.count"},
      {1, 9, 100, 3, 3, 0, ModelProblem::kCountOutOfRange, "mkmp.count"},
  };
  for (const auto& c : cases) {
    const ParseResult r = parse(wbl::test::raw_file(c.t_in, c.t_out, c.t_count, c.m_in, c.m_out, c.m_count));
    EXPECT_EQ(r.status, Status::kSizeMismatch) << c.field;
    EXPECT_EQ(r.err.problem, c.problem) << c.field;
    EXPECT_STREQ(r.err.field, c.field);
    EXPECT_TRUE(r.untouched);
  }
  // Declared size disagreeing with the counts (valid CRC): a framing error.
  auto b = valid_bytes();
  wbl::test::put_u16(b, f::kOffMkmpCount, 49);
  wbl::test::fix_crc(b);
  const ParseResult r = parse(b);
  EXPECT_EQ(r.status, Status::kCorrupt);
  EXPECT_EQ(r.err.problem, ModelProblem::kBadFileSize);
}

TEST(ModelFile, NanOrInfPayloadWithValidCrcIsAnInvalidArgument) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  struct Where {
    std::size_t off;
    const char* field;
    int index;
  };
  const Where where[] = {{wbl::test::tkmp_record(17) + 8 * 3, "tkmp.mu", 17},
                         {wbl::test::tkmp_record(42) + 8 * 20, "tkmp.sigma", 42},
                         {wbl::test::tkmp_record(3), "tkmp.s", 3},
                         {wbl::test::mkmp_record(100, 7) + 8, "mkmp.s", 7},
                         {f::kOffPriorGain + 8, "mkmp.prior", -1},
                         {f::kOffContactVelocity, "task", -1}};
  for (double v : bad) {
    for (const auto& w : where) {
      auto b = valid_bytes();
      wbl::test::put_f64(b, w.off, v);
      wbl::test::fix_crc(b);
      const ParseResult r = parse(b);
      EXPECT_EQ(r.status, Status::kInvalidArgument) << w.field;
      EXPECT_EQ(r.err.problem, ModelProblem::kNonFinite) << w.field;
      EXPECT_STREQ(r.err.field, w.field);
      EXPECT_EQ(r.err.index, w.index);
      EXPECT_EQ(r.err.offset, w.off);
      EXPECT_TRUE(r.untouched);
    }
  }
}

TEST(ModelFile, NonPositiveDefiniteCovarianceWithValidCrcIsAnInvalidArgument) {
  // T-KMP point 5: Sigma(0,0) = -1e-3 (upper-triangle entry 0). M-KMP point 9: Sigma(0,1) = 10 (not PD).
  for (const auto& [off, field, index] :
       {std::tuple<std::size_t, const char*, int>{wbl::test::tkmp_record(5) + 8 * 10, "tkmp.sigma", 5},
        std::tuple<std::size_t, const char*, int>{wbl::test::mkmp_record(100, 9) + 8 * 7, "mkmp.sigma", 9}}) {
    auto b = valid_bytes();
    wbl::test::put_f64(b, off, std::string(field) == "tkmp.sigma" ? -1e-3 : 10.0);
    wbl::test::fix_crc(b);
    const ParseResult r = parse(b);
    EXPECT_EQ(r.status, Status::kInvalidArgument) << field;
    EXPECT_EQ(r.err.problem, ModelProblem::kNotPositiveDefinite) << field;
    EXPECT_STREQ(r.err.field, field);
    EXPECT_EQ(r.err.index, index);
    EXPECT_TRUE(r.untouched);
  }
}

TEST(ModelFile, BadValuesWithValidCrcNameTheProblem) {
  {  // T-KMP times not increasing
    auto b = valid_bytes();
    wbl::test::put_f64(b, wbl::test::tkmp_record(30), 0.0);
    wbl::test::fix_crc(b);
    const ParseResult r = parse(b);
    EXPECT_EQ(r.status, Status::kInvalidArgument);
    EXPECT_EQ(r.err.problem, ModelProblem::kInputsNotIncreasing);
    EXPECT_EQ(r.err.index, 30);
  }
  {  // non-positive length scale
    auto b = valid_bytes();
    wbl::test::put_f64(b, f::kOffMkmpHyper, -0.1);
    wbl::test::fix_crc(b);
    const ParseResult r = parse(b);
    EXPECT_EQ(r.status, Status::kInvalidArgument);
    EXPECT_EQ(r.err.problem, ModelProblem::kBadHyperParameter);
    EXPECT_STREQ(r.err.field, "mkmp.hyper.length_scale");
  }
  {  // pick after place
    auto b = valid_bytes();
    const auto m = wbl::test::random_model(kModelFileSeed);
    wbl::test::put_f64(b, f::kOffTask + 8, m->task.t_pick - 1.0);
    wbl::test::fix_crc(b);
    const ParseResult r = parse(b);
    EXPECT_EQ(r.status, Status::kInvalidArgument);
    EXPECT_EQ(r.err.problem, ModelProblem::kBadMetadata);
    EXPECT_STREQ(r.err.field, "task.t_place");
  }
  {  // reserved field
    auto b = valid_bytes();
    wbl::test::put_u32(b, f::kOffReserved1, 7);
    wbl::test::fix_crc(b);
    EXPECT_EQ(parse(b).status, Status::kCorrupt);
  }
  {  // null input
    auto img = std::make_unique<wbl::model::ModelImage>();
    ModelError err;
    EXPECT_EQ(parse_model(nullptr, 100, *img, &err), Status::kInvalidArgument);
    EXPECT_EQ(err.problem, ModelProblem::kNullInput);
  }
}

// ---- Plausibility: finite but absurd content with a valid CRC (written by the model writer) ----------------------
namespace {
namespace pl = wbl::model::plausible;
using wbl::model::ModelImage;
using wbl::Mat3;
using wbl::TkmpCov;
using wbl::Vec3;

struct AbsurdCase {
  const char* what;                   // the wording
  void (*edit)(ModelImage&);          // makes the model absurd
  ModelProblem problem;
  const char* field;
  int index;
  double bound;                       // ModelError::expected: the bound that was crossed
};

ModelImage& mu_all(ModelImage& m, int o, double v) {
  for (int n = 0; n < m.tkmp.count; ++n) m.tkmp.points[static_cast<std::size_t>(n)].mu(o) = v;
  return m;
}

const AbsurdCase kAbsurd[] = {
    {"T-KMP mean of 1e300", [](ModelImage& m) { m.tkmp.points[7].mu.setConstant(1e300); },
     ModelProblem::kImplausibleValue, "tkmp.mu.ee_position", 7, pl::kWorkspaceHalfExtent},
    {"every EE x at 1e6 m", [](ModelImage& m) { mu_all(m, 0, 1e6); }, ModelProblem::kImplausibleValue,
     "tkmp.mu.ee_position", 0, pl::kWorkspaceHalfExtent},
    {"EE below the floor", [](ModelImage& m) { m.tkmp.points[3].mu(2) = -2.0; }, ModelProblem::kImplausibleValue,
     "tkmp.mu.ee_position", 3, pl::kEeMinZ},
    {"T-KMP mean EE velocity 100 m/s", [](ModelImage& m) { m.tkmp.points[9].mu(4) = 100.0; },
     ModelProblem::kImplausibleValue, "tkmp.mu.ee_velocity", 9, pl::kMaxEeSpeed},
    {"base 1e6 m away", [](ModelImage& m) { mu_all(m, 7, 1e6); }, ModelProblem::kImplausibleValue,
     "tkmp.mu.base_position", 0, pl::kWorkspaceHalfExtent},
    {"base yaw in degrees (1000)", [](ModelImage& m) { m.tkmp.points[0].mu(8) = 1000.0; },
     ModelProblem::kImplausibleValue, "tkmp.mu.base_yaw", 0, pl::kMaxYaw},
    {"EE path jumps 5 m in 0.25 s", [](ModelImage& m) { m.tkmp.points[40].mu(1) += 5.0; },
     ModelProblem::kImplausibleValue, "tkmp.mu.ee_path_speed", 40, pl::kMaxEeSpeed},
    {"base path jumps 5 m in 0.25 s", [](ModelImage& m) { m.tkmp.points[60].mu(6) += 5.0; },
     ModelProblem::kImplausibleValue, "tkmp.mu.base_path_speed", 60, pl::kMaxBaseSpeed},
    {"base turns 3 rad in 0.25 s", [](ModelImage& m) { m.tkmp.points[61].mu(8) += 3.0; },
     ModelProblem::kImplausibleValue, "tkmp.mu.base_yaw_rate", 61, pl::kMaxBaseYawRate},
    {"contact velocity 1e6 m/s", [](ModelImage& m) { m.task.contact_velocity = Vec3(1e6, 0, 0); },
     ModelProblem::kImplausibleValue, "task.contact_velocity", -1, pl::kMaxEeSpeed},
    {"prior gain 1e6", [](ModelImage& m) { m.mkmp_prior.gain(1, 1) = 1e6; }, ModelProblem::kImplausibleValue,
     "mkmp.prior.gain", -1, pl::kMaxPriorGain},
    {"prior offset 1e6", [](ModelImage& m) { m.mkmp_prior.offset(0) = 1e6; }, ModelProblem::kImplausibleValue,
     "mkmp.prior.offset", -1, pl::kWorkspaceHalfExtent},
    {"T-KMP Sigma = 1e300 I", [](ModelImage& m) { m.tkmp.points[11].sigma = 1e300 * TkmpCov::Identity(); },
     ModelProblem::kImplausibleValue, "tkmp.sigma", 11, pl::kMaxVariance},
    {"M-KMP Sigma = 1e300 I", [](ModelImage& m) { m.mkmp.points[4].sigma = 1e300 * Mat3::Identity(); },
     ModelProblem::kImplausibleValue, "mkmp.sigma", 4, pl::kMaxVariance},
    {"T-KMP variance 1e-20", [](ModelImage& m) { m.tkmp.points[2].sigma = 1e-20 * TkmpCov::Identity(); },
     ModelProblem::kImplausibleValue, "tkmp.sigma", 2, pl::kMinVariance},
    {"Sigma conditioned 1e14",
     [](ModelImage& m) {
       TkmpCov s = TkmpCov::Identity();
       s(0, 0) = 1e-12;
       s(1, 1) = 100.0;
       m.tkmp.points[5].sigma = s;
     },
     ModelProblem::kIllConditioned, "tkmp.sigma", 5, pl::kMaxConditionBound},
    {"T-KMP kernel length 1e-12 s", [](ModelImage& m) { m.tkmp_hyper.length_scale = 1e-12; },
     ModelProblem::kBadHyperParameter, "tkmp.hyper.length_scale", -1, pl::kMinTkmpLength},
    {"T-KMP kernel length 1e300 s", [](ModelImage& m) { m.tkmp_hyper.length_scale = 1e300; },
     ModelProblem::kBadHyperParameter, "tkmp.hyper.length_scale", -1, pl::kMaxLengthToExtent * pl::kMaxTimeSpan},
    {"T-KMP kernel length 0.01 s (< 1/4 of the 0.25 s spacing)",
     [](ModelImage& m) { m.tkmp_hyper.length_scale = 0.01; }, ModelProblem::kBadHyperParameter,
     "tkmp.hyper.length_scale", -1, std::nan("")},
    {"T-KMP kernel length 1000 s (> 10 spans)", [](ModelImage& m) { m.tkmp_hyper.length_scale = 1000.0; },
     ModelProblem::kBadHyperParameter, "tkmp.hyper.length_scale", -1, std::nan("")},
    {"M-KMP kernel length 1e-12 m", [](ModelImage& m) { m.mkmp_hyper.length_scale = 1e-12; },
     ModelProblem::kBadHyperParameter, "mkmp.hyper.length_scale", -1, pl::kMinMkmpLength},
    {"M-KMP kernel length 1e300 m", [](ModelImage& m) { m.mkmp_hyper.length_scale = 1e300; },
     ModelProblem::kBadHyperParameter, "mkmp.hyper.length_scale", -1, std::nan("")},
    {"M-KMP kernel length 0.005 m (< 1/4 of the 0.07 m input spacing)",
     [](ModelImage& m) { m.mkmp_hyper.length_scale = 0.005; }, ModelProblem::kBadHyperParameter,
     "mkmp.hyper.length_scale", -1, std::nan("")},
    {"lambda 1e300", [](ModelImage& m) { m.tkmp_hyper.lambda1 = 1e300; }, ModelProblem::kBadHyperParameter,
     "tkmp.hyper.lambda1", -1, pl::kMaxLambda},
    {"lambda 1e-300", [](ModelImage& m) { m.mkmp_hyper.lambda2 = 1e-300; }, ModelProblem::kBadHyperParameter,
     "mkmp.hyper.lambda2", -1, pl::kMinLambda},
    {"time span of 1e300 s", [](ModelImage& m) { m.tkmp.points[static_cast<std::size_t>(m.tkmp.count - 1)].s(0) = 1e300; },
     ModelProblem::kImplausibleValue, "tkmp.s", 99, pl::kMaxTimeSpan},
    {"negative times",
     [](ModelImage& m) {
       for (int n = 0; n < m.tkmp.count; ++n) m.tkmp.points[static_cast<std::size_t>(n)].s(0) -= 10.0;
       m.task.t_pick -= 10.0;
       m.task.t_place -= 10.0;
     },
     ModelProblem::kImplausibleValue, "tkmp.s", 0, 0.0},
    {"unsorted times", [](ModelImage& m) { std::swap(m.tkmp.points[20].s(0), m.tkmp.points[21].s(0)); },
     ModelProblem::kInputsNotIncreasing, "tkmp.s", 21, std::nan("")},
    {"two T-KMP times 1 us apart", [](ModelImage& m) { m.tkmp.points[31].s(0) = m.tkmp.points[30].s(0) + 1e-6; },
     ModelProblem::kInputsTooClose, "tkmp.s", 31, pl::kMinSeparationToLength * 0.5},
    {"50 identical M-KMP inputs",
     [](ModelImage& m) {
       for (int n = 0; n < m.mkmp.count; ++n) m.mkmp.points[static_cast<std::size_t>(n)].s = Vec3(1.0, 0.0, 1.0);
     },
     ModelProblem::kInputsTooClose, "mkmp.s", 1, pl::kMinSeparationToLength * 0.1},
    {"M-KMP input under the floor", [](ModelImage& m) { m.mkmp.points[8].s(2) = -3.0; },
     ModelProblem::kImplausibleValue, "mkmp.s", 8, pl::kEeMinZ},
    {"M-KMP base pose 1e6 m away", [](ModelImage& m) { m.mkmp.points[9].mu(1) = -1e6; },
     ModelProblem::kImplausibleValue, "mkmp.mu.base_position", 9, -pl::kWorkspaceHalfExtent},
    {"gmm_components = 0", [](ModelImage& m) { m.task.gmm_components = 0; }, ModelProblem::kBadMetadata,
     "task.gmm_components", -1, pl::kMinGmmComponents},
    {"gmm_components = 1e6", [](ModelImage& m) { m.task.gmm_components = 1000000; }, ModelProblem::kBadMetadata,
     "task.gmm_components", -1, pl::kMaxGmmComponents},
    {"duration 1e300 s", [](ModelImage& m) { m.task.duration = 1e300; }, ModelProblem::kImplausibleValue,
     "task.duration", -1, pl::kMaxTimeSpan},
    {"pick point 1e6 m away", [](ModelImage& m) { m.task.pick_position(0) = 1e6; }, ModelProblem::kImplausibleValue,
     "task.pick_position", -1, pl::kWorkspaceHalfExtent},
    {"base at place 1e6 m away", [](ModelImage& m) { m.task.base_at_place(1) = 1e6; },
     ModelProblem::kImplausibleValue, "task.base_at_place", -1, pl::kWorkspaceHalfExtent},
    {"arm mounted 5 m from the base", [](ModelImage& m) { m.task.arm_mount_x = 5.0; },
     ModelProblem::kImplausibleValue, "task.arm_mount_x", -1, pl::kMaxArmMountX},
};
}  // namespace

TEST(ModelFile, FiniteButAbsurdContentWithAValidCrcIsRefusedNamingTheField) {
  for (const AbsurdCase& c : kAbsurd) {
    auto m = wbl::test::random_model(kModelFileSeed);
    c.edit(*m);
    const ParseResult r = parse(wbl::learning::encode_model(*m));
    EXPECT_EQ(r.status, Status::kInvalidArgument) << c.what;
    EXPECT_EQ(r.err.problem, c.problem) << c.what << ": " << wbl::model::to_string(r.err.problem);
    EXPECT_STREQ(r.err.field, c.field) << c.what;
    EXPECT_EQ(r.err.index, c.index) << c.what;
    if (!std::isnan(c.bound)) {
      EXPECT_DOUBLE_EQ(r.err.expected, c.bound) << c.what;
    }
    EXPECT_TRUE(r.untouched) << c.what;
  }
}

TEST(ModelFile, RelativeKernelLengthBoundsFollowTheInputs) {
  // T-KMP: spacing ~0.25 s over a ~25 s span; M-KMP: ~0.07 m neighbours over ~3.5 m. The refusal names the bound.
  auto m = wbl::test::random_model(kModelFileSeed);
  const double span = m->tkmp.points[99].s(0) - m->tkmp.points[0].s(0);
  m->tkmp_hyper.length_scale = 0.01;
  ParseResult r = parse(wbl::learning::encode_model(*m));
  EXPECT_DOUBLE_EQ(r.err.expected, pl::kMinLengthToSpacing * span / 99);
  m->tkmp_hyper.length_scale = 1000.0;
  r = parse(wbl::learning::encode_model(*m));
  EXPECT_DOUBLE_EQ(r.err.expected, pl::kMaxLengthToExtent * span);
  m->tkmp_hyper.length_scale = 0.5;
  m->mkmp_hyper.length_scale = 1e300;
  r = parse(wbl::learning::encode_model(*m));
  EXPECT_DOUBLE_EQ(r.err.expected, pl::kMaxLengthToExtent * (4.0 * pl::kWorkspaceHalfExtent + pl::kEeMaxZ - pl::kEeMinZ));
  m->mkmp_hyper.length_scale = 50.0;  // inside the absolute range, > 10 x the ~3.5 m input extent
  r = parse(wbl::learning::encode_model(*m));
  EXPECT_EQ(r.err.problem, ModelProblem::kBadHyperParameter);
  EXPECT_GT(r.err.expected, 10 * 3.0);
  EXPECT_LT(r.err.expected, 10 * 4.0);
}

TEST(ModelFile, PlausibilityBoundsAreInclusiveAndTheNextValueIsRefused) {
  // At the bound: accepted; just beyond: refused. So the checks are exactly the documented ranges.
  auto m = wbl::test::random_model(kModelFileSeed);
  m->task.contact_velocity = Vec3(0.0, pl::kMaxEeSpeed, 0.0);
  m->task.arm_mount_x = -pl::kMaxArmMountX;
  m->task.gmm_components = pl::kMaxGmmComponents;
  m->tkmp_hyper.lambda1 = pl::kMaxLambda;
  m->tkmp.points[0].s(0) = 0.0;
  EXPECT_EQ(parse(wbl::learning::encode_model(*m)).status, Status::kOk);
  m->task.contact_velocity(1) = std::nextafter(pl::kMaxEeSpeed, 2.0);
  const ParseResult r = parse(wbl::learning::encode_model(*m));
  EXPECT_EQ(r.err.problem, ModelProblem::kImplausibleValue);
  EXPECT_STREQ(r.err.field, "task.contact_velocity");
  EXPECT_DOUBLE_EQ(r.err.found, std::nextafter(pl::kMaxEeSpeed, 2.0));
}

TEST(ModelFile, ParserDoesNotAllocate) {
  const auto good = valid_bytes();
  auto bad = good;
  bad[1000] ^= 0xFF;
  auto img = std::make_unique<wbl::model::ModelImage>();
  ModelError err;
  wbl::test::AllocGuard guard;
  const Status s1 = parse_model(good.data(), good.size(), *img, &err);
  const Status s2 = parse_model(bad.data(), bad.size(), *img, &err);
  const Status s3 = parse_model(good.data(), 100, *img, &err);
  guard.disarm();
  EXPECT_EQ(s1, Status::kOk);
  EXPECT_EQ(s2, Status::kCorrupt);
  EXPECT_EQ(s3, Status::kTruncated);
  EXPECT_EQ(guard.heap_calls(), 0u);
  EXPECT_EQ(guard.eigen_violations(), 0u);
}

TEST(ModelFile, GeneratedCppArrayHoldsTheFileBytes) {
  const auto b = valid_bytes();
  const std::string path = ::testing::TempDir() + "wbl_model_array.hpp";
  std::string err;
  ASSERT_TRUE(wbl::learning::write_cpp_array(path, b, "kTestModel", &err)) << err;
  std::vector<std::uint8_t> text;
  ASSERT_TRUE(wbl::learning::read_bytes(path, text, &err));
  const std::string s(text.begin(), text.end());
  EXPECT_NE(s.find("kTestModel_size = " + std::to_string(b.size()) + ";"), std::string::npos);
  // Parse the hex literals back and compare.
  std::vector<std::uint8_t> back;
  for (std::size_t p = s.find("= {"); (p = s.find("0x", p)) != std::string::npos; p += 4) {
    back.push_back(static_cast<std::uint8_t>(std::stoul(s.substr(p + 2, 2), nullptr, 16)));
  }
  EXPECT_EQ(back, b);
}

}  // namespace
