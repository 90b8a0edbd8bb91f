#!/usr/bin/env bash
# Installs every Debian package the project builds, tests and runs with. Idempotent: packages already present are
# skipped without touching the network. Usage: tools/ci/install_deps.sh [--list] [all|run|test]
#   run  - what the simulation (the main job) needs
#   test - everything the test suite needs (default: all)
#   --list  print the set's package names, one a line, and install nothing
set -euo pipefail
list=0
if [ "${1:-}" = --list ]; then list=1; shift; fi
what=${1:-all}

# run: exactly what tools/run.sh uses: CMake + Ninja + g++ to build `wbl`, Eigen and Box2D (its only libraries),
# librsvg2-bin for the PNG copies of the plots. Preset `release` leaves out the tests and benchmarks whose libraries
# are missing (cmake/WblOptionalDeps.cmake). Tier 60-fresh-machine proves the set sufficient on a bare Debian 12
# and shows each package in use.
run_pkgs=(cmake ninja-build g++ libeigen3-dev libbox2d-dev librsvg2-bin)
# test: the suite and its tiers. GoogleTest, Google Benchmark, KDL and ALGLIB (oracles); can-utils, user-mode
# Linux and iproute2 (vcan tier); valgrind (instruction budgets); the cross and bare-metal toolchains; clang and its
# runtime (fuzzers); clang-format and clang-tidy (with run-clang-tidy; the check-format and check-tidy steps of the
# native tier); Node.js, npm and Chromium (the report tests: MCAP read back with the official reader, the replay page
# in a real browser); debootstrap (the fresh-machine tier).
test_pkgs=("${run_pkgs[@]}" libgtest-dev googletest libbenchmark-dev libalglib-dev liborocos-kdl-dev pkg-config
           can-utils user-mode-linux iproute2 valgrind g++-aarch64-linux-gnu qemu-user
           gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib clang libclang-rt-14-dev binutils
           clang-format clang-tidy nodejs npm chromium debootstrap)

case "$what" in
  run) pkgs=("${run_pkgs[@]}") ;;
  test|all) pkgs=("${test_pkgs[@]}") ;;
  *) echo "usage: $0 [--list] [all|run|test]" >&2; exit 2 ;;
esac

if [ $list -eq 1 ]; then
  printf '%s\n' "${pkgs[@]}"
  exit 0
fi
missing=()
for p in "${pkgs[@]}"; do
  # A Node.js build that bundles npm (NodeSource's nodejs provides and conflicts with Debian's npm): keep it.
  if [ "$p" = npm ] && command -v npm >/dev/null 2>&1; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
