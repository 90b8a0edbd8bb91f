// Bad demonstration input, tried hard: the CSV reader's up-front unit and range checks (every message names the
// file and line), the learner's two former memory-safety bugs on extreme data, and wbl_learn's command line and exit
// codes. Run under ASan/UBSan in the sanitize tier.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>

#include "wbl/demos/demo.hpp"
#include "wbl/demos/generator.hpp"
#include "wbl/learning/learn.hpp"
#include "wbl/learning/mapping.hpp"

namespace {

using namespace wbl;

/// One CSV row: t, wrist x y z, pelvis x y yaw (+ optional velocity).
struct Row {
  double t, wx, wy, wz, px, py, yaw;
};

/// A valid 100 Hz recording of `n` samples (walks slowly along +x), with `edit` applied to each row first; line 1 is
/// the header, row i is on line i + 2.
std::string csv(int n, const std::function<void(int, Row&)>& edit = {}, const std::string& header = "",
                const std::string& eol = "\n") {
  std::string s = (header.empty() ? "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y,pelvis_yaw" : header) + eol;
  for (int i = 0; i < n; ++i) {
    Row r{0.01 * i, 0.7 + 0.001 * i, 0.0, 1.0, 0.3 + 0.001 * i, 0.0, 0.001 * i};
    if (edit) edit(i, r);
    char b[256];
    std::snprintf(b, sizeof b, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", r.t, r.wx, r.wy, r.wz, r.px, r.py, r.yaw);
    s += b + eol;
  }
  return s;
}

/// `text` with line `n` (1-based) replaced.
std::string with_line(const std::string& text, int n, const std::string& line) {
  std::size_t b = 0;
  for (int i = 1; i < n; ++i) b = text.find('\n', b) + 1;
  return text.substr(0, b) + line + text.substr(text.find('\n', b));
}

std::string refused(const std::string& text) {
  demos::Demo d;
  std::string err;
  EXPECT_FALSE(demos::parse_demo_csv(text, "demo.csv", d, &err)) << "accepted";
  return err;
}

TEST(DemoCsv, TimestampsInMillisecondsOrMicrosecondsAreNamed) {
  EXPECT_EQ(refused(csv(50, [](int i, Row& r) { r.t = 10.0 * i; })),
            "demo.csv:3: column 't': median time step 10 is not in seconds: the timestamps look like milliseconds "
            "(10 ms = 100 Hz); write t in seconds");
  EXPECT_EQ(refused(csv(50, [](int i, Row& r) { r.t = 10000.0 * i; })),
            "demo.csv:3: column 't': median time step 10000 is not in seconds: the timestamps look like microseconds "
            "(10000 us = 100 Hz); write t in seconds");
  EXPECT_EQ(refused(csv(50, [](int i, Row& r) { r.t = 1e-5 * i; })),
            "demo.csv:3: column 't': median time step 1e-05 s is below 0.0001 s (10000 Hz)");
  EXPECT_EQ(refused(csv(50, [](int, Row& r) { r.t += 5.0; })),
            "demo.csv:2: column 't': the first time must be 0 s, found 5 s (subtract the start time)");
  EXPECT_EQ(refused(csv(700, [](int i, Row& r) { r.t = 1.0 * i; })),
            "demo.csv:701: column 't': t = 699 s is past 600 s, the longest span a model holds");
  EXPECT_EQ(refused(csv(50, [](int i, Row& r) { r.t = i == 4 ? 0.03 : r.t; })),
            "demo.csv:6: column 't': time not strictly increasing (0.03 after 0.03)");
}

TEST(DemoCsv, ColumnsMustBeThereOnceAndComplete) {
  EXPECT_EQ(refused(csv(20, {}, "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y,pelvis_yaw,wrist_x")),
            "demo.csv:1: column 'wrist_x' appears twice (columns 2 and 8)");
  EXPECT_EQ(refused(csv(20, {}, "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y,heading")),
            "demo.csv:1: missing required column 'pelvis_yaw'");
  EXPECT_EQ(refused(csv(20, {}, "t,wrist_x,wrist_y,wrist_z,pelvis_x,pelvis_y,pelvis_yaw,wrist_vx")),
            "demo.csv:1: wrist velocity needs all of wrist_vx, wrist_vy, wrist_vz (or none)");
  EXPECT_EQ(refused(with_line(csv(20), 5, "0.03,0.703,0,1,0.303,0")), "demo.csv:5: expected 7 cells, found 6");
  EXPECT_EQ(refused("# only comments\n\n"), "demo.csv:2: no column header line (only comments and blank lines)");
  EXPECT_EQ(refused(""), "demo.csv:1: no column header line (only comments and blank lines)");
  EXPECT_EQ(refused(csv(5)), "demo.csv:6: only 5 samples (at least 10)");
}

TEST(DemoCsv, CellsMustBeFiniteNumbers) {
  std::string s = csv(20);
  s.replace(s.find("0.702,0,1,"), 10, "0.702,nan,1,");  // row 2 = line 4
  EXPECT_EQ(refused(s), "demo.csv:4: column 'wrist_y': not a finite number: 'nan'");
  s = csv(20);
  s.replace(s.find("0.702,0,1,"), 10, "0.702,1e999,1,");
  EXPECT_EQ(refused(s), "demo.csv:4: column 'wrist_y': not a finite number: '1e999'");
  s = csv(20);
  s.replace(s.find("0.702,0,1,"), 10, "0.702,12abc,1,");
  EXPECT_EQ(refused(s), "demo.csv:4: column 'wrist_y': not a finite number: '12abc'");
}

TEST(DemoCsv, PositionsHeadingsAndSpeedsOutsideWhatAPersonDoesAreNamedWithTheirLikelyUnit) {
  EXPECT_EQ(refused(csv(20, [](int i, Row& r) { r.wx = 700.0 + i; })),
            "demo.csv:2: column 'wrist_x': 700 m is outside the workspace [-100, 100] m (millimetres?)");
  EXPECT_EQ(refused(csv(20, [](int i, Row& r) { r.wz = i == 3 ? -2.0 : r.wz; })),
            "demo.csv:5: column 'wrist_z': -2 m is outside the workspace [-0.5, 3] m");
  EXPECT_EQ(refused(csv(20, [](int, Row& r) { r.py = 1e6; })),
            "demo.csv:2: column 'pelvis_y': 1e+06 m is outside the workspace [-100, 100] m");
  EXPECT_EQ(refused(csv(20, [](int, Row& r) { r.yaw = 90.0; })),
            "demo.csv:2: column 'pelvis_yaw': 90 rad is beyond +-31.4159 rad (degrees?)");
  EXPECT_EQ(refused(csv(20, [](int i, Row& r) { r.wx += i == 10 ? 1.0 : 0.0; })),
            "demo.csv:12: columns 'wrist_x..z': moves 1.001 m in 0.01 s (100.1 m/s, above 10 m/s)");
  EXPECT_EQ(refused(csv(20, [](int i, Row& r) { r.px += i >= 10 ? 0.5 : 0.0; })),
            "demo.csv:12: columns 'pelvis_x..y': moves 0.501 m in 0.01 s (50.1 m/s, above 10 m/s)");
  EXPECT_EQ(refused(csv(20, [](int i, Row& r) { r.yaw = i * 0.5; })),  // 50 rad/s: degrees/s read as rad/s
            "demo.csv:3: columns 'pelvis_yaw': moves 0.5 rad in 0.01 s (50 rad/s, above 12.5664 rad/s)");
  std::string v = "t,wrist_x,wrist_y,wrist_z,wrist_vx,wrist_vy,wrist_vz,pelvis_x,pelvis_y,pelvis_yaw\n";
  for (int i = 0; i < 20; ++i) {
    v += std::to_string(0.01 * i) + ",0.7,0,1," + (i == 1 ? "150" : "0") + ",0,0,0.3,0,0\n";
  }
  EXPECT_EQ(refused(v), "demo.csv:3: columns 'wrist_vx..vz': speed 150 m/s is above 10 m/s (mm/s?)");
}

TEST(DemoCsv, WrappedHeadingsCrlfCrOnlyAndABomAreAccepted) {
  const auto wrapped = [](int i, Row& r) { r.yaw = std::remainder(3.1 + 0.02 * i, 2.0 * M_PI); };  // crosses +-pi
  for (const std::string& text : {csv(30, wrapped), csv(30, wrapped, "", "\r\n"), csv(30, wrapped, "", "\r"),
                                  "\xEF\xBB\xBF" + csv(30, wrapped)}) {
    demos::Demo d;
    std::string err;
    ASSERT_TRUE(demos::parse_demo_csv(text, "ok.csv", d, &err)) << err;
    ASSERT_EQ(d.samples.size(), 30u);
    EXPECT_EQ(d.source, "ok.csv");
    EXPECT_NEAR(d.samples[29].t, 0.29, 1e-12);
    EXPECT_NEAR(d.samples[10].wrist_velocity(0), 0.1, 1e-9);  // central differences
  }
}

TEST(DemoCsv, FilesAreReadThroughTheBoundedReaderAndNamed) {
  const std::string dir = ::testing::TempDir() + "wbl_demo_dirs/";
  ::mkdir(dir.c_str(), 0755);
  std::vector<demos::Demo> ds;
  std::string err;
  EXPECT_FALSE(demos::read_demo_dir(dir + "missing", ds, &err));
  EXPECT_EQ(err, dir + "missing: cannot read the demonstration directory: No such file or directory");
  const std::string sub = dir + "fifo/";
  ::mkdir(sub.c_str(), 0755);
  ::unlink((sub + "a.csv").c_str());
  ASSERT_EQ(::mkfifo((sub + "a.csv").c_str(), 0600), 0);
  EXPECT_FALSE(demos::read_demo_dir(sub, ds, &err));
  EXPECT_EQ(err, sub + "a.csv: the demonstration CSV is a FIFO (named pipe), not a regular file");
  demos::Demo d;
  EXPECT_FALSE(demos::read_demo_csv("/dev/zero", d, &err));
  EXPECT_EQ(err, "/dev/zero: the demonstration CSV is a character device, not a regular file");
  const std::string empty = dir + "empty/";
  ::mkdir(empty.c_str(), 0755);
  EXPECT_FALSE(demos::read_demo_dir(empty, ds, &err));
  EXPECT_EQ(err, empty + ": no *.csv demonstrations");
}

// ---- The learner on extreme data ----------------------------------------------------------------------------------

TEST(LearnerBadInput, EventDetectionWithEveryWristDistanceInfiniteThrowsInsteadOfIndexingMinusOne) {
  learning::RobotDemo d;
  d.name = "far";
  d.source = "far.csv";
  for (int i = 0; i < 20; ++i) {
    learning::RobotSample s;
    s.t = 0.01 * i;
    s.ee_position = Vec3(1e200, 1e200, 1e200);  // |EE - A| overflows to inf
    d.samples.push_back(s);
  }
  try {
    (void)learning::detect_events(d, Vec3(3.687, 0.423, 0.93), Vec3(3.73, 0.97, 0.93));
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "demo far (far.csv): no sample has a finite distance to the pick point A (wrist positions overflow)");
  }
}

TEST(LearnerBadInput, MicrosecondTimestampsThatBypassTheReaderAreRefusedBeforeTheDensePath) {
  auto ds = demos::generate_demos(2402, [] {
    demos::GeneratorConfig c;
    c.count = 2;
    return c;
  }());
  for (auto& d : ds) {
    d.source = d.name + ".csv";
    for (auto& s : d.samples) s.t *= 1e6;
  }
  model::ModelImage* img = new model::ModelImage;
  try {
    learning::learn_model(ds, learning::LearnOptions{}, *img);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "learn_model: demo demo_01 (demo_01.csv) lasts longer than the model's span");
  }
  // Hours instead of seconds (a 26 s demo lasting 0.007 "s"): the dense EE path would have no step at all.
  auto hours = demos::generate_demos(2402, [] {
    demos::GeneratorConfig c;
    c.count = 1;
    return c;
  }());
  for (auto& s : hours[0].samples) s.t /= 3600.0;
  learning::LearnOptions o;
  o.gmm_components = 2;
  try {
    learning::learn_model(hours, o, *img);
    ADD_FAILURE() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "learn_model: the shortest demonstration lasts 0.007325 s: outside [0.01, 600] s "
                           "(timestamps not in seconds?)");
  }
  delete img;
}

