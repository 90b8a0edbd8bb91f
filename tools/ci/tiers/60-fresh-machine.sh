#!/usr/bin/env bash
# Tier: the README's main command (tools/run.sh) on a fresh Debian 12. debootstrap puts a minimal bookworm
# (--variant=minbase: nothing but apt, dpkg and the essential packages) into build/fresh-machine/rootfs, the checkout
# is copied in (git archive of HEAD; WBL_FRESH_SOURCE=tree copies the working tree without build/ and out/), and
# tools/run.sh runs there under chroot as root with a clean environment: it installs the "run" package set, builds
# `wbl` and runs the shipped pick-and-place. Then `wbl bench` must say that its ALGLIB comparison is not built (ALGLIB
# is test-only), and every package of the "run" set is shown in use (a file of it was read by the build or run), so
# the set is sufficient and has nothing in it that the main job does not use.
# The package mirror is the one this machine's apt uses (with its proxy and date-check settings). Needs root (mount,
# chroot) and network access to that mirror; installs debootstrap itself. The rootfs is removed on exit
# (WBL_FRESH_KEEP=1 keeps it, unmounted).
set -euo pipefail
source "$(dirname "$0")/../lib.sh"
cd "$wbl_root"

# The pass criterion. pass: tools/run.sh exits 0 and prints PASS. expected-failure: the build and the run complete
# and the run reports failed checks (exit 1, "FAIL"), for a shipped scenario that is known to fail; a build error,
# bad input (exit 2) or a crash fails the tier either way.
fresh_expect=${WBL_FRESH_EXPECT:-pass}
case "$fresh_expect" in
  pass|expected-failure) ;;
  *) echo "60-fresh-machine: WBL_FRESH_EXPECT must be pass or expected-failure, not '$fresh_expect'" >&2; exit 2 ;;
esac
suite=bookworm
work=$wbl_root/build/fresh-machine
rootfs=$work/rootfs
log=$work/run.log

if [ "$(id -u)" -ne 0 ]; then
  echo "60-fresh-machine: needs root (debootstrap, mount, chroot)" >&2
  [ "${CI:-}" = true ] && exit 1
  echo "60-fresh-machine: SKIPPED (not root, not CI)"
  exit 0
fi

# mounted_under <dir>: mount points at or below <dir>, deepest first.
mounted_under() {
  awk -v d="$1" '$2 == d || index($2, d "/") == 1 { print $2 }' /proc/mounts | sort -r
}
cleanup() {
  local m
  for m in $(mounted_under "$rootfs"); do umount "$m" 2>/dev/null || umount -l "$m" || true; done
  if [ -n "$(mounted_under "$rootfs")" ]; then
    echo "60-fresh-machine: still mounted under $rootfs, not removing it:" >&2
    mounted_under "$rootfs" >&2
    return 1
  fi
  if [ "${WBL_FRESH_KEEP:-0}" != 1 ] && [ -d "$rootfs" ]; then rm -rf --one-file-system "$rootfs"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM
cleanup  # a previous run that was killed may have left its rootfs
rm -rf --one-file-system "$rootfs"
mkdir -p "$work"

# ---- debootstrap, from this machine's own mirror ----
if ! command -v debootstrap >/dev/null 2>&1; then
  echo "60-fresh-machine: installing debootstrap"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap >/dev/null ||
    { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends debootstrap; }
fi
mirror=$(apt-get indextargets --format '$(REPO_URI) $(RELEASE) $(COMPONENT)' 'Created-By: Packages' 2>/dev/null |
         awk -v s="$suite" '$2 == s && $3 == "main" { print $1; exit }')
if [ -z "$mirror" ]; then
  echo "60-fresh-machine: this machine's apt has no '$suite main' source to take the mirror from" >&2
  exit 1
fi
# Settings the guest's apt needs to reach the same mirror the same way: proxies, and the date checks of a snapshot
# mirror whose Release files have expired.
apt_settings=$(apt-config dump | grep -E '^Acquire::(https?::Proxy|Check-Valid-Until|Check-Date) ' || true)
proxy=$(apt-config dump | sed -n 's/^Acquire::http::Proxy "\(.*\)";$/\1/p')
[ -n "$proxy" ] && export http_proxy=$proxy
echo "60-fresh-machine: debootstrap --variant=minbase $suite from $mirror into $rootfs"
t0=$(date +%s)
debootstrap --variant=minbase "$suite" "$rootfs" "$mirror" >"$work/debootstrap.log" 2>&1 ||
  { tail -n 30 "$work/debootstrap.log" >&2; exit 1; }
t_debootstrap=$(( $(date +%s) - t0 ))
[ -n "$apt_settings" ] && printf '%s\n' "$apt_settings" >"$rootfs/etc/apt/apt.conf.d/90wbl-host-mirror"
cp -L /etc/resolv.conf "$rootfs/etc/resolv.conf" 2>/dev/null || true
echo "60-fresh-machine: fresh system: $(chroot "$rootfs" dpkg-query -W -f='.\n' | wc -l) packages," \
     "$(du -sm "$rootfs" | cut -f1) MB"

# ---- the checkout ----
mkdir -p "$rootfs/root/wbl"
if [ "${WBL_FRESH_SOURCE:-head}" = tree ] || ! git -C "$wbl_root" rev-parse --verify -q HEAD >/dev/null; then
  echo "60-fresh-machine: copying the working tree (without build/, out/, .git/)"
  tar -C "$wbl_root" --exclude=./build --exclude=./out --exclude=./.git -cf - . | tar -C "$rootfs/root/wbl" -xf -
else
  echo "60-fresh-machine: copying git archive of HEAD $(git -C "$wbl_root" rev-parse --short HEAD)"
  [ -z "$(git -C "$wbl_root" status --porcelain --untracked-files=no)" ] ||
    echo "60-fresh-machine: note: uncommitted changes are not copied (WBL_FRESH_SOURCE=tree copies them)"
  git -C "$wbl_root" archive --format=tar HEAD | tar -C "$rootfs/root/wbl" -xf -
fi

# ---- the main command, as a new user runs it ----
mount -t proc proc "$rootfs/proc"
mount -t sysfs sysfs "$rootfs/sys"
# guest <script>: runs a bash script in the fresh system as root with a clean environment (nothing of this
# machine's, such as a compiler launcher, leaks in).
guest_env=(/usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin)
guest() { chroot "$rootfs" "${guest_env[@]}" /bin/bash -c "$1"; }
echo "60-fresh-machine: running tools/run.sh in the fresh system (log: $log)"
t0=$(date +%s)
set +e
timeout 3600 chroot "$rootfs" "${guest_env[@]}" /bin/bash -c 'cd /root/wbl && tools/run.sh' >"$log" 2>&1
rc=$?
set -e
t_run=$(( $(date +%s) - t0 ))
tail -n 40 "$log"
echo "60-fresh-machine: tools/run.sh exited $rc after $t_run s"
case "$fresh_expect" in
  pass)
    [ $rc -eq 0 ] || { echo "60-fresh-machine: FAILED: tools/run.sh exited $rc" >&2; exit 1; }
    grep -q 'PASS' "$log" || { echo "60-fresh-machine: FAILED: no PASS in the output" >&2; exit 1; } ;;
  expected-failure)
    [ $rc -eq 1 ] && grep -q 'FAIL' "$log" ||
      { echo "60-fresh-machine: FAILED: expected a completed run with failed checks (exit 1, FAIL), got $rc" >&2
        exit 1; } ;;
