#!/usr/bin/env bash
# The `wbl` command line as people expect it. Usage: cli_test.sh <wbl program> <source root> <options|basics>
#   options: every option a command's source parses (each string literal "--name" or "-x" of its source files)
#            appears in that command's --help, as does its exit status; --help/-h themselves are documented once,
#            in `wbl --help`. A command listed by `wbl --help` without a known source file fails the test.
#   basics:  wbl --version is the project version of CMakeLists.txt; wbl help <command> is <command> --help;
#            the exit codes: 0 help/version, 2 for no command, an unknown command, an unknown option, a missing
#            scenario; wbl --help documents 0, 1 and 2.
#   bad_input: `wbl run` on bad files, paths, scenario fields and outputs: each refused at once with exit 2 and
#            the message naming the file (and line and field), before anything is simulated; never an abort
#            (exit >= 128) or a hang (each call under `timeout 20`).
set -uo pipefail
wbl=$1 src=$2 mode=$3
fail=0
bad() { echo "FAIL: $*"; fail=1; }
ok() { echo "ok:   $*"; }

# Source files of each command: host/cli/cmd_<name>.cpp, and what a command hands its arguments to.
sources_of() {
  case "$1" in
    gateway) echo "$src/host/gateway/src/gateway_main.cpp" ;;
    *) [ -f "$src/host/cli/cmd_$1.cpp" ] && echo "$src/host/cli/cmd_$1.cpp" ;;
  esac
}
commands=$("$wbl" --help | sed -n '/^commands:/,/^$/p' | awk 'NF >= 2 && $1 != "commands:" { print $1 }')
[ -n "$commands" ] || bad "wbl --help lists no commands"

case "$mode" in
bad_input)
  tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
  cd "$tmp" || exit 2
  # refused <case> <message part> <args...>: exit 2, the message on stderr, nothing simulated.
  refused() {
    local what=$1 want=$2; shift 2
    local out rc
    out=$(timeout 20 "$wbl" run "$@" --quiet 2>&1 >/dev/null); rc=$?
    if [ $rc -ne 2 ]; then bad "$what: exit $rc, expected 2 ($out)"; return; fi
    case "$out" in *"$want"*) ok "$what: $out" ;; *) bad "$what: message '$out' lacks '$want'" ;; esac
    [ ! -e "$tmp/out/x/log.csv" ] || bad "$what: a log was written"
  }
  scn() { printf 'name = x\nduration = 0.2\nobject_start = 3.687 0.423 0.93\n%s\n' "$1" > x.scn; }
  long=$(printf 'a%.0s' $(seq 300))
  mkdir adir; mkfifo afifo
  refused "/dev/zero as the scenario" "/dev/zero: not a regular file" /dev/zero
  refused "a directory as the scenario" "adir: not a regular file" adir
  refused "a FIFO as the scenario (no wait)" "afifo: not a regular file" afifo
  refused "a 300-character scenario name" "File name too long" "$long.scn"
  scn ""
  refused "a directory as --model" "adir: the model file is a directory" x.scn --model adir
  refused "/dev/zero as --model" "/dev/zero: the model file is a character device" x.scn --model /dev/zero
  refused "a 300-character --model" "File name too long" x.scn --model "$long"
  refused "an --out under a file" "cannot create the output folder (Not a directory)" x.scn --out /dev/null/x
  refused "a 300-character --out" "File name too long" x.scn --out "$long"
  scn "base_start = 0 0 1e39"
  refused "base_start yaw 1e39" "x.scn:4: base_start yaw: 1e+39 rad is outside" x.scn
  scn "base_start = 0 0 1e20"
  refused "base_start yaw 1e20" "x.scn:4: base_start yaw: 1e+20 rad is outside" x.scn
  scn "base_start = 3.7 0.4 0"
  refused "base_start inside the table" "x.scn:4: base_start: the base footprint at (3.7, 0.4) overlaps table 0" x.scn
  printf 'name = x\nduration = 0.2\nobject_start = 3.7 0.4 0.5\n' > x.scn
  refused "object_start inside the table" "x.scn:3: object_start: inside table 0 (below its top)" x.scn
  scn "tkmp_length_scale = 1e-6"
  refused "a T-KMP kernel too short for the model" "x.scn:4: skill configuration: kernel length does not fit the model's reference points, field tkmp_length_scale" x.scn
  scn "duration = 5"
  refused "a key given twice" "x.scn:4: duration: given twice" x.scn
  scn "move = 0.1 1 0.5 1
