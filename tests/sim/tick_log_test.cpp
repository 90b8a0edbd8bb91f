// The tick log holds a run of any length in bounded memory: rows past the in-memory part go to a spill file and
// read back bit-identical; the robot's memory-only log never grows; a spill failure is reported, never hidden.
#include "wbl/sim/run/tick_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <string>

namespace wbl::sim::run {
namespace {

/// A row whose every value depends on its index (and a seeded generator), so a misplaced row shows.
TickRow row_for(std::size_t i, std::mt19937_64& rng) {
  TickRow r{};
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  r[k_t] = double(i) * 1e-3;
  for (std::size_t c = 1; c < r.size(); ++c) r[c] = u(rng) + double(i);
  return r;
}

bool same_bits(const TickRow& a, const TickRow& b) { return std::memcmp(a.data(), b.data(), sizeof(TickRow)) == 0; }

/// Peak resident set of this process [kB] (Linux /proc/self/status VmHWM).
long peak_resident_kb() {
  std::ifstream f("/proc/self/status");
  std::string key;
  long value = -1;
  while (f >> key) {
    if (key == "VmHWM:") {
      f >> value;
      return value;
    }
    std::getline(f, key);
  }
  return value;
}

TEST(TickLog, SpilledRowsReadBackBitIdenticalInAnyOrder) {
  constexpr std::size_t kMemory = 1000;
  const std::size_t n = kMemory + 2 * TickLog::kBlockRows + 1234;  // two full blocks in the file, one pending
  TickLog log;
  log.reserve(n, kMemory);
  std::mt19937_64 rng(2026);
  std::vector<TickRow> expected;
  for (std::size_t i = 0; i < n; ++i) {
    expected.push_back(row_for(i, rng));
    ASSERT_TRUE(log.push(expected.back())) << i;
  }
  ASSERT_EQ(log.size(), n);
  EXPECT_TRUE(log.error().empty()) << log.error();
  for (std::size_t i = 0; i < n; ++i) ASSERT_TRUE(same_bits(log[i], expected[i])) << "forward " << i;
  for (std::size_t i = n; i-- > 0;) ASSERT_TRUE(same_bits(log[i], expected[i])) << "backward " << i;
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  for (int k = 0; k < 20000; ++k) {
    const std::size_t i = pick(rng);
    ASSERT_TRUE(same_bits(log[i], expected[i])) << "random " << i;
  }
  const std::vector<double> t = log.column(k_t);
  ASSERT_EQ(t.size(), n);
  EXPECT_EQ(t[n - 1], expected[n - 1][k_t]);
}

TEST(TickLog, ASixHundredSecondRunStaysInBoundedMemory) {
  const std::size_t n = 600000;  // 600 s at 1 kHz: 413 MB of rows
  const long before = peak_resident_kb();
  TickLog log;
  log.reserve(n);
  std::mt19937_64 rng(7);
  TickRow r = row_for(0, rng);
  for (std::size_t i = 0; i < n; ++i) {
    r[k_t] = double(i) * 1e-3;
    ASSERT_TRUE(log.push(r));
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += log[i][k_t];  // a full sequential pass, as the report makes
  EXPECT_NEAR(sum, 1e-3 * double(n) * double(n - 1) / 2.0, 1e-3);
  EXPECT_TRUE(log.error().empty()) << log.error();
  EXPECT_LE(log.resident_rows(), TickLog::kDefaultMemoryRows + 3 * TickLog::kBlockRows);
  const long grown_mb = (peak_resident_kb() - before) / 1024;
  std::printf("peak resident grew by %ld MB for %zu rows (%zu MB of rows)\n", grown_mb, n, n * sizeof(TickRow) >> 20);
  EXPECT_LT(grown_mb, 100);
}

TEST(TickLog, TheRobotsMemoryOnlyLogRefusesPastItsReservation) {
  TickLog log;
  log.reserve_in_memory(10);
  std::mt19937_64 rng(1);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_TRUE(log.push(row_for(i, rng)));
  EXPECT_FALSE(log.push(row_for(10, rng)));
  EXPECT_EQ(log.size(), 10u);
  EXPECT_EQ(log.resident_rows(), 10u);
  EXPECT_TRUE(log.error().empty());
}

TEST(TickLog, ASpillFileThatCannotBeCreatedIsReportedAndItsRowsReadAsNaN) {
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("TMPDIR", "/nonexistent-wbl-dir", 1);
  TickLog log;
  log.reserve(0, 5);
  std::mt19937_64 rng(3);
  bool all_pushed = true;
  for (std::size_t i = 0; i < 5 + TickLog::kBlockRows + 10; ++i) all_pushed = log.push(row_for(i, rng)) && all_pushed;
  if (old != nullptr) {
    ::setenv("TMPDIR", saved.c_str(), 1);
  } else {
    ::unsetenv("TMPDIR");
  }
  EXPECT_FALSE(all_pushed);
  EXPECT_NE(log.error().find("tick log spill file: cannot create it: No such file or directory"), std::string::npos)
      << log.error();
  EXPECT_EQ(log.size(), 5 + TickLog::kBlockRows + 10);
  EXPECT_FALSE(std::isnan(log[4][k_t]));
  EXPECT_TRUE(std::isnan(log[log.size() - 1][k_t]));
}

}  // namespace
}  // namespace wbl::sim::run
