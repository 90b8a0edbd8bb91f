#!/bin/bash
# PID 1 inside user-mode Linux (booted by tools/can/uml_run.sh). Never exits: it writes the command's exit status to
# $WBL_UML_DIR/status and powers off (if PID 1 exited, the UML kernel would panic, user-mode Linux docs).
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
dir=${WBL_UML_DIR:?}
log=$dir/guest.log
{
  mount -t proc proc /proc
  mount -t sysfs sys /sys
  # A private /tmp, unless the work tree itself lives under /tmp (a CI clone may): then the guest must see it.
  case "${WBL_UML_CWD:-/}" in
    /tmp | /tmp/*) ;;
    *) mount -t tmpfs -o size=64m tmpfs /tmp ;;
  esac
  mount -t tmpfs tmpfs /run 2>/dev/null || true
  mods=/usr/lib/uml/modules/$(uname -r)/kernel
  # Dependency order: can-dev before vcan/vxcan; can before can-raw/can-bcm.
  for m in net/can/can.ko net/can/can-raw.ko net/can/can-bcm.ko drivers/net/can/dev/can-dev.ko \
           drivers/net/can/vcan.ko drivers/net/can/vxcan.ko net/sched/sch_tbf.ko; do
    "$WBL_UML_DIR/uml_insmod" "$mods/$m" || echo "uml_init: loading $m failed"
  done
  ip link set lo up
  ip link add dev vcan0 type vcan && ip link set vcan0 mtu 72 && ip link set up vcan0
  ip link add dev vcan1 type vcan && ip link set vcan1 mtu 16 && ip link set up vcan1   # classic-only
  echo "uml_init: kernel $(uname -r), interfaces: $(ls /sys/class/net | tr '\n' ' ')"
} >"$log" 2>&1
cd "${WBL_UML_CWD:-/}" || echo "uml_init: cannot cd to $WBL_UML_CWD" >>"$log"
export WBL_IN_UML=1 WBL_CAN_IFACE=vcan0 HOME=/tmp
export GLIBC_TUNABLES  # from the kernel command line (uml_run.sh): glibc off AVX/AVX-512, see uml_xstate_shim.c
bash "$dir/cmd.sh" >>"$log" 2>&1
echo $? >"$dir/status"
sync
exec /sbin/poweroff -f
