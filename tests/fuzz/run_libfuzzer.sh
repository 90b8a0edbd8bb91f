#!/bin/bash
# Builds one libFuzzer harness with clang (-fsanitize=fuzzer,address,undefined) from the given sources and runs it for
# a bounded time on its seed corpus. Usage:
#   run_libfuzzer.sh <name> <source_dir> <work_dir> <seconds> <max_len> <seed_dir>... -- <sources relative to source_dir>...
# The seeds (every file in each seed dir) are copied into <work_dir>/corpus, which the run then grows. Exit 0 = no
# crash, no sanitizer report, no oracle violation, no input over 10 s; 77 = clang/libFuzzer unavailable (skip), unless
# CI=true or WBL_REQUIRE_FUZZ=1 (then 1). A failing input is left in <work_dir> and printed as hex.
set -euo pipefail
name=$1 src=$2 work=$3 secs=$4 max_len=$5
shift 5
seeds=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do seeds+=("$1"); shift; done
[ "${1:-}" = "--" ] && shift
cxx=${WBL_FUZZ_CXX:-clang++}
if ! command -v "$cxx" >/dev/null || ! ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "run_libfuzzer: clang++ with libFuzzer not found (apt-get install clang libclang-rt-14-dev)"
  if [ "${CI:-}" = true ] || [ "${WBL_REQUIRE_FUZZ:-}" = 1 ]; then exit 1; fi
  exit 77
fi
mkdir -p "$work/corpus"
sources=()
for s in "$@"; do sources+=("$src/$s"); done
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$src/firmware/include" -I"$src/hal/include" -I"$src/sim/include" -I"$src/sim/io/include" \
  -I"$src/tools/demos/include" -I"$src/tools/learning/include" -I"$src/tests/learning" -isystem /usr/include/eigen3 \
  "${sources[@]}" -o "$work/$name"
for d in "${seeds[@]}"; do
  for f in "$d"/*; do [ -f "$f" ] && cp -f "$f" "$work/corpus/seed_$(basename "$f")"; done
done
cd "$work"
rc=0
"./$name" -seed=20261212 -max_total_time="$secs" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 corpus >"$name.log" 2>&1 || rc=$?
tail -12 "$name.log"
if [ $rc -ne 0 ]; then
  for f in crash-* leak-* timeout-* oom-*; do
    [ -f "$f" ] && { echo "== $work/$f"; od -A d -t x1 "$f" | head -20; }
  done
  echo "run_libfuzzer: $name failed (exit $rc)"
fi
exit $rc
