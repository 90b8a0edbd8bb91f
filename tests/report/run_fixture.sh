#!/usr/bin/env bash
# The report tests' run: the shipped pick-and-place into <out>. wbl run exits 0 (checks passed) or 1 (a check
# failed: the acceptance tests judge that) with a complete report either way; anything else, or a missing file,
# fails the fixture. Usage: run_fixture.sh <wbl program> <out folder>
set -uo pipefail
wbl=$1 out=$2
rm -rf "$out"
"$wbl" run reactive_pick_and_place --out "$out" --quiet
rc=$?
[ $rc -le 1 ] || { echo "wbl run exited $rc" >&2; exit 1; }
for f in log.csv log.mcap replay.html summary.json; do
  [ -s "$out/$f" ] || { echo "wbl run wrote no $out/$f" >&2; exit 1; }
done
ls -l "$out/log.csv" "$out/log.mcap" "$out/replay.html"
