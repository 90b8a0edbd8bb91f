#!/usr/bin/env bash
# The C++ sources of firmware/ and hal/ against the top-level .clang-format (clang-format 14, Debian 12's
# `clang-format`; other versions lay some constructs out differently). Usage: tools/ci/check_format.sh [--fix]
#   (no option)  clang-format --dry-run -Werror: lists every place that differs, exits non-zero if any does
#   --fix        rewrites the files in place (clang-format -i)
# CLANG_FORMAT overrides the program. Run from anywhere; checks the tree the script is in.
set -euo pipefail
source "$(dirname "$0")/lib.sh"
cd "$wbl_root"
fix=0
if [ "${1:-}" = --fix ]; then fix=1; shift; fi
[ $# -eq 0 ] || { echo "usage: $0 [--fix]" >&2; exit 2; }
cf=${CLANG_FORMAT:-$(command -v clang-format-14 || command -v clang-format || echo clang-format-14)}
wbl_need "$cf"
mapfile -t files < <(find firmware hal -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) | sort)
[ ${#files[@]} -gt 0 ] || { echo "check_format: no sources found" >&2; exit 1; }
if [ $fix -eq 1 ]; then
  "$cf" -i --style=file "${files[@]}"
  echo "check_format: formatted ${#files[@]} files with $("$cf" --version)"
  exit 0
fi
if ! "$cf" --dry-run -Werror --style=file "${files[@]}"; then
  echo "check_format: FAILED: the files above differ from .clang-format (tools/ci/check_format.sh --fix rewrites them)" >&2
  exit 1
fi
echo "check_format: ${#files[@]} files in firmware/ and hal/ match .clang-format"
