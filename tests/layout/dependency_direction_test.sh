#!/usr/bin/env bash
# tools/ci/check_dependency_direction.sh passes on the checkout, and on a copy of the checkout's layer folders with
# planted violations it fails and names exactly those: a firmware source including a sim header, a hal source
# including a wbl/ header that no include/ folder holds, and a sim library linking a host/tools target in a
# target_link_libraries() call that spans two lines. A tests/ source and a tests/ CMake file that use the top layer
# are legal and must not be reported.
# Usage: dependency_direction_test.sh <source root> <scratch folder>
set -uo pipefail
src=$1 scratch=$2
check=$src/tools/ci/check_dependency_direction.sh
fail() { echo "FAIL: $*" >&2; exit 1; }

out=$(bash "$check" "$src" 2>&1) || fail "the checkout violates the dependency direction:"$'\n'"$out"
echo "$out"

rm -rf "$scratch"
mkdir -p "$scratch"
(cd "$src" && tar -cf - CMakeLists.txt firmware hal sim host tools) | tar -C "$scratch" -xf - ||
  fail "could not copy the checkout to $scratch"
out=$(bash "$check" "$scratch" 2>&1) || fail "the unchanged copy violates the dependency direction:"$'\n'"$out"

printf '#include "wbl/sim/simulator.hpp"\n' >"$scratch/firmware/src/core/planted_sim_include.cpp"
printf '#include <cstdint>\n#include "wbl/nowhere/planted.hpp"\n' >"$scratch/hal/planted_unknown_include.cpp"
mkdir -p "$scratch/sim/planted" "$scratch/tests/planted"
printf 'add_library(wbl_planted STATIC planted.cpp)\ntarget_link_libraries(wbl_planted PUBLIC wbl::sim\n  PRIVATE wbl::demos)\n' \
  >"$scratch/sim/planted/CMakeLists.txt"
printf '#include "wbl/demos/scene.hpp"\n' >"$scratch/tests/planted/tests_may_include_anything.cpp"
printf 'target_link_libraries(tests_may_link_anything PRIVATE wbl::demos)\n' >"$scratch/tests/planted/CMakeLists.txt"

out=$(bash "$check" "$scratch" 2>&1) && fail "planted violations not detected:"$'\n'"$out"
echo "$out"
grep -q 'firmware/src/core/planted_sim_include.cpp:1: wbl/sim/simulator.hpp' <<<"$out" ||
  fail "the firmware include of a sim header was not named:"$'\n'"$out"
grep -q 'hal/planted_unknown_include.cpp:2: wbl/nowhere/planted.hpp' <<<"$out" ||
  fail "the include of an unknown wbl/ header was not named:"$'\n'"$out"
grep -q 'sim/planted/CMakeLists.txt:2: wbl_planted (layer sim) links wbl::demos' <<<"$out" ||
  fail "the sim link of a tools target was not named:"$'\n'"$out"
grep -q 'tests/planted' <<<"$out" && fail "a legal tests/ use was reported:"$'\n'"$out"
[ "$(grep -c 'dependency direction: \|no include/ folder holds' <<<"$out")" -eq 3 ] ||
  fail "more than the three planted violations were reported:"$'\n'"$out"
rm -rf "$scratch"
echo "PASS: the checkout follows the dependency direction and the planted violations are reported"
