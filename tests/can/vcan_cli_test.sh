#!/bin/bash
# The two-process CLI flow over a kernel vcan, as an operator would run it:
#   wbl gateway --iface vcan0 --lockstep --scenario S      (the gateway emulator)
#   wbl run S --hal socketcan --iface vcan0 --lockstep     (the real-robot runner)
# with candump -L logging the bus; then the log is checked (every frame valid, no counter gap) and replayed with
# canplayer onto the bus, where a listener must see exactly the logged frames.
# Usage: vcan_cli_test.sh <wbl> <replay_check> <source_dir> <work_dir>. Exit 77 = no vcan here (skip), unless
# CI=true or WBL_REQUIRE_VCAN=1 (then 1).
set -uo pipefail
wbl=$1 checker=$2 src=$3 work=$4
iface=${WBL_CAN_IFACE:-vcan0}
if ! ip link show "$iface" >/dev/null 2>&1; then
  echo "vcan_cli_test: no CAN interface $iface (run under tools/can/uml_run.sh)"
  if [ "${CI:-}" = true ] || [ "${WBL_REQUIRE_VCAN:-}" = 1 ]; then exit 1; fi
  exit 77
fi
for t in candump canplayer; do command -v $t >/dev/null || { echo "vcan_cli_test: $t missing (can-utils)"; exit 1; }; done
rm -rf "$work" && mkdir -p "$work"
# A 1.5 s cut of the pick-and-place scenario (UML context switches make every simulated ms cost ~10 ms of wall time).
sed -e 's/^duration *=.*/duration = 1.5/' -e "s#^model *=.*#model = $src/host/data/model/default.wblm#" \
  -e '/^place /d' -e '/^move/d' \
  "$src/host/data/scenarios/reactive_pick_and_place.scn" >"$work/short.scn"
candump -L -T 4000 "$iface" >"$work/candump.log" &
dump=$!
"$wbl" gateway --iface "$iface" --lockstep --scenario "$work/short.scn" --summary "$work/gateway.txt" --idle-exit 5 &
gw=$!
"$wbl" run "$work/short.scn" --hal socketcan --iface "$iface" --lockstep --out "$work/run" >"$work/run.txt" 2>&1
run_rc=$?
wait $gw
gw_rc=$?
wait $dump
cat "$work/run.txt" | grep -E "CAN link|simulated" || true
cat "$work/gateway.txt"
fail=0
[ $run_rc -le 1 ] || { echo "FAIL: wbl run --hal socketcan exited $run_rc"; fail=1; }
[ $gw_rc -eq 0 ] || { echo "FAIL: wbl gateway exited $gw_rc"; fail=1; }
grep -q "^steps = 1500$" "$work/gateway.txt" || { echo "FAIL: the gateway did not execute 1500 steps"; fail=1; }
# Lock-step: one plant step per command the runner sent (two commands in one gateway step = a tick computed from a
# state that did not answer its previous command).
sent=$(grep -oE "sent [0-9]+ ARM_CMD" "$work/run.txt" | grep -oE "[0-9]+")
grep -q "^arm_cmds = ${sent:-none}$" "$work/gateway.txt" && grep -q "^steps = ${sent:-none}$" "$work/gateway.txt" ||
  { echo "FAIL: wbl run sent ${sent:-no} ARM_CMD, the gateway accepted and stepped on a different number"; fail=1; }
grep -q "^corrupt = 0$" "$work/gateway.txt" || { echo "FAIL: corrupt frames at the gateway"; fail=1; }
for f in log.csv log.mcap replay.html; do  # the run's report, also over CAN
  [ -s "$work/run/$f" ] || { echo "FAIL: wbl run --hal socketcan wrote no $f"; fail=1; }
done
grep -q "^implausible = 0$" "$work/gateway.txt" || { echo "FAIL: implausible commands at the gateway"; fail=1; }
# faults 0x2000 = the operator stop `wbl run` sends at the end of the run; anything else is a link fault.
grep -qE "lost 0, repeated 0, corrupt 0, implausible 0, conflicting 0, error frames 0, kernel drops 0, .* lock-step timeouts 0; faults 0x(0000 \(none\)|2000 \(operator stop\))$" \
  "$work/run.txt" || { echo "FAIL: the controller saw a link fault"; fail=1; }
echo "== candump log: $(grep -c '^(' "$work/candump.log") frames"
"$checker" check "$work/candump.log" || { echo "FAIL: candump log check"; fail=1; }
# Replay: canplayer sends the logged frames (1 ms gaps) and a listener records them.
n=$(grep -c '^(' "$work/candump.log")
"$checker" listen "$iface" "$work/replayed.log" "$n" 60 &
lst=$!
for _ in $(seq 50); do grep -q ready "$work/replayed.log" 2>/dev/null && break; sleep 0.1; done
canplayer -t -g 1 -I "$work/candump.log"
wait $lst
"$checker" compare "$work/candump.log" "$work/replayed.log" || { echo "FAIL: replayed frames differ"; fail=1; }
[ $fail -eq 0 ] && echo "vcan_cli_test: PASS" || echo "vcan_cli_test: FAIL"
exit $fail
