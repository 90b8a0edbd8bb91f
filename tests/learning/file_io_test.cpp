// Bounded whole-file reads (sim/io): a directory, /dev/zero, a FIFO with no writer, a 300-character name, a file
// over the cap, a missing file: refused with a message naming the path, never an exception, never a hang.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "wbl/io/file_io.hpp"
#include "wbl/learning/model_writer.hpp"
#include "wbl/config.hpp"
#include "wbl/model/model_format.hpp"

namespace {

using wbl::io::read_file;

std::string temp(const std::string& name) { return ::testing::TempDir() + "wbl_io_" + name; }

void write_text(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
}

TEST(FileIo, RegularFileIsReadWhole) {
  const std::string p = temp("small.bin");
  write_text(p, std::string("ab\0cd", 5));
  std::string out = "old", err;
  ASSERT_TRUE(read_file(p, 5, out, &err)) << err;
  EXPECT_EQ(out, std::string("ab\0cd", 5));
  std::vector<std::uint8_t> bytes;
  ASSERT_TRUE(read_file(p, 1 << 20, bytes, &err)) << err;
  EXPECT_EQ(bytes.size(), 5u);
}

TEST(FileIo, DirectoryIsRefusedByKind) {
  const std::string dir = temp("dir");
  ::mkdir(dir.c_str(), 0755);
  std::string out = "unchanged", err;
  EXPECT_FALSE(read_file(dir, 1 << 20, out, &err, "model file"));
  EXPECT_EQ(err, dir + ": the model file is a directory, not a regular file");
  EXPECT_EQ(out, "unchanged");
}

TEST(FileIo, DevZeroIsRefusedWithoutReadingIt) {
  std::string out, err;
  EXPECT_FALSE(read_file("/dev/zero", 1 << 20, out, &err, "model file"));
  EXPECT_EQ(err, "/dev/zero: the model file is a character device, not a regular file");
}

TEST(FileIo, FifoWithoutAWriterIsRefusedAtOnceNotWaitedOn) {
  const std::string p = temp("fifo");
  ::unlink(p.c_str());
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  std::string out, err;
  EXPECT_FALSE(read_file(p, 1 << 20, out, &err, "scenario"));  // would block forever in a plain open()
  EXPECT_EQ(err, p + ": the scenario is a FIFO (named pipe), not a regular file");
  ::unlink(p.c_str());
}

TEST(FileIo, OverlongNamesAndMissingFilesGiveTheSystemError) {
  std::string out, err;
  const std::string long_component = "/tmp/" + std::string(300, 'x');  // > NAME_MAX (255)
  EXPECT_FALSE(read_file(long_component, 1 << 20, out, &err, "model file"));
  EXPECT_EQ(err, long_component + ": cannot open the model file: File name too long");
  std::string long_path = "/tmp";
  while (long_path.size() < 300) long_path += "/abcdefghij";  // 300+ characters of short components
  EXPECT_FALSE(read_file(long_path, 1 << 20, out, &err, "model file"));
  EXPECT_EQ(err, long_path + ": cannot open the model file: No such file or directory");
  EXPECT_FALSE(read_file("", 1 << 20, out, &err, "model file"));
  EXPECT_EQ(err, "(empty path): no model file given");
}

TEST(FileIo, FileOverTheCapIsRefusedWithItsSizeAndTheCapIsInclusive) {
  const std::string p = temp("cap.bin");
  write_text(p, std::string(1000, 'z'));
  std::string out, err;
  EXPECT_TRUE(read_file(p, 1000, out, &err)) << err;
  EXPECT_FALSE(read_file(p, 999, out, &err, "model file"));
  EXPECT_EQ(err, p + ": the model file is too large: 1000 bytes (at most 999)");
}

TEST(FileIo, UnreadableFileGivesPermissionDenied) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  const std::string p = temp("noperm.bin");
  write_text(p, "x");
  ::chmod(p.c_str(), 0);
  std::string out, err;
  EXPECT_FALSE(read_file(p, 10, out, &err));
  EXPECT_EQ(err, p + ": cannot open the file: Permission denied");
}

TEST(FileIo, WritesCheckEveryCallAndUnwritableTargetsAreFoundFirst) {
  std::string err;
  const std::string dir = temp("wdir");
  ::mkdir(dir.c_str(), 0755);
  EXPECT_FALSE(wbl::io::write_file(dir, "x", 1, &err, "model file"));
  EXPECT_EQ(err, dir + ": cannot write the model file: Is a directory");
  EXPECT_FALSE(wbl::io::write_file("/nonexistent/x.wblm", "x", 1, &err, "model file"));
  EXPECT_EQ(err, "/nonexistent/x.wblm: cannot write the model file: No such file or directory");
  EXPECT_FALSE(wbl::io::write_file("/dev/full", "x", 1, &err));
  EXPECT_EQ(err, "/dev/full: cannot write the file: No space left on device");
  EXPECT_FALSE(wbl::io::check_writable(dir, &err, "model file"));
  EXPECT_EQ(err, dir + ": cannot write the model file: it is a directory");
  EXPECT_FALSE(wbl::io::check_writable("/nonexistent/x.wblm", &err, "model file"));
  EXPECT_EQ(err, "/nonexistent/x.wblm: cannot write the model file: No such file or directory");
  EXPECT_TRUE(wbl::io::check_writable(dir + "/new.wblm", &err)) << err;
  EXPECT_TRUE(wbl::io::write_file(dir + "/new.wblm", "abc", 3, &err)) << err;
  std::string back;
  ASSERT_TRUE(read_file(dir + "/new.wblm", 3, back, &err)) << err;
  EXPECT_EQ(back, "abc");
}

TEST(FileIo, TheModelCapHoldsTheLargestModelOfThisBuild) {
  namespace f = wbl::model::format;
  EXPECT_LE(f::file_size(wbl::kTkmpInputDim, wbl::kTkmpOutputDim, wbl::kTkmpReferenceCapacity, wbl::kMkmpInputDim,
                         wbl::kMkmpOutputDim, wbl::kMkmpReferenceCapacity),
            f::kMaxHostFileBytes);
}

}  // namespace
