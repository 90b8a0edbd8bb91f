#pragma once
/// @file slow_target.hpp
/// Whether the tests run on a slow target: under qemu-aarch64 (WBL_TEST_EMULATED, set by wbl_add_gtest when
/// cross-compiling) or a sanitizer build (ASan + UBSan), both 20-50x slower than native code. Randomized tests with
/// large samples take a smaller one there; the native tier runs the full sample on every CI run.

namespace wbl::test {

#if defined(WBL_TEST_EMULATED) || defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSlowTarget = true;
#else
inline constexpr bool kSlowTarget = false;
#endif

}  // namespace wbl::test
