#include "wbl/sim/run/tick_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>

namespace wbl::sim::run {
namespace {
constexpr const char* kNames[] = {
#define WBL_X(n, d) #n,
    WBL_TICK_COLUMNS(WBL_X)
#undef WBL_X
};
constexpr const char* kDesc[] = {
#define WBL_X(n, d) d,
    WBL_TICK_COLUMNS(WBL_X)
#undef WBL_X
};
}  // namespace

const char* column_name(int c) noexcept { return (c >= 0 && c < kColumnCount) ? kNames[c] : "?"; }
const char* column_description(int c) noexcept { return (c >= 0 && c < kColumnCount) ? kDesc[c] : ""; }

TickLog::TickLog() = default;

TickLog::~TickLog() { clear(); }

void TickLog::clear() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  size_ = 0;
  spilled_blocks_ = 0;
  head_.clear();
  pending_.clear();
  error_.clear();
  for (CachedBlock& c : cache_) c.block = static_cast<std::size_t>(-1);
}

void TickLog::reserve(std::size_t expected_rows, std::size_t memory_rows) {
  clear();
  memory_rows_ = memory_rows;
  spill_allowed_ = true;
  head_.reserve(std::min(expected_rows, memory_rows_));
  if (expected_rows > memory_rows_) pending_.reserve(kBlockRows);
}

void TickLog::reserve_in_memory(std::size_t rows) {
  clear();
  memory_rows_ = rows;
  spill_allowed_ = false;
  head_.reserve(rows);
}

void TickLog::fail(const char* what, int err) noexcept {
  if (!error_.empty()) return;
  error_ = std::string("tick log spill file: ") + what + ": " + std::strerror(err);
}

bool TickLog::push(const TickRow& r) noexcept {
  if (head_.size() < memory_rows_) {
    if (head_.size() == head_.capacity() && !spill_allowed_) return false;  // never grows past its reservation
    head_.push_back(r);
    ++size_;
    return true;
  }
  if (!spill_allowed_) return false;
  ++size_;
  if (!error_.empty()) return false;
  if (pending_.capacity() < kBlockRows) pending_.reserve(kBlockRows);  // a longer run than reserve() was told
  pending_.push_back(r);
  return pending_.size() < kBlockRows || flush_block();
}

bool TickLog::flush_block() noexcept {
  if (fd_ < 0) {
    const char* dir = std::getenv("TMPDIR");
    std::string path = std::string(dir != nullptr && dir[0] != '\0' ? dir : "/tmp") + "/wbl-ticklog-XXXXXX";
    fd_ = ::mkstemp(path.data());
    if (fd_ < 0) {
      fail("cannot create it", errno);
      return false;
    }
    ::unlink(path.c_str());  // gone with the process, whatever happens
  }
  const std::size_t bytes = pending_.size() * sizeof(TickRow);
  const auto* p = reinterpret_cast<const char*>(pending_.data());
  std::size_t done = 0;
  const auto offset = static_cast<off_t>(spilled_blocks_ * kBlockRows * sizeof(TickRow));
  while (done < bytes) {
    const ssize_t w = ::pwrite(fd_, p + done, bytes - done, offset + static_cast<off_t>(done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      fail("write failed", w < 0 ? errno : ENOSPC);
      return false;
    }
    done += static_cast<std::size_t>(w);
  }
  ++spilled_blocks_;
  pending_.clear();
  return true;
}

const TickLog::CachedBlock& TickLog::cached(std::size_t block) const noexcept {
  ++clock_;
  for (CachedBlock& c : cache_) {
    if (c.block == block) {
      c.used = clock_;
      return c;
    }
  }
  CachedBlock& c = cache_[0].used <= cache_[1].used ? cache_[0] : cache_[1];
  c.rows.resize(kBlockRows);
  c.block = block;
  c.used = clock_;
  const std::size_t bytes = kBlockRows * sizeof(TickRow);
  auto* p = reinterpret_cast<char*>(c.rows.data());
  const auto offset = static_cast<off_t>(block * bytes);
  std::size_t done = 0;
  while (done < bytes) {
    const ssize_t n = ::pread(fd_, p + done, bytes - done, offset + static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    done += static_cast<std::size_t>(n);
  }
  if (done < bytes) {  // cannot happen for a block that was written; the rows read as NaN, never as stale data
    TickRow nan{};
    nan.fill(std::numeric_limits<double>::quiet_NaN());
    std::fill(c.rows.begin(), c.rows.end(), nan);
  }
  return c;
}

TickRow TickLog::operator[](std::size_t i) const noexcept {
  if (i < head_.size()) return head_[i];
  const std::size_t j = i - head_.size();
  const std::size_t in_file = spilled_blocks_ * kBlockRows;
  if (j >= in_file) {
    if (j - in_file < pending_.size()) return pending_[j - in_file];
    TickRow lost{};  // rows after a spill failure (error() says so)
    lost.fill(std::numeric_limits<double>::quiet_NaN());
    return lost;
  }
  return cached(j / kBlockRows).rows[j % kBlockRows];
}

std::size_t TickLog::resident_rows() const noexcept {
  return head_.capacity() + pending_.capacity() + cache_[0].rows.capacity() + cache_[1].rows.capacity();
}

std::vector<double> TickLog::column(int c) const {
  std::vector<double> v;
  v.reserve(size_);
  for (std::size_t i = 0; i < size_; ++i) v.push_back((*this)[i][static_cast<std::size_t>(c)]);
  return v;
}

bool TickLog::write_csv(const std::string& path, std::string* error) const {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) {
    if (error) *error = path + ": cannot open for writing";
    return false;
  }
  std::vector<char> buf(1 << 20);
  std::setvbuf(f, buf.data(), _IOFBF, buf.size());
  for (int c = 0; c < kColumnCount; ++c) std::fprintf(f, c ? ",%s" : "%s", kNames[c]);
  std::fputc('\n', f);
  // std::to_chars: the same text as %.9g at a fraction of printf's cost (31 k rows x ~100 columns).
  std::string line;
  line.reserve(static_cast<std::size_t>(kColumnCount) * 18);
  char num[40];
  for (std::size_t i = 0; i < size_; ++i) {
    const TickRow r = (*this)[i];
    line.clear();
    for (int c = 0; c < kColumnCount; ++c) {
      if (c) line.push_back(',');
      const auto res = std::to_chars(num, num + sizeof num, r[static_cast<std::size_t>(c)], std::chars_format::general, 9);
      line.append(num, res.ptr);
    }
    line.push_back('\n');
    std::fwrite(line.data(), 1, line.size(), f);
  }
  const bool good = std::ferror(f) == 0;
  if (std::fclose(f) != 0 || !good) {
    if (error) *error = path + ": write failed";
    return false;
  }
  return true;
}

void LogHash::add(const TickRow& r) noexcept {
  for (double d : r) {
    std::uint64_t bits;
    std::memcpy(&bits, &d, sizeof bits);
    h_ ^= bits;  // FNV-1a step over whole 64-bit words (8x cheaper than per byte; any bit change still shows)
    h_ *= 1099511628211ull;
  }
}

std::string LogHash::hex() const {
  char b[20];
  std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h_));
  return b;
}

}  // namespace wbl::sim::run
