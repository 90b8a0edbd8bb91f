#pragma once
/// @file flag_names.hpp
/// Writes the names of the set bits of a flag word, ", "-separated, into a caller buffer (no heap, no printf): the
/// shared helper behind describe_link_faults() and describe_latch_reasons().
#include <cstddef>
#include <cstdint>

namespace wbl::protocol::detail {

struct NamedBit {
  std::uint32_t bit;
  const char* name;
};

/// "a, b" for the set bits in table order, then "unknown 0x..." for set bits without a name; "none" for 0.
/// Always NUL-terminated; when `size` is too small the text ends in "...". Returns the length written.
inline std::size_t join_flag_names(const NamedBit* table, std::size_t n, std::uint32_t bits, char* buf,
                                   std::size_t size) noexcept {
  if (buf == nullptr || size == 0) return 0;
  std::size_t len = 0;
  bool full = false;
  const auto put = [&](const char* s) {
    for (; *s != '\0'; ++s) {
      if (len + 1 >= size) {
        full = true;
        return;
      }
      buf[len++] = *s;
    }
  };
  std::uint32_t named = 0;
  for (std::size_t i = 0; i < n && !full; ++i) {
    if ((bits & table[i].bit) == 0) continue;
    if (named != 0) put(", ");
    put(table[i].name);
    named |= table[i].bit;
  }
  const std::uint32_t rest = bits & ~named;
  if (rest != 0 && !full) {
    if (named != 0) put(", ");
    char hex[16] = "unknown 0x";
    std::size_t h = 10;
    for (int shift = 28; shift >= 0; shift -= 4) {
      const unsigned d = (rest >> shift) & 0xFu;
      if (d != 0 || h > 10 || shift == 0) hex[h++] = static_cast<char>(d < 10 ? '0' + d : 'a' + d - 10);
    }
    hex[h] = '\0';
    put(hex);
  }
  if (bits == 0) put("none");
  if (full && size >= 4) {
    len = size - 1 < len ? size - 1 : len;
    buf[len - 3] = buf[len - 2] = buf[len - 1] = '.';
  }
  buf[len] = '\0';
  return len;
}

}  // namespace wbl::protocol::detail
