// The out-of-demonstration measure on the shipped M-KMP: small at the demonstrated pick A and place B, larger at
// the targets the paper calls "outside the demonstrations region" (§3.3.2, §3.3.3).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "shipped_model_util.hpp"
#include "wbl/world/demonstration_novelty.hpp"

namespace {

using wbl::MkmpInput;
using wbl::Status;

TEST(ShippedModelNovelty, DemonstratedTargetsScoreLowerThanThePapersOutOfRegionTargets) {
  const wbl::model::ModelImage& m = wbl::test::shipped_model();
  auto mkmp = std::make_unique<wbl::kmp::Mkmp>();
  wbl::kmp::KmpConfig config{};
  config.hyper = m.mkmp_hyper;
  ASSERT_EQ(mkmp->init(config, m.mkmp, m.mkmp_prior), Status::kOk);
  struct Case {
    const char* name;
    MkmpInput target;
  };
  const Case cases[] = {{"pick A (demonstrated)", MkmpInput(3.687, 0.423, 0.93)},
                        {"place B (demonstrated)", MkmpInput(3.73, 0.97, 0.93)},
                        {"A + 0.1 m deeper into the table", MkmpInput(3.787, 0.423, 0.93)},
                        {"A + 0.3 m deeper into the table", MkmpInput(3.987, 0.423, 0.93)},
                        {"paper 1st pick-and-place move", MkmpInput(1.799, 0.699, 1.017)},
                        {"paper 4th reach", MkmpInput(3.579, 1.252, 1.339)},
                        {"1 m beyond the table", MkmpInput(5.2, 0.5, 0.93)}};
  std::printf("M-KMP length scale %.3f m, lambda2 %.3g\n", m.mkmp_hyper.length_scale, m.mkmp_hyper.lambda2);
  constexpr int kCases = sizeof(cases) / sizeof(cases[0]);
  double nv[kCases];
  for (int i = 0; i < kCases; ++i) {
    ASSERT_EQ(wbl::world::demonstration_novelty(*mkmp, cases[i].target, nv[i]), Status::kOk);
    std::printf("%-32s novelty %.3f\n", cases[i].name, nv[i]);
    EXPECT_GE(nv[i], -1e-12);
    EXPECT_LE(nv[i], 1.0 + 1e-12);
  }
  EXPECT_LT(std::max(nv[0], nv[1]), nv[2]);  // grows away from A
  EXPECT_LT(nv[2], nv[3]);
  EXPECT_LT(std::max(nv[0], nv[1]), nv[4]);
  EXPECT_GT(nv[6], 0.9);
}

}  // namespace