move = 0.1 1.2 0.5 1"
  refused "two moves at one time" "x.scn:5: move: time 0.1 s is not after the previous move's" x.scn
  scn "move = 0.5 1 0.5 1"
  refused "a move after the end of the run" "x.scn:4: move time: 0.5 s is not before the end of the run" x.scn
  printf 'name = ../../x\nduration = 0.2\n' > x.scn
  refused "a name that is a path" "x.scn:1: name: must be one word" x.scn
  # Accepted: CR-only line ends and a UTF-8 byte-order mark.
  printf '\xef\xbb\xbfname = x\rduration = 0.2\robject_start = 3.687 0.423 0.93\r' > cr.scn
  timeout 20 "$wbl" run cr.scn --quiet --out "$tmp/cr" >/dev/null 2>&1; rc=$?
  [ $rc -le 1 ] && [ -f "$tmp/cr/log.csv" ] && ok "CR-only line ends and a BOM are read (exit $rc)" ||
    bad "CR-only / BOM scenario: exit $rc"
  ;;
options)
  for c in $commands; do
    files=$(sources_of "$c")
    if [ -z "$files" ]; then bad "$c: no source file known (add it to sources_of in this test)"; continue; fi
    help=$("$wbl" "$c" --help 2>&1) || bad "$c --help exited $?"
    opts=$(grep -ohE '"--?[A-Za-z][A-Za-z0-9-]*"' $files | tr -d '"' | sort -u | grep -vxE -- '--help|-h')
    n=0
    for o in $opts; do
      n=$((n + 1))
      printf '%s\n' "$help" | grep -qE -- "(^|[^A-Za-z0-9-])$o([^A-Za-z0-9-]|$)" || bad "$c: option $o is parsed but not in '$c --help'"
    done
    printf '%s\n' "$help" | grep -qi 'exit status' || bad "$c: '$c --help' does not give the exit status"
    ok "$c: $n options, each in '$c --help': $(echo $opts)"
  done
  "$wbl" --help | grep -qE -- '--help.*-h|-h.*--help' || bad "wbl --help does not document --help / -h"
  ;;
basics)
  version=$(sed -n 's/^project(wbl VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
  out=$("$wbl" --version); rc=$?
  [ $rc -eq 0 ] && [ "$out" = "wbl $version" ] && ok "wbl --version: $out" || bad "wbl --version gave '$out' (exit $rc), CMake says $version"
  for c in $commands; do
    a=$("$wbl" help "$c" 2>&1); ra=$?
    b=$("$wbl" "$c" --help 2>&1); rb=$?
    [ $ra -eq 0 ] && [ $rb -eq 0 ] && [ "$a" = "$b" ] && [ -n "$a" ] && ok "wbl help $c = wbl $c --help" ||
      bad "wbl help $c (exit $ra) differs from wbl $c --help (exit $rb)"
  done
  expect() {  # expect <exit code> <description> <args...>
    local want=$1 what=$2; shift 2
    "$wbl" "$@" >/dev/null 2>&1; local rc=$?
    [ $rc -eq "$want" ] && ok "$what: exit $rc" || bad "$what: exit $rc, expected $want"
  }
  expect 0 "wbl --help" --help
  expect 0 "wbl -h" -h
  expect 2 "wbl (no command)"
  expect 2 "wbl nosuchcommand" nosuchcommand
  expect 2 "wbl help nosuchcommand" help nosuchcommand
  expect 2 "wbl run --nosuchoption" run --nosuchoption
  expect 2 "wbl run (no scenario)" run
  expect 2 "wbl run nosuchscenario" run nosuchscenario_wbl_cli_test
  expect 2 "wbl scenarios extra" scenarios extra
  expect 2 "wbl bench --nosuchoption" bench --nosuchoption
  expect 2 "wbl campaign --nosuchoption" campaign --seed 1 --n 1 --nosuchoption
  expect 2 "wbl campaign (no --seed)" campaign --n 1
  expect 2 "wbl campaign --n 0" campaign --seed 1 --n 0
  expect 2 "wbl campaign --family nosuchfamily" campaign --seed 1 --n 1 --family nosuchfamily
  help=$("$wbl" --help)
  for code in "0 = passed" "1 = checks failed" "2 = usage or input error"; do
    printf '%s\n' "$help" | grep -qF "$code" || bad "wbl --help does not document '$code'"
  done
  ;;
*) echo "usage: $0 <wbl> <source root> options|basics" >&2; exit 2 ;;
esac
[ $fail -eq 0 ] && echo "PASS" || echo "FAILED"
exit $fail
