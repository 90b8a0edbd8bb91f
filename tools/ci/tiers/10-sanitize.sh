#!/usr/bin/env bash
# Tier: the test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (preset `sanitize`:
# WBL_SANITIZE=address,undefined, -fno-sanitize-recover=all), run with ctest excluding the `slow` and `vcan` labels
# (tests with those labels are not built either: WBL_SLOW_TESTS=OFF, WBL_VCAN_TESTS=OFF).
# Optimisation: -O1 for the code under test; -Og for the sources under tests/ (WBL_TEST_CXX_FLAGS). With UBSan's checks
# gcc 12 compiles the tests' template-heavy units about twice as slowly at -O1 as at -Og (small_solvers.cpp 94 s
# against 44 s of CPU), while their run time is mostly the code under test.
# Any sanitizer report aborts its test, so the tier fails. Under ASan the alloc guard counts heap calls through the
# sanitizer's allocator hooks (tests/support/alloc_guard.cpp), so "no allocation" tests stay meaningful.
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
cd "$wbl_root"
build=$wbl_root/build/sanitize  # the preset's binaryDir
cmake --preset sanitize >/dev/null
cmake --build "$build" -j "$wbl_jobs"
ctest --preset sanitize
wbl_tier_done sanitize
