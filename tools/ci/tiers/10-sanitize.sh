#!/usr/bin/env bash
# Tier: the test suite built with AddressSanitizer + UndefinedBehaviorSanitizer (preset `sanitize`:
# WBL_SANITIZE=address,undefined, -fno-sanitize-recover=all), run with ctest excluding the `slow` and `vcan` labels
# (tests with those labels are not built either: WBL_SLOW_TESTS=OFF, WBL_VCAN_TESTS=OFF).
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
