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
  echo "== tier times (wall, s; the background tier overlaps the ones after native) =="
  while read -r n s; do printf '  %-22s %5d\n' "$n" "$s"; done <"$times"
  printf '  %-22s %5d\n' total $(( $(date +%s) - start ))
  rm -f "$times"
}
trap print_times EXIT

tools/ci/install_deps.sh test
tier_done install-deps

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

# The vcan tier needs only build/ci and spends its time in user-mode Linux system-call round trips (one guest
# process, well under two cores), so it runs in the background beside the later tiers; its log is printed when it
# ends and its exit status fails the run like any other tier's. WBL_SERIAL_TIERS=1 runs every tier in order.
bg_pid="" bg_log="" bg_name=""
# A failing foreground tier ends the run: take the background tier (and its user-mode Linux) down with it.
kill_tree() { local c; for c in $(pgrep -P "$1" 2>/dev/null); do kill_tree "$c"; done; kill -TERM "$1" 2>/dev/null; }
trap 'if [ -n "$bg_pid" ]; then kill_tree "$bg_pid"; fi; print_times' EXIT
if [ -e tools/ci/tiers/20-vcan.sh ] && [ "${WBL_SERIAL_TIERS:-0}" != 1 ]; then
  bg_name=20-vcan bg_log=$(mktemp)
  echo "== tier: $bg_name (background from here, log printed when it ends) =="
  bg_start=$(date +%s)
  ( rc=0; bash tools/ci/tiers/20-vcan.sh || rc=$?; echo "$bg_name $(( $(date +%s) - bg_start ))" >>"$times"; exit $rc ) \
    >"$bg_log" 2>&1 &
  bg_pid=$!
fi
for tier in tools/ci/tiers/*.sh; do
  [ -e "$tier" ] || continue
  name=$(basename "$tier" .sh)
  [ "$name" = "$bg_name" ] && continue
  echo "== tier: $name =="
  bash "$tier"
  tier_done "$name"
done
if [ -n "$bg_pid" ]; then
  rc=0
  tier_start=$(date +%s)
  wait "$bg_pid" || rc=$?
  tier_done "wait-for-$bg_name"
  bg_pid=""
  echo "== tier: $bg_name (background) log =="
  cat "$bg_log"
  rm -f "$bg_log"
  if [ "$rc" -ne 0 ]; then
    echo "test.sh: tier $bg_name failed (exit $rc)" >&2
    exit "$rc"
  fi
fi
echo "test.sh: all tiers passed in $(( $(date +%s) - start )) s"
