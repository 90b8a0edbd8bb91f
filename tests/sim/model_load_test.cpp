// load_model_file (the runner's model-file adapter) on bad paths and absurd content: a directory, /dev/zero, a FIFO, an
// overlong name, a model with a valid CRC but a contact velocity of 1e6 m/s. Each is refused with a message naming
// the file; none throws, allocates without bound or blocks.
// And the skill file beside a model file: read when it is there (else the built-in defaults), refused naming it when
// it is bad, not read when the scenario names its own.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <memory>
#include <string>
#include <vector>

#include "wbl/learning/model_writer.hpp"
#include "wbl/sim/run/model_files.hpp"
#include "wbl/sim/run/runner.hpp"
#include "wbl/skill/skill_file.hpp"

namespace {

using wbl::sim::run::load_model_file;

std::string refused(const std::string& path) {
  auto m = std::make_unique<wbl::model::ModelImage>();
  std::string err;
  EXPECT_FALSE(load_model_file(path, *m, &err)) << path;
  return err;
}

TEST(ModelLoad, ShippedModelLoads) {
  auto m = std::make_unique<wbl::model::ModelImage>();
  std::string err;
  EXPECT_TRUE(load_model_file(wbl::sim::run::default_model_path(), *m, &err)) << err;
}

TEST(ModelLoad, NonRegularFilesAndBadPathsAreRefusedNamingThePath) {
  const std::string dir = ::testing::TempDir() + "wbl_model_dir";
  ::mkdir(dir.c_str(), 0755);
  EXPECT_EQ(refused(dir), dir + ": the model file is a directory, not a regular file");
  EXPECT_EQ(refused("/dev/zero"), "/dev/zero: the model file is a character device, not a regular file");
  const std::string fifo = ::testing::TempDir() + "wbl_model_fifo";
  ::unlink(fifo.c_str());
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(refused(fifo), fifo + ": the model file is a FIFO (named pipe), not a regular file");
  ::unlink(fifo.c_str());
  const std::string long_name = ::testing::TempDir() + std::string(300, 'm') + ".wblm";
  EXPECT_EQ(refused(long_name), long_name + ": cannot open the model file: File name too long");
  EXPECT_EQ(refused("/nonexistent/m.wblm"), "/nonexistent/m.wblm: cannot open the model file: No such file or directory");
}

TEST(ModelLoad, ValidCrcWithAbsurdContentIsRefusedNamingTheField) {
  std::vector<std::uint8_t> bytes;
  std::string err;
  ASSERT_TRUE(wbl::learning::read_bytes(wbl::sim::run::default_model_path(), bytes, &err)) << err;
  auto img = std::make_unique<wbl::model::ModelImage>();
  ASSERT_EQ(wbl::model::parse_model(bytes.data(), bytes.size(), *img), wbl::Status::kOk);
  img->task.contact_velocity = wbl::Vec3(1e6, 0.0, 0.0);
  const std::string path = ::testing::TempDir() + "wbl_absurd.wblm";
  ASSERT_TRUE(wbl::learning::write_bytes(path, wbl::learning::encode_model(*img), &err)) << err;
  EXPECT_EQ(refused(path), path + ": invalid argument (value outside its plausible range, field task.contact_velocity, "
                                  "offset 256, bound 1.7, found 1e+06)");
}

TEST(ModelSkill, TheSkillFileBesideTheModelIsReadOrElseTheBuiltInDefaultsAndABadOneIsRefusedNamingIt) {
  const std::string dir = ::testing::TempDir() + "wbl_model_skill";
  ::mkdir(dir.c_str(), 0755);
  const std::string model_path = dir + "/m.wblm", skill_path = dir + "/m.wbls";
  ::unlink(skill_path.c_str());
  const auto sr = wbl::sim::load_scenario(WBL_SOURCE_DIR "/host/data/scenarios/reactive_pick_and_place.scn");
  ASSERT_TRUE(sr.ok) << sr.error;
  ASSERT_TRUE(sr.scenario.skill.empty());
  std::string err;
  wbl::sim::run::RunSkill rs;
  // No skill file beside the model (the model file itself is not read for this).
  ASSERT_TRUE(wbl::sim::run::make_run_skill(sr.scenario, model_path, rs, &err)) << err;
  EXPECT_EQ(rs.file, "built-in defaults");
  EXPECT_EQ(rs.config.grasp_tolerance, wbl::skill::SkillConfig{}.grasp_tolerance);

  wbl::skill::SkillConfig c{};
  c.grasp_tolerance = 0.015;  // [m] a key the scenario does not override
  std::vector<std::uint8_t> bytes(wbl::skill::skill_file_size());
  std::size_t written = 0;
  ASSERT_EQ(wbl::skill::encode_skill(c, bytes.data(), bytes.size(), &written), wbl::Status::kOk);
  ASSERT_TRUE(wbl::learning::write_bytes(skill_path, bytes, &err)) << err;
  ASSERT_TRUE(wbl::sim::run::make_run_skill(sr.scenario, model_path, rs, &err)) << err;
  EXPECT_EQ(rs.file, skill_path);
  EXPECT_EQ(rs.config.grasp_tolerance, 0.015);

  bytes.back() ^= 0xFF;  // the CRC no longer matches
  ASSERT_TRUE(wbl::learning::write_bytes(skill_path, bytes, &err)) << err;
  wbl::skill::SkillConfig loaded{};
  EXPECT_FALSE(wbl::sim::run::load_model_skill(model_path, loaded, nullptr, &err));
  EXPECT_EQ(err.rfind(skill_path + ": ", 0), 0u) << err;
  err.clear();
  EXPECT_FALSE(wbl::sim::run::make_run_skill(sr.scenario, model_path, rs, &err));
  EXPECT_EQ(err.rfind(skill_path + ": ", 0), 0u) << err;

  // A scenario that names its own skill file does not read the one beside the model.
  wbl::sim::Scenario own = sr.scenario;
  own.skill = WBL_SOURCE_DIR "/host/data/model/default.wbls";
  ASSERT_TRUE(wbl::sim::run::make_run_skill(own, model_path, rs, &err)) << err;
  EXPECT_EQ(rs.file, own.skill);
  ::unlink(skill_path.c_str());
}

}  // namespace
