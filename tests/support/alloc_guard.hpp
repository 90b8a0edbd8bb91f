#pragma once
/// @file alloc_guard.hpp
/// Two independent allocation detectors for "no heap after init" tests (README, "Allocation"):
///  (a) a malloc-family interposer in this test binary (sees Eigen, the STL, operator new), armed per thread;
///  (b) Eigen's own run-time guard (EIGEN_RUNTIME_NO_MALLOC), live in Release through the project eigen_assert hook.
/// Usage:
///   wbl::test::AllocGuard guard;      // arms both
///   ... code under test ...
///   EXPECT_EQ(guard.heap_calls(), 0u);
///   EXPECT_EQ(guard.eigen_violations(), 0u);
#include <cstdint>

namespace wbl::test {

class AllocGuard {
 public:
  AllocGuard() noexcept;
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;

  /// malloc/calloc/realloc/aligned_alloc/posix_memalign/free calls on this thread while armed.
  [[nodiscard]] std::uint64_t heap_calls() const noexcept;
  /// Failed Eigen assertions (any thread) while armed; includes Eigen's "heap allocation is forbidden".
  [[nodiscard]] std::uint32_t eigen_violations() const noexcept;
  /// True if heap_calls() can see allocations in this build: the interposer, or under ASan (which owns malloc) the
  /// sanitizer's allocator hooks. When false, heap_calls() is always 0 and a canary expecting >= 1 must GTEST_SKIP.
  [[nodiscard]] static bool interposer_active() noexcept;
  /// Stops counting (the destructor also disarms).
  void disarm() noexcept;

 private:
  std::uint64_t heap_start_;
  std::uint32_t eigen_start_;
  bool armed_;
  std::uint64_t heap_end_ = 0;
  std::uint32_t eigen_end_ = 0;
};

}  // namespace wbl::test
