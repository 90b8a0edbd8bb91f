#!/usr/bin/env bash
# The one dependency direction firmware <- hal <- sim <- host/tools (layers 0 <- 1 <- 2 <- 3; tests/ may use
# anything), checked on includes and on CMake links:
#  - includes: every `#include "wbl/..."` (or <wbl/...>) in a source file of a layer must name a header that lies
#    under an include/ folder of that layer or a lower one (a header belongs to the top-level folder whose include/
#    tree holds it: firmware/include/wbl/hqp/hqp.hpp is firmware's, sim/io/include/wbl/io/... is sim's);
#  - links: every project target (wbl_* or wbl::*) named in a target_link_libraries() of a layer's CMake file must
#    be defined (add_library/add_executable, ALIAS included) in that layer or a lower one. Targets of the top-level
#    CMakeLists.txt (build options, Eigen) count as layer 0. A target name built from a variable (wbl_fw_${name})
#    matches the definitions with the same pattern; a variable set() in the same file is expanded.
# Prints every violation (file:line) and exits 1 if there is one.
# Usage: tools/ci/check_dependency_direction.sh [source root]   (default: this checkout)
set -uo pipefail
root=${1:-$(cd "$(dirname "$0")/../.." && pwd)}
cd "$root" || exit 2
layer_folders=(firmware hal sim host tools)
declare -A layer_of_folder=([firmware]=0 [hal]=1 [sim]=2 [host]=3 [tools]=3 [.]=0)
layer_names=("firmware" "hal" "sim" "host/tools")
present=()
for f in "${layer_folders[@]}"; do [ -d "$f" ] && present+=("$f"); done
bad=0

# top_folder <path>: the first path component (. for a file at the root).
top_folder() { case "$1" in */*) echo "${1%%/*}" ;; *) echo . ;; esac; }

# ---- headers: wbl/<rel> -> owning top-level folder -------------------------------------------------------------
declare -A owner_of_header=()
while IFS= read -r h; do
  rel=wbl/${h#*/include/wbl/}
  owner=$(top_folder "$h")
  if [ -n "${owner_of_header[$rel]:-}" ] && [ "${owner_of_header[$rel]}" != "$owner" ]; then
    echo "header in two layers: $rel (${owner_of_header[$rel]} and $owner)"; bad=1
  fi
  owner_of_header[$rel]=$owner