esac

# ---- without ALGLIB (a test-only library), wbl bench says that its HQP-vs-ALGLIB comparison is not built ----
bench=$(guest 'cd /root/wbl && build/release/host/cli/wbl bench --quick --paced 0 2>&1') ||
  { printf '%s\n' "$bench" | tail -n 20 >&2; echo "60-fresh-machine: FAILED: wbl bench failed" >&2; exit 1; }
printf '%s\n' "$bench" | grep 'HQP vs ALGLIB'
printf '%s\n' "$bench" | grep -q 'HQP vs ALGLIB: the comparison is not built' ||
  { echo "60-fresh-machine: FAILED: wbl bench does not say that the ALGLIB comparison is not built" >&2; exit 1; }

# ---- every "run" package in use ----
# Files the main job used: every header the build read (ninja's dependency log), the tools it ran (with their
# symlink chains: /usr/bin/c++ -> alternatives -> g++ -> ...), and the PNG converter that made the plots' copies.
guest 'cd /root/wbl && {
  ninja -C build/release -t deps | sed -n "s/^ *\(\/.*\)$/\1/p"
  for f in "$(sed -n "s/^CMAKE_CXX_COMPILER:[A-Z]*=//p" build/release/CMakeCache.txt)" \
           "$(sed -n "s/^CMAKE_MAKE_PROGRAM:[A-Z]*=//p" build/release/CMakeCache.txt)" \
           "$(command -v cmake)" "$(ls out/reactive_pick_and_place/*.png >/dev/null 2>&1 && command -v rsvg-convert)"; do
    while [ -n "$f" ]; do
      echo "$f"
      [ -L "$f" ] || break
      t=$(readlink "$f"); case "$t" in /*) f=$t ;; *) f=$(dirname "$f")/$t ;; esac
    done
  done
} | sort -u >/tmp/used-files'
unused=()
for p in $(tools/ci/install_deps.sh --list run); do
  n=$(guest "dpkg -L $p 2>/dev/null | grep -cxF -f /tmp/used-files" || true)
  echo "60-fresh-machine: run package $p: ${n:-0} of its files used by the main job"
  [ "${n:-0}" -gt 0 ] || unused+=("$p")
done
if [ ${#unused[@]} -gt 0 ]; then
  echo "60-fresh-machine: FAILED: run packages the main job did not use: ${unused[*]}" >&2
  exit 1
fi
echo "60-fresh-machine: debootstrap $t_debootstrap s, tools/run.sh $t_run s (installs, builds, runs)"
wbl_tier_done fresh-machine
