// Synthetic demonstrations (tools/demos): determinism, the shipped data set, and sanity against the paper's task.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "wbl/demos/generator.hpp"
#include "wbl/learning/mapping.hpp"
#include "wbl/learning/model_writer.hpp"

namespace {

using namespace wbl;
constexpr std::uint64_t kDefaultSeed = 2402;  // the shipped data set (wbl_make_demos default)
const std::string kShippedDemos = std::string(WBL_SOURCE_DIR) + "/host/data/demos";

const std::vector<demos::Demo>& default_demos() {
  static const std::vector<demos::Demo> d = demos::generate_demos(kDefaultSeed);
  return d;
}

std::vector<std::uint8_t> csv_bytes(const demos::Demo& d, const std::string& tag) {
  const std::string path = ::testing::TempDir() + "wbl_demo_" + tag + ".csv";
  std::string err;
  EXPECT_TRUE(demos::write_demo_csv(path, d, &err)) << err;
  std::vector<std::uint8_t> b;
  EXPECT_TRUE(learning::read_bytes(path, b, &err));
  return b;
}

BaseVec base_of(const demos::DemoSample& s, const demos::Scene& sc) {
  return BaseVec(s.pelvis_x - sc.arm_mount_x * std::cos(s.pelvis_yaw),
                 s.pelvis_y - sc.arm_mount_x * std::sin(s.pelvis_yaw), s.pelvis_yaw);
}

TEST(Demos, SameSeedGivesByteIdenticalFilesAndAnotherSeedDiffers) {
  std::printf("seeds %d and 7\n", static_cast<int>(kDefaultSeed));
  const auto a = demos::generate_demos(kDefaultSeed);
  const auto b = demos::generate_demos(kDefaultSeed);
  const auto c = demos::generate_demos(7);
  ASSERT_EQ(a.size(), 5u);
  for (std::size_t m = 0; m < a.size(); ++m) {
    EXPECT_EQ(csv_bytes(a[m], "a"), csv_bytes(b[m], "b")) << a[m].name;
    EXPECT_NE(csv_bytes(a[m], "a"), csv_bytes(c[m], "c")) << a[m].name;
  }
}

TEST(Demos, ShippedDataSetIsTheGeneratorOutputForTheDefaultSeed) {
  for (const auto& d : default_demos()) {
    std::vector<std::uint8_t> shipped;
    std::string err;
    ASSERT_TRUE(learning::read_bytes(kShippedDemos + "/" + d.name + ".csv", shipped, &err)) << err;
#if defined(__x86_64__)
    EXPECT_EQ(shipped, csv_bytes(d, "shipped")) << d.name << ": regenerate with wbl_make_demos --seed 2402 --out "
                                                              "host/data/demos";
#else
    // The shipped files were generated on x86-64. Elsewhere libm differs in the last bits, and the generator's
    // normal sampling (rejection-based) then takes another path: a different, equally valid data set.
    GTEST_SKIP() << "the shipped demos are the generator's x86-64 output; this is " << d.name << " on another ISA";
#endif
  }
}

TEST(Demos, FiveDemosOfAbout26SecondsSampledAt100Hz) {
  const auto& ds = default_demos();
  ASSERT_EQ(ds.size(), 5u);
  for (const auto& d : ds) {
    EXPECT_EQ(d.samples.front().t, 0.0);
    EXPECT_GE(d.samples.back().t, 25.0) << d.name;
    EXPECT_LE(d.samples.back().t, 27.0) << d.name;
    for (std::size_t i = 1; i < d.samples.size(); ++i) {
      ASSERT_NEAR(d.samples[i].t - d.samples[i - 1].t, 0.01, 1e-12) << d.name << " sample " << i;
    }
  }
}

TEST(Demos, WristVelocityIsTheDerivativeOfTheWristPosition) {
  for (const auto& d : default_demos()) {
    double worst = 0.0;
    Vec3 integral = d.samples.front().wrist_position;
    double drift = 0.0;
    for (std::size_t i = 1; i + 1 < d.samples.size(); ++i) {
      const Vec3 cd = (d.samples[i + 1].wrist_position - d.samples[i - 1].wrist_position) / 0.02;
      worst = std::max(worst, (cd - d.samples[i].wrist_velocity).cwiseAbs().maxCoeff());
    }
    for (std::size_t i = 1; i < d.samples.size(); ++i) {  // trapezoidal integral of the velocity
      integral += 0.005 * (d.samples[i].wrist_velocity + d.samples[i - 1].wrist_velocity);
      drift = std::max(drift, (integral - d.samples[i].wrist_position).norm());
    }
    EXPECT_LT(worst, 2e-3) << d.name << " [m/s] central difference vs velocity";
    EXPECT_LT(drift, 1e-3) << d.name << " [m] integrated velocity vs position";
  }
}

TEST(Demos, BaseFootprintNeverOverlapsTheTableAndTheWristStaysWithinReach) {
  const demos::Scene sc;
  for (const auto& d : default_demos()) {
    double min_clear = 1e9, max_reach = 0.0, min_z_over_table = 1e9;
    for (const auto& s : d.samples) {
      const BaseVec b = base_of(s, sc);
      min_clear = std::min(min_clear, demos::table_clearance(sc, b));
      max_reach = std::max(max_reach, demos::shoulder_distance(sc, b, s.wrist_position));
      const auto& p = s.wrist_position;
      if (p(0) >= sc.table_x_min && p(0) <= sc.table_x_max && p(1) >= sc.table_y_min && p(1) <= sc.table_y_max) {
        min_z_over_table = std::min(min_z_over_table, p(2));
      }
    }
    EXPECT_GT(min_clear, 0.02) << d.name << " [m] footprint-table clearance";
    EXPECT_LT(max_reach, sc.arm_reach - 0.05) << d.name << " [m] shoulder-wrist distance";
    EXPECT_GT(min_z_over_table, sc.table_top_z + 0.1) << d.name << " [m] wrist height over the table";
  }
}

TEST(Demos, PickAtAWithThePaperContactVelocityAndBaseThenPlaceAtB) {
  const demos::Scene sc;
  const Vec3 paper_v(0.056, 0.164, 0.072);
  const BaseVec paper_base(2.872, 0.480, 1.049);
  Vec3 mean_v = Vec3::Zero();
  BaseVec mean_base = BaseVec::Zero();
  for (const auto& d : default_demos()) {
    ASSERT_TRUE(d.truth.valid);
    EXPECT_GE(d.truth.t_pick, 19.0);
    EXPECT_LE(d.truth.t_pick, 21.0);
    EXPECT_GE(d.truth.t_place, 23.0);
    EXPECT_LE(d.truth.t_place, 24.0);
    const auto& pick = d.samples[static_cast<std::size_t>(std::lround(d.truth.t_pick * 100))];
    EXPECT_LT((pick.wrist_position - sc.pick_a).norm(), 0.01) << d.name;
    EXPECT_LT((pick.wrist_velocity - paper_v).cwiseAbs().maxCoeff(), 0.035) << d.name;
    EXPECT_GT(pick.wrist_velocity.norm(), 0.1) << d.name << ": the pick happens without stopping";
    const auto& place = d.samples[static_cast<std::size_t>(std::lround(d.truth.t_place * 100))];
    EXPECT_LT((place.wrist_position - sc.place_b).norm(), 0.015) << d.name;
    mean_v += pick.wrist_velocity / 5.0;
    mean_base += base_of(pick, sc) / 5.0;
  }
  EXPECT_LT((mean_v - paper_v).cwiseAbs().maxCoeff(), 0.015);
  EXPECT_LT((mean_base - paper_base).head<2>().cwiseAbs().maxCoeff(), 0.04);
  EXPECT_NEAR(mean_base(2), paper_base(2), 0.05);
}

TEST(Demos, StartAtTheOriginFacingPlusXWithTheReadyPoseEe) {
  const demos::Scene sc;
  for (const auto& d : default_demos()) {
    const BaseVec b = base_of(d.samples.front(), sc);
    EXPECT_LT(b.head<2>().norm(), 0.03) << d.name;
    EXPECT_LT(std::abs(b(2)), 0.05) << d.name;
    // libfranka ready-pose TCP with the base at the origin: (0.3875 + 0.3069, 0, 0.508 + 0.4869).
    EXPECT_LT((d.samples.front().wrist_position - Vec3(0.694, 0.0, 0.995)).norm(), 0.03) << d.name;
  }
}

TEST(Demos, CsvRoundTripKeepsTheDataToTheWrittenPrecision) {
  const auto& d = default_demos()[0];
  const std::string path = ::testing::TempDir() + "wbl_roundtrip.csv";
  std::string err;
  ASSERT_TRUE(demos::write_demo_csv(path, d, &err)) << err;
  demos::Demo back;
  ASSERT_TRUE(demos::read_demo_csv(path, back, &err)) << err;
  ASSERT_EQ(back.samples.size(), d.samples.size());
  EXPECT_EQ(back.name, d.name);
  for (std::size_t i = 0; i < d.samples.size(); i += 7) {
    EXPECT_NEAR(back.samples[i].t, d.samples[i].t, 1e-9);
    EXPECT_LT((back.samples[i].wrist_position - d.samples[i].wrist_position).cwiseAbs().maxCoeff(), 6e-7);
    EXPECT_LT((back.samples[i].wrist_velocity - d.samples[i].wrist_velocity).cwiseAbs().maxCoeff(), 6e-7);
    EXPECT_NEAR(back.samples[i].pelvis_yaw, d.samples[i].pelvis_yaw, 6e-7);
  }
}

TEST(Demos, ReaderAcceptsUserRecordingsWithoutVelocityAndNamesBadInput) {
  const std::string dir = ::testing::TempDir();
  {  // columns in another order, no velocity, wrapped yaw, an extra column
    std::ofstream f(dir + "wbl_user.csv");
    f << "# my recording\npelvis_yaw,t,pelvis_x,pelvis_y,wrist_x,wrist_y,wrist_z,marker_quality\n";
    for (int i = 0; i < 50; ++i) {
      const double t = 0.01 * i, yaw = std::remainder(3.0 + 0.05 * i, 2.0 * M_PI);
      f << yaw << "," << t << ",0,0," << 0.5 * t << ",0,1,0.9\n";
    }
  }
  demos::Demo d;
  std::string err;
  ASSERT_TRUE(demos::read_demo_csv(dir + "wbl_user.csv", d, &err)) << err;
  ASSERT_EQ(d.samples.size(), 50u);
  EXPECT_NEAR(d.samples[20].wrist_velocity(0), 0.5, 1e-9);  // central differences of the position
  const auto robot = learning::map_to_robot(d, 0.3875);
  for (std::size_t i = 1; i < robot.samples.size(); ++i) {
    EXPECT_NEAR(robot.samples[i].base(2) - robot.samples[i - 1].base(2), 0.05, 1e-4) << "yaw unwrapped at " << i;
  }
  {
    std::ofstream f(dir + "wbl_bad1.csv");
    f << "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y\n0,0,0,0,0,0\n";
  }
  EXPECT_FALSE(demos::read_demo_csv(dir + "wbl_bad1.csv", d, &err));
  EXPECT_NE(err.find("pelvis_yaw"), std::string::npos) << err;
  {
    std::ofstream f(dir + "wbl_bad2.csv");
    f << "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y,pelvis_yaw\n0,0,0,0,0,0,0\n0.01,0,abc,0,0,0,0\n";
  }
  EXPECT_FALSE(demos::read_demo_csv(dir + "wbl_bad2.csv", d, &err));
  EXPECT_NE(err.find(":3"), std::string::npos) << err;
  EXPECT_NE(err.find("wrist_y"), std::string::npos) << err;
  {
    std::ofstream f(dir + "wbl_bad3.csv");
    f << "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y,pelvis_yaw\n0,0,0,0,0,0,0\n0,0,0,0,0,0,0\n0.1,0,0,0,0,0,0\n";
  }
  EXPECT_FALSE(demos::read_demo_csv(dir + "wbl_bad3.csv", d, &err));
  EXPECT_NE(err.find("increasing"), std::string::npos) << err;
}

TEST(Mapping, BaseIsThePelvisShiftedBackAlongTheHeading) {
  demos::Demo d;
  demos::DemoSample s;
  s.pelvis_x = 1.0;
  s.pelvis_y = 2.0;
  s.pelvis_yaw = M_PI / 2;
  s.wrist_position = Vec3(1.0, 2.5, 1.0);
  d.samples = {s};
  const auto r = learning::map_to_robot(d, 0.3875);
  EXPECT_NEAR(r.samples[0].base(0), 1.0, 1e-12);
  EXPECT_NEAR(r.samples[0].base(1), 2.0 - 0.3875, 1e-12);
  EXPECT_NEAR(r.samples[0].base(2), M_PI / 2, 1e-12);
  EXPECT_EQ(r.samples[0].ee_position, s.wrist_position);
  std::vector<double> yaw = {3.1, -3.1, -3.0, 3.1, 9.5};
  learning::unwrap_angles(yaw);
  EXPECT_NEAR(yaw[1], 2.0 * M_PI - 3.1, 1e-12);
  EXPECT_NEAR(yaw[2], 2.0 * M_PI - 3.0, 1e-12);
  EXPECT_NEAR(yaw[3], 3.1, 1e-12);
  EXPECT_NEAR(yaw[4], 9.5 - 2.0 * M_PI, 1e-12);
}

TEST(Mapping, EventDetectionFindsTheGeneratorsPickAndPlace) {
  const demos::Scene sc;
  for (const auto& d : default_demos()) {
    const auto r = learning::map_to_robot(d, sc.arm_mount_x);
    const auto e = learning::detect_events(r, sc.pick_a, sc.place_b);
    EXPECT_NEAR(e.t_pick, d.truth.t_pick, 0.05) << d.name;
    EXPECT_NEAR(e.t_place, d.truth.t_place, 0.3) << d.name;
    EXPECT_LT(e.t_place, d.truth.t_place + 0.05) << d.name << ": arrival, before the release";
    EXPECT_LT((e.base_at_pick - d.truth.base_at_pick).head<2>().norm(), 0.03) << d.name;
  }
}

}  // namespace