done < <([ ${#present[@]} -gt 0 ] && find "${present[@]}" -path '*/include/wbl/*' -type f | sort)

# ---- includes --------------------------------------------------------------------------------------------------
while IFS= read -r hit; do
  file=${hit%%:*}; rest=${hit#*:}; line=${rest%%:*}; text=${rest#*:}
  header=wbl/${text#*wbl/}
  from=${file%%/*}
  owner=${owner_of_header[$header]:-}
  if [ -z "$owner" ]; then
    echo "include of a wbl/ header that no include/ folder holds: $file:$line: $header"; bad=1
    continue
  fi
  if [ "${layer_of_folder[$owner]}" -gt "${layer_of_folder[$from]}" ]; then
    echo "include against the dependency direction: $file:$line: $header is in $owner/" \
         "(layer ${layer_names[${layer_of_folder[$owner]}]}), above $from/ (layer ${layer_names[${layer_of_folder[$from]}]})"
    bad=1
  fi
done < <([ ${#present[@]} -gt 0 ] && grep -rnoE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.cc' \
           --include='*.c' --include='*.in' '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]wbl/[^">]*' \
           "${present[@]}" 2>/dev/null | sort)

# ---- CMake: definitions and links ------------------------------------------------------------------------------
# cmake_calls <file>: one line per add_library/add_executable/target_link_libraries/set call, comments removed and
# continuation lines joined: "<line> <command> <arg>...". set() variables of the file are expanded in later calls.
cmake_calls() {
  awk '
    { sub(/(^|[[:space:]])#.*$/, "") }
    {
      if (open) { buf = buf " " $0 } else {
        if (match($0, /(add_library|add_executable|target_link_libraries|set)[[:space:]]*\(/) == 0) next
        if (RSTART > 1 && substr($0, RSTART - 1, 1) ~ /[A-Za-z0-9_]/) next
        start = NR; buf = substr($0, RSTART); open = 1
      }
      if (index(buf, ")") == 0) next
      open = 0
      cmd = buf; sub(/[[:space:]]*\(.*/, "", cmd)
      args = buf; sub(/^[^(]*\(/, "", args); sub(/\).*$/, "", args)
      n = split(args, a, /[[:space:]]+/)
      out = ""; first = ""
      for (i = 1; i <= n; i++) {
        if (a[i] == "") continue
        w = a[i]
        while (match(w, /\$\{[A-Za-z0-9_]+\}/)) {
          v = substr(w, RSTART + 2, RLENGTH - 3)
          if (v in vars) w = substr(w, 1, RSTART - 1) vars[v] substr(w, RSTART + RLENGTH)
          else w = substr(w, 1, RSTART - 1) "*" substr(w, RSTART + RLENGTH)
        }
        if (first == "") first = w
        else out = out " " w
      }
      if (cmd == "set") { vars[first] = substr(out, 2); next }
      print start, cmd, first out
    }' "$1"
}
declare -A layer_of_target=()
cmake_files=()
while IFS= read -r f; do cmake_files+=("$f"); done < <(
  { [ -f CMakeLists.txt ] && echo CMakeLists.txt
    [ ${#present[@]} -gt 0 ] && find "${present[@]}" \( -name CMakeLists.txt -o -name '*.cmake' \) -type f; } | sort)
for f in "${cmake_files[@]}"; do
  layer=${layer_of_folder[$(top_folder "$f")]}
  while read -r _ cmd name rest; do
    case "$cmd" in add_library|add_executable) ;; *) continue ;; esac
    layer_of_target[$name]=$layer
  done < <(cmake_calls "$f")
done
# target_layer <name>: sets $found to the layer of the project target <name> (a pattern with * matches the same
# pattern), or to nothing for a target that is not the project's (Eigen3::Eigen, box2d, GTest::gtest, ...).
target_layer() {
  found=${layer_of_target[$1]:-}
  [ -n "$found" ] && return
  local t
  for t in "${!layer_of_target[@]}"; do
    case "$t" in *'*'*) [[ $1 == $t ]] && { found=${layer_of_target[$t]}; return; } ;; esac
  done
}
for f in "${cmake_files[@]}"; do
  file_layer=${layer_of_folder[$(top_folder "$f")]}
  while read -r line cmd name rest; do
    [ "$cmd" = target_link_libraries ] || continue
    target_layer "$name"; from=${found:-$file_layer}
    for dep in $rest; do
      case "$dep" in PUBLIC|PRIVATE|INTERFACE|wbl::*|wbl_*) ;; *) continue ;; esac
      case "$dep" in PUBLIC|PRIVATE|INTERFACE) continue ;; esac
      target_layer "$dep"; to=$found
      if [ -z "$to" ]; then
        [ "$dep" = '*' ] || { echo "link to a project target that no CMake file defines: $f:$line: $name -> $dep"; bad=1; }
        continue
      fi
      if [ "$to" -gt "$from" ]; then
        echo "link against the dependency direction: $f:$line: $name (layer ${layer_names[$from]}) links $dep" \
             "(layer ${layer_names[$to]})"
        bad=1
      fi
    done
  done < <(cmake_calls "$f")
done

if [ $bad -ne 0 ]; then
  echo "check_dependency_direction: firmware <- hal <- sim <- host/tools: a layer uses only its own or lower layers" \
       "(move the shared code down)" >&2
  exit 1
fi
echo "check_dependency_direction: every wbl/ include and every wbl target link follows firmware <- hal <- sim <- host/tools"
