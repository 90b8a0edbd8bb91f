#!/usr/bin/env bash
# The dependency direction firmware <- hal <- sim <- host/tools, and tests may include anything, but nothing outside
# tests/ uses a header from tests/: no `#include` naming tests/, and no CMake file outside tests/ putting a folder of
# tests/ on an include path. Prints every violation (file:line) and exits 1 if there is one. The direction between the
# other layers is tools/ci/check_dependency_direction.sh's.
# Usage: tools/ci/check_layout.sh [source root]   (default: this checkout)
set -uo pipefail
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$root" || exit 2
bad=0
# Sources: an include that names a path through tests/ (any depth: "tests/...", "../tests/...", "../../tests/...").
while IFS= read -r hit; do
  echo "include from tests/ outside tests/: $hit"; bad=1
done < <(grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.c' --include='*.cc' \
           '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]([^">]*/)?tests/' \
           --exclude-dir=tests --exclude-dir=build --exclude-dir=out --exclude-dir=.git . 2>/dev/null)
# CMake: a (non-comment) line outside tests/ that points into the source tree's tests/ folder (include directories,
# sources). add_subdirectory(tests) in the top-level CMakeLists.txt is how the tests are built, not a use.
while IFS= read -r hit; do
  line=${hit#*:*:}
  case "$line" in
    *'#'*) line=${line%%#*} ;;
  esac
  if printf '%s\n' "$line" | grep -qE '(_DIR\}|\.\.|CMAKE_CURRENT_LIST_DIR\})/tests(/|[[:space:]]|\)|$)'; then
    echo "CMake path into tests/ outside tests/: $hit"; bad=1
  fi
done < <(grep -rnE --include='CMakeLists.txt' --include='*.cmake' '/tests' \
           --exclude-dir=tests --exclude-dir=build --exclude-dir=out --exclude-dir=.git . 2>/dev/null)
if [ $bad -ne 0 ]; then
  echo "check_layout: tests/ may include anything; nothing else may include from tests/ (move shared code out)" >&2
  exit 1
fi
echo "check_layout: no file outside tests/ uses a header from tests/"
