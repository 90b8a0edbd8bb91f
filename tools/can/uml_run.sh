#!/bin/bash
# Runs a command inside Debian's user-mode Linux with a real kernel vcan (this host's kernel has no CAN).
# Usage: tools/can/uml_run.sh [--timeout SECONDS] [--dir RESULT_DIR] -- command [args...]
# The guest sees the host's file system (hostfs, as the same user), loads can, can-raw, can-dev, vcan, vxcan,
# sch_tbf, creates vcan0 (CAN FD, MTU 72) and vcan1 (classic), runs the command in the current directory with
# WBL_CAN_IFACE=vcan0, and powers off. The command's exit status becomes this script's; its output is printed.
# Build everything before calling this: hostfs caches go stale if the host changes files while UML runs.
# Exit codes: the command's, or 125 if UML could not run (missing linux.uml, boot failure, timeout).
set -uo pipefail
timeout_s=300
dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --timeout) timeout_s=$2; shift 2 ;;
    --dir) dir=$2; shift 2 ;;
    --) shift; break ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { echo "usage: $0 [--timeout S] [--dir D] -- command..." >&2; exit 2; }
uml=${WBL_UML_KERNEL:-/usr/bin/linux.uml}
if [ ! -x "$uml" ]; then
  echo "uml_run: $uml not found (apt-get install user-mode-linux)" >&2
  exit 125
fi
here=$(cd "$(dirname "$0")" && pwd)
if [ -z "$dir" ]; then
  # Not under /tmp: the guest mounts its own tmpfs there.
  dir=$(mktemp -d /var/tmp/wbl-uml.XXXXXX)
fi
case "$dir" in /tmp/*|/tmp) echo "uml_run: --dir must not be under /tmp (the guest's /tmp is a tmpfs)" >&2; exit 2 ;; esac
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
rm -f "$dir/status" "$dir/guest.log"
{
  printf 'set -e\n'
  printf '%q ' "$@"
  printf '\n'
} >"$dir/cmd.sh"
# Debian's UML 6.1 cannot save FPU state on hosts with AVX-512/AMX XSAVE areas (ptrace EFAULT -> init killed):
# the shim makes it fall back to FXSAVE (see uml_xstate_shim.c).
shim=$dir/uml_xstate_shim.so
if ! ${CC:-cc} -O2 -shared -fPIC -o "$shim" "$here/uml_xstate_shim.c" -ldl 2>"$dir/shim.log" ||
   ! ${CC:-cc} -O2 -o "$dir/uml_insmod" "$here/uml_insmod.c" 2>>"$dir/shim.log"; then
  echo "uml_run: cannot build the xstate shim:" >&2
  cat "$dir/shim.log" >&2
  exit 125
fi
# ... and the guest must then stay off AVX/AVX-512 (their state is not saved): glibc's dispatch is told so from PID 1 on.
tunables=glibc.cpu.hwcaps=-AVX,-AVX2,-AVX512F,-AVX512VL,-AVX512BW,-AVX512DQ,-AVX512CD,-AVX_Fast_Unaligned_Load,-FMA,-FMA4,-ERMS
# UML keeps its RAM in a file under TMPDIR: put it where there is room.
export TMPDIR=${WBL_UML_TMPDIR:-/dev/shm}
start=$(date +%s.%N)
# taskset: UML is uniprocessor; pinning makes its syscall cost steadier (user-mode Linux docs).
pin=()
command -v taskset >/dev/null && [ "$(nproc)" -gt 1 ] && pin=(taskset -c 1)
LD_PRELOAD=$shim timeout --kill-after=10 "$timeout_s" "${pin[@]}" "$uml" mem=256M rootfstype=hostfs rootflags=/ rw \
  init="$here/uml_init.sh" WBL_UML_DIR="$dir" GLIBC_TUNABLES="$tunables" WBL_UML_CWD="$(pwd)" con=null con0=null,fd:1 quiet \
  >"$dir/console.log" 2>&1 </dev/null
uml_rc=$?
end=$(date +%s.%N)
cat "$dir/guest.log" 2>/dev/null
if [ ! -f "$dir/status" ]; then
  echo "uml_run: no status from the guest (linux.uml rc $uml_rc; timeout ${timeout_s}s?); console:" >&2
  tail -20 "$dir/console.log" >&2
  exit 125
fi
rc=$(cat "$dir/status")
awk -v rc="$rc" -v a="$start" -v b="$end" 'BEGIN { printf "uml_run: guest exit status %s, %.1f s including boot\n", rc, b - a }' >&2
exit "$rc"
