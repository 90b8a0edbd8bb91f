#!/usr/bin/env bash
# clang-tidy (the top-level .clang-tidy) over every firmware/ and hal/ translation unit of a build tree's compile
# database, and the firmware/ and hal/ headers they include (HeaderFilterRegex). Any finding fails (WarningsAsErrors).
# Usage: tools/ci/check_tidy.sh [build dir]   (default build/ci; configure it first: cmake --preset ci)
# CLANG_TIDY overrides the program, WBL_JOBS the parallel instances (default: nproc).
set -euo pipefail
source "$(dirname "$0")/lib.sh"
cd "$wbl_root"
build=${1:-$wbl_root/build/ci}
build=$(cd "$build" && pwd)
[ -f "$build/compile_commands.json" ] ||
  { echo "check_tidy: no $build/compile_commands.json (configure the build first: cmake --preset ci)" >&2; exit 1; }
ct=${CLANG_TIDY:-$(command -v clang-tidy-14 || command -v clang-tidy || echo clang-tidy-14)}
rct=$(command -v run-clang-tidy-14 || command -v run-clang-tidy || echo run-clang-tidy-14)
wbl_need "$ct" "$rct"
start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
rc=0
# run-clang-tidy matches its file arguments as regular expressions against the database's absolute paths.
"$rct" -clang-tidy-binary "$ct" -p "$build" -j "$wbl_jobs" -quiet "^$wbl_root/(firmware|hal)/" >"$log" 2>&1 || rc=$?
# Only the findings and their context: drop the per-file command lines and the "N warnings generated" counts
# (those are the suppressed ones in Eigen and the standard library).
sed 's/\x1b\[[0-9;]*m//g' "$log" | grep -vE '^(clang-tidy-?[0-9]* |[0-9]+ warnings? (and [0-9]+ errors? )?generated\.|Suppressed [0-9]+ warnings|Use -header-filter=)' || true
tus=$(grep -cE '"file": *"'"$wbl_root"'/(firmware|hal)/' "$build/compile_commands.json" || true)
if [ $rc -ne 0 ]; then
  echo "check_tidy: FAILED: findings above ($tus translation units, $(( $(date +%s) - start )) s)" >&2
  exit 1
fi
echo "check_tidy: $tus firmware/ and hal/ translation units clean in $(( $(date +%s) - start )) s"