// ---- wbl_learn: command line and exit codes -----------------------------------------------------------------------

struct CliRun {
  int code;
  std::string output;  // stderr + stdout
};

CliRun wbl_learn(const std::string& args) {
  const std::string cmd = std::string(WBL_LEARN_EXE) + " " + args + " 2>&1";
  CliRun r{-1, ""};
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.output += buf;
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  if (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r;
}

TEST(WblLearnCli, BadNumbersAreRejectedWithTheirOwnMessageAndExitCode2) {
  const std::string demos = std::string(WBL_SOURCE_DIR) + "/host/data/demos";
  const std::string out = ::testing::TempDir() + "wbl_cli_never.wblm";
  struct Case {
    const char* args;
    const char* message;
  };
  for (const Case& c : {Case{"--points 12abc", "wbl_learn: --points: not an integer: '12abc'"},
                        Case{"--points 1", "wbl_learn: --points must be in [2, 128], got 1"},
                        Case{"--components 0", "wbl_learn: --components must be in [1, 128], got 0"},
                        Case{"--components abc", "wbl_learn: --components: not an integer: 'abc'"},
                        Case{"--components 99999999999999999999", "wbl_learn: --components: not an integer: "
                                                                  "'99999999999999999999'"}}) {
    const CliRun r = wbl_learn("--demos " + demos + " --out " + out + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args;
    EXPECT_EQ(r.output, c.message) << c.args;
  }
}

TEST(WblLearnCli, RefusedInputsAndOutputsExitWith1AndNameThePath) {
  const std::string dir = ::testing::TempDir() + "wbl_cli/";
  ::mkdir(dir.c_str(), 0755);
  {
    std::ofstream f(dir + "demo_ms.csv");
    f << csv(50, [](int i, Row& r) { r.t = 10.0 * i; });
  }
  CliRun r = wbl_learn("--demos " + dir + " --out " + dir + "m.wblm");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output, "wbl_learn: " + dir + "demo_ms.csv:3: column 't': median time step 10 is not in seconds: the "
                      "timestamps look like milliseconds (10 ms = 100 Hz); write t in seconds");
  r = wbl_learn("--demos " + std::string(WBL_SOURCE_DIR) + "/host/data/demos --out " + dir);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output, "wbl_learn: " + dir + ": cannot write the model file: it is a directory");
  r = wbl_learn("--demos /dev/zero --out " + dir + "m.wblm");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.output, "wbl_learn: /dev/zero: cannot read the demonstration directory: Not a directory");
}

}  // namespace
