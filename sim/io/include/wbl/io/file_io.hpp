#pragma once
/// @file file_io.hpp
/// Whole-file reads for host tools that must never abort and never hang on a bad path: a directory, /dev/zero, a
/// FIFO with no writer, a 300-character name, a file of gigabytes. Every filesystem call's error code is checked,
/// nothing throws (allocation failure is reported), and every message names the path:
///   "<path>: cannot open the <what>: <strerror>"            (missing, permission, ENAMETOOLONG, ELOOP, ...)
///   "<path>: the <what> is a directory, not a regular file"  (also FIFO, character device, block device, socket)
///   "<path>: the <what> is too large: <n> bytes (at most <max>)"
///   "<path>: cannot read the <what>: <strerror>"
/// A FIFO or device is recognised by stat() before it is opened, and the open itself is non-blocking (so a file
/// swapped for a FIFO in between cannot block either); the type is checked again on the open descriptor.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace wbl::io {

/// Reads the regular file `path` (at most max_bytes) into `out`. `what` names the file in messages ("model file").
/// On failure `out` is unchanged and *error (if given) holds the message.
[[nodiscard]] bool read_file(const std::string& path, std::size_t max_bytes, std::string& out, std::string* error,
                             const char* what = "file") noexcept;
[[nodiscard]] bool read_file(const std::string& path, std::size_t max_bytes, std::vector<std::uint8_t>& out,
                             std::string* error, const char* what = "file") noexcept;

/// Creates or truncates `path` and writes `size` bytes; checks open, every write and close:
///   "<path>: cannot write the <what>: <strerror>".
[[nodiscard]] bool write_file(const std::string& path, const void* data, std::size_t size, std::string* error,
                              const char* what = "file") noexcept;

/// Whether write_file(path) can succeed, checked before long work (so a run does not fail at its end): `path` is an
/// existing writable regular file, or does not exist and its directory exists and is writable.
///   "<path>: cannot write the <what>: <strerror>" / "<path>: cannot write the <what>: it is a directory"
[[nodiscard]] bool check_writable(const std::string& path, std::string* error, const char* what = "file") noexcept;

}  // namespace wbl::io
