#!/usr/bin/env bash
# The `wbl` command line as people expect it. Usage: cli_test.sh <wbl program> <source root> <options|basics>
#   options: every option a command's source parses (each string literal "--name" or "-x" of its source files)
#            appears in that command's --help, as does its exit status; --help/-h themselves are documented once,
#            in `wbl --help`. A command listed by `wbl --help` without a known source file fails the test.
#   basics:  wbl --version is the project version of CMakeLists.txt; wbl help <command> is <command> --help;
#            the exit codes: 0 help/version, 2 for no command, an unknown command, an unknown option, a missing
#            scenario; wbl --help documents 0, 1 and 2.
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
