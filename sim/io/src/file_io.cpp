#include "wbl/io/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>

namespace wbl::io {
namespace {

/// What a non-regular st_mode is, for messages.
const char* kind_of(mode_t m) noexcept {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "a special file";
}

/// *error = "<path>: <head><what><tail>"; returns false. Never throws: out of memory leaves the message empty.
bool fail(std::string* error, const std::string& path, const char* head, const char* what, const std::string& tail)
    noexcept {
  if (error == nullptr) return false;
  try {
    *error = (path.empty() ? std::string("(empty path)") : path) + ": " + head + what + tail;
  } catch (...) {
    error->clear();
  }
  return false;
}
bool fail(std::string* error, const std::string& path, const char* head, const char* what, const char* tail)
    noexcept {
  try {
    return fail(error, path, head, what, std::string(tail));
  } catch (...) {
    if (error != nullptr) error->clear();
    return false;
  }
}
bool fail_errno(std::string* error, const std::string& path, const char* head, const char* what, int err) noexcept {
  try {
    return fail(error, path, head, what, std::string(": ") + std::strerror(err));
  } catch (...) {
    if (error != nullptr) error->clear();
    return false;
  }
}
bool not_regular(std::string* error, const std::string& path, const char* what, mode_t m) noexcept {
  try {
    return fail(error, path, "the ", what, std::string(" is ") + kind_of(m) + ", not a regular file");
  } catch (...) {
    if (error != nullptr) error->clear();
    return false;
  }
}
bool too_large(std::string* error, const std::string& path, const char* what, unsigned long long n,
               std::size_t max) noexcept {
  try {
    return fail(error, path, "the ", what,
                " is too large: " + std::to_string(n) + " bytes (at most " + std::to_string(max) + ")");
  } catch (...) {
    if (error != nullptr) error->clear();
    return false;
  }
}

template <typename Buffer>
bool read_impl(const std::string& path, std::size_t max_bytes, Buffer& out, std::string* error,
               const char* what) noexcept {
  if (path.empty()) return fail(error, path, "no ", what, " given");
  // Type first, without opening: opening a device can have side effects, and a FIFO would wait for a writer.
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return fail_errno(error, path, "cannot open the ", what, errno);
  if (!S_ISREG(st.st_mode)) return not_regular(error, path, what, st.st_mode);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK);
  if (fd < 0) return fail_errno(error, path, "cannot open the ", what, errno);
  struct Closer {
    int fd;
    ~Closer() { (void)::close(fd); }
  } closer{fd};
  if (::fstat(fd, &st) != 0) return fail_errno(error, path, "cannot open the ", what, errno);
  if (!S_ISREG(st.st_mode)) return not_regular(error, path, what, st.st_mode);  // swapped since stat()
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > max_bytes) {
    return too_large(error, path, what, static_cast<unsigned long long>(st.st_size), max_bytes);
  }
  Buffer buf;
  // Read to EOF (the file may have changed size since fstat), never past max_bytes + 1.
  std::size_t got = 0;
  try {
    buf.resize(static_cast<std::size_t>(st.st_size) + 1 <= max_bytes ? static_cast<std::size_t>(st.st_size) + 1
                                                                      : max_bytes + 1);
    for (;;) {
      if (got == buf.size()) {
        if (got > max_bytes) return too_large(error, path, what, got, max_bytes);
        buf.resize(max_bytes - got < 65536 ? max_bytes + 1 : got + 65536);
      }
      const ssize_t n = ::read(fd, reinterpret_cast<char*>(buf.data()) + got, buf.size() - got);
      if (n < 0) {
        if (errno == EINTR) continue;
        return fail_errno(error, path, "cannot read the ", what, errno);
      }
      if (n == 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (got > max_bytes) return too_large(error, path, what, got, max_bytes);
    buf.resize(got);
  } catch (const std::bad_alloc&) {
    return fail(error, path, "out of memory reading the ", what, "");
  }
  out.swap(buf);
  return true;
}

}  // namespace

bool read_file(const std::string& path, std::size_t max_bytes, std::string& out, std::string* error,
               const char* what) noexcept {
  return read_impl(path, max_bytes, out, error, what);
}

bool read_file(const std::string& path, std::size_t max_bytes, std::vector<std::uint8_t>& out, std::string* error,
               const char* what) noexcept {
  return read_impl(path, max_bytes, out, error, what);
}

bool write_file(const std::string& path, const void* data, std::size_t size, std::string* error,
                const char* what) noexcept {
  if (path.empty()) return fail(error, path, "no ", what, " given");
  // Non-blocking: a FIFO with no reader fails with ENXIO instead of waiting.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOCTTY | O_NONBLOCK, 0644);
  if (fd < 0) return fail_errno(error, path, "cannot write the ", what, errno);
  const auto* p = static_cast<const char*>(data);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, p + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      (void)::close(fd);
      return fail_errno(error, path, "cannot write the ", what, err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) return fail_errno(error, path, "cannot write the ", what, errno);
  return true;
}

bool check_writable(const std::string& path, std::string* error, const char* what) noexcept {
  if (path.empty()) return fail(error, path, "no ", what, " given");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) return fail(error, path, "cannot write the ", what, ": it is a directory");
    if (::access(path.c_str(), W_OK) != 0) return fail_errno(error, path, "cannot write the ", what, errno);
    return true;
  }
  if (errno != ENOENT) return fail_errno(error, path, "cannot write the ", what, errno);
  // Not there yet: its directory must be.
  try {
    const std::size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    if (::stat(dir.c_str(), &st) != 0) return fail_errno(error, path, "cannot write the ", what, errno);
    if (!S_ISDIR(st.st_mode)) return fail_errno(error, path, "cannot write the ", what, ENOTDIR);
    if (::access(dir.c_str(), W_OK) != 0) return fail_errno(error, path, "cannot write the ", what, errno);
  } catch (...) {
    return fail(error, path, "out of memory checking the ", what, "");
  }
  return true;
}

}  // namespace wbl::io
