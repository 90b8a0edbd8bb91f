// load_model (the runner's model-file adapter) on bad paths and absurd content: a directory, /dev/zero, a FIFO, an
// overlong name, a model with a valid CRC but a contact velocity of 1e6 m/s. Each is refused with a message naming
// the file; none throws, allocates without bound or blocks.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <memory>
#include <string>

#include "wbl/learning/model_writer.hpp"
#include "wbl/sim/run/model_data.hpp"

namespace {

using wbl::sim::run::load_model;
using wbl::sim::run::ModelData;

std::string refused(const std::string& path) {
  auto m = std::make_unique<ModelData>();
  std::string err;
  EXPECT_FALSE(load_model(path, *m, &err)) << path;
  return err;
}

TEST(ModelLoad, ShippedModelLoads) {
  auto m = std::make_unique<ModelData>();
  std::string err;
  EXPECT_TRUE(load_model(wbl::sim::run::default_model_path(), *m, &err)) << err;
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

}  // namespace
