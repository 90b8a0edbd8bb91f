#!/usr/bin/env bash
# Tier: cross-compile for the robot's aarch64 Linux PC (cmake/toolchains/aarch64-linux-gnu.cmake, preset `aarch64`)
# and run the unit tests under qemu-aarch64 (CMAKE_CROSSCOMPILING_EMULATOR; gtest discovery runs under it too).
# Builds the firmware, the HAL and the host programs and tests that do not need the simulator: no arm64 Box2D,
# ALGLIB or KDL libraries are installed (multiarch arm64 -dev packages would force an upgrade of the host glibc to
# the archive's newest, and libalglib-dev is not multiarch), so the preset sets WBL_BUILD_SIM=OFF and
# WBL_TEST_ORACLES=OFF. Labels `slow` and `vcan` are excluded (qemu-user forwards sockets to the host kernel, which
# has no CAN; SocketCAN tests stay on x86-64 in user-mode Linux), and the tests with those labels are not built
# (WBL_SLOW_TESTS=OFF, WBL_VCAN_TESTS=OFF). As in the ci preset, the sources under tests/ are compiled at -O1
# (WBL_TEST_CXX_FLAGS) and everything under test at the preset's -O3.
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
cd "$wbl_root"
wbl_need aarch64-linux-gnu-g++ qemu-aarch64
build=$wbl_root/build/aarch64  # the preset's binaryDir
cmake --preset aarch64 >/dev/null
cmake --build "$build" -j "$wbl_jobs"
# Sanity: the binaries really are aarch64 and really run under the emulator.
# ELF e_machine (offset 18) is 183 = EM_AARCH64.
machine=$(od -An -t u2 -j 18 -N 2 "$build/tests/foundation/foundation_test" | tr -d ' ')
[ "$machine" = 183 ] || { echo "not an aarch64 build (e_machine $machine)" >&2; exit 1; }
ctest --preset aarch64

# Same numbers as on x86-64: the package consumer, built against the aarch64 install and run under qemu, must print
# the values the native CI build's consumer prints (tolerance 1e-12 relative; the count of bit-identical values is
# reported).
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/a64" >/dev/null
cmake -S tests/package/consumer -B "$work/consumer-a64" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_TOOLCHAIN_FILE="$wbl_root/cmake/toolchains/aarch64-linux-gnu.cmake" -Dwbl_DIR="$work/a64/lib/cmake/wbl" >/dev/null
cmake --build "$work/consumer-a64" -j "$wbl_jobs" >/dev/null
qemu-aarch64 -L /usr/aarch64-linux-gnu "$work/consumer-a64/wbl_consumer" --values >"$work/a64.txt"
native=${WBL_NATIVE_BUILD:-$wbl_root/build/ci}
[ -f "$native/CMakeCache.txt" ] || cmake --preset ci >/dev/null
cmake --build "$native" -j "$wbl_jobs" >/dev/null
cmake --install "$native" --prefix "$work/x64" >/dev/null
cmake -S tests/package/consumer -B "$work/consumer-x64" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -Dwbl_DIR="$work/x64/lib/cmake/wbl" >/dev/null
cmake --build "$work/consumer-x64" -j "$wbl_jobs" >/dev/null
"$work/consumer-x64/wbl_consumer" --values >"$work/x64.txt"
tools/ci/compare_values.sh "$work/x64.txt" "$work/a64.txt" 1e-12
wbl_tier_done aarch64
