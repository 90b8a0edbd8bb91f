#!/usr/bin/env bash
# tools/ci/check_layout.sh passes on the checkout and fails, naming each file, on a scratch tree that includes from
# tests/ in a source file and puts tests/ on an include path in a CMake file.
# Usage: layout_check_test.sh <source root> <scratch folder>
set -uo pipefail
src=$1 scratch=$2
check=$src/tools/ci/check_layout.sh
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$(bash "$check" "$src" 2>&1) || fail "the checkout violates the layout:"$'\n'"$out"
echo "$out"

rm -rf "$scratch"
mkdir -p "$scratch/host/bench" "$scratch/tests/hqp" "$scratch/sim"
printf '#include "../../tests/hqp/gen.hpp"\n' >"$scratch/host/bench/bad.cpp"
printf '#include "wbl/sim/ok.hpp"\n' >"$scratch/sim/good.cpp"
printf 'target_include_directories(x PRIVATE ${PROJECT_SOURCE_DIR}/tests/hqp)\n' >"$scratch/host/bench/CMakeLists.txt"
printf '#include "../support/alloc_guard.hpp"\n' >"$scratch/tests/hqp/inside_tests_is_fine.cpp"
out=$(bash "$check" "$scratch" 2>&1) && fail "planted violations not detected:"$'\n'"$out"
echo "$out" | grep -q 'host/bench/bad.cpp:1' || fail "the source include was not named:"$'\n'"$out"
echo "$out" | grep -q 'host/bench/CMakeLists.txt:1' || fail "the CMake include path was not named:"$'\n'"$out"
echo "$out" | grep -q 'inside_tests_is_fine\|good.cpp' && fail "a legal include was reported:"$'\n'"$out"
rm -rf "$scratch"
echo "PASS: the checkout is clean and the planted violations are reported"
