#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: installs what it needs, builds, runs every tier.
# Tiers: unit/integration tests (native, Release, -Werror). Each later tier is a script in tools/ci/tiers/ named
# NN-<tier>.sh, run in order; each must exit non-zero on failure.
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=${WBL_JOBS:-$(nproc)}
start=$(date +%s)

tools/ci/install_deps.sh test

echo "== tier: native (ci preset) =="
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
ctest --preset ci

# The vcan tier needs only build/ci and spends its time in user-mode Linux system-call round trips (one guest
# process, well under two cores), so it runs in the background beside the later tiers; its log is printed when it
# ends and its exit status fails the run like any other tier's. WBL_SERIAL_TIERS=1 runs every tier in order.
bg_pid="" bg_log="" bg_name=""
# A failing foreground tier ends the run: take the background tier (and its user-mode Linux) down with it.
trap 'if [ -n "$bg_pid" ]; then pkill -TERM -P "$bg_pid" 2>/dev/null; kill "$bg_pid" 2>/dev/null; fi' EXIT
if [ -e tools/ci/tiers/20-vcan.sh ] && [ "${WBL_SERIAL_TIERS:-0}" != 1 ]; then
  bg_name=20-vcan bg_log=$(mktemp)
  echo "== tier: $bg_name (background from here, log printed when it ends) =="
  bash tools/ci/tiers/20-vcan.sh >"$bg_log" 2>&1 &
  bg_pid=$!
fi
for tier in tools/ci/tiers/*.sh; do
  [ -e "$tier" ] || continue
  name=$(basename "$tier" .sh)
  [ "$name" = "$bg_name" ] && continue
  echo "== tier: $name =="
  bash "$tier"
done
if [ -n "$bg_pid" ]; then
  rc=0
  wait "$bg_pid" || rc=$?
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
