#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: installs what it needs, builds, runs every tier.
# Tiers: unit/integration tests (native, Release, -Werror) and the lint targets check-format and check-tidy. Each
# later tier is a script in tools/ci/tiers/ named NN-<tier>.sh, run in order; each must exit non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=${WBL_JOBS:-$(nproc)}
start=$(date +%s)
# Per-tier wall times, printed at the end, also when a tier fails ("name seconds" lines in $times).
times=$(mktemp)
tier_start=$start
tier_done() { echo "$1 $(( $(date +%s) - tier_start ))" >>"$times"; tier_start=$(date +%s); }
print_times() {
  echo "== tier times (wall, s; the background tiers overlap the foreground ones) =="
  while read -r n s; do printf '  %-26s %5d\n' "$n" "$s"; done <"$times"
  printf '  %-26s %5d\n' total $(( $(date +%s) - start ))
  rm -f "$times"
}
trap print_times EXIT

tools/ci/install_deps.sh test
tier_done install-deps

# Background tiers: a tier that needs little of the machine's CPU for much of its time runs beside the others; its
# log is printed when the foreground tiers are done, and its exit status fails the run like any other tier's.
#  - 60-fresh-machine needs nothing built here (it copies a git archive of HEAD into a new Debian), and its debootstrap
#    and package installs wait mostly on the mirror and the disk: it starts now, beside the native build.
#  - 20-vcan needs only build/ci and spends its time in user-mode Linux system-call round trips (one guest process,
#    well under two cores): it starts after the native tier.
# WBL_SERIAL_TIERS=1 runs every tier in order, in the foreground.
bg_names=() bg_pids=() bg_logs=()
# start_bg <tier name>: starts tools/ci/tiers/<name>.sh in the background (unless WBL_SERIAL_TIERS=1 or it is absent).
start_bg() {
  [ -e "tools/ci/tiers/$1.sh" ] && [ "${WBL_SERIAL_TIERS:-0}" != 1 ] || return 0
  local log
  log=$(mktemp)
  echo "== tier: $1 (background from here, log printed when it ends) =="
  ( rc=0 s=$(date +%s); bash "tools/ci/tiers/$1.sh" || rc=$?; echo "$1 $(( $(date +%s) - s ))" >>"$times"; exit $rc ) \
    >"$log" 2>&1 &
  bg_names+=("$1") bg_pids+=("$!") bg_logs+=("$log")
}
# A failing foreground tier ends the run: take the background tiers (and their user-mode Linux, chroot) down too.
kill_tree() { local c; for c in $(pgrep -P "$1" 2>/dev/null); do kill_tree "$c"; done; kill -TERM "$1" 2>/dev/null || true; }
kill_bg() { local p; for p in "${bg_pids[@]}"; do if [ -n "$p" ]; then kill_tree "$p"; fi; done; }
trap 'kill_bg; print_times' EXIT
is_bg() { local n; for n in "${bg_names[@]}"; do [ "$n" = "$1" ] && return 0; done; return 1; }

start_bg 60-fresh-machine

echo "== tier: native (ci preset) =="
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
tier_done native-build
ctest --preset ci
tier_done native-tests
# Lint of firmware/ and hal/ (.clang-format, .clang-tidy on build/ci's compile database): both run, either fails.
lint_rc=0
cmake --build --preset ci --target check-format || lint_rc=1
cmake --build --preset ci --target check-tidy || lint_rc=1
tier_done native-lint
[ $lint_rc -eq 0 ] || { echo "test.sh: check-format or check-tidy failed (output above)" >&2; exit 1; }

start_bg 20-vcan
for tier in tools/ci/tiers/*.sh; do
  [ -e "$tier" ] || continue
  name=$(basename "$tier" .sh)
  is_bg "$name" && continue
  echo "== tier: $name =="
  bash "$tier"
  tier_done "$name"
done
failed=""
for i in "${!bg_pids[@]}"; do
  rc=0
  tier_start=$(date +%s)
  wait "${bg_pids[$i]}" || rc=$?
  tier_done "wait-for-${bg_names[$i]}"
  bg_pids[$i]=""
  echo "== tier: ${bg_names[$i]} (background) log =="
  cat "${bg_logs[$i]}"
  rm -f "${bg_logs[$i]}"
  if [ "$rc" -ne 0 ]; then
    echo "test.sh: tier ${bg_names[$i]} failed (exit $rc)" >&2
    failed="$failed ${bg_names[$i]}"
  fi
done
[ -z "$failed" ] || exit 1
echo "test.sh: all tiers passed in $(( $(date +%s) - start )) s"
