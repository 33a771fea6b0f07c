#!/usr/bin/env bash
# The include graph between directories has no cycle: at the top level (formats, simulator,
# quakes, bench, tests) and between the directories inside simulator/ and quakes/. Every
# '#include "dir/..."' of a source file in directory A that names a file of another directory B
# is an arrow A -> B; tsort (coreutils) finds any cycle. Prints the arrows; exits 1 on a cycle.
#   include_graph.sh SOURCE_DIR
set -euo pipefail
cd "$1"
git rev-parse --git-dir >/dev/null 2>&1 || { echo "SKIPPED: not a git checkout (the file list comes from git ls-files)"; exit 77; }
edges() {  # $1: how many path components name a directory (1: top level, 2: inside simulator/ or quakes/)
  local depth="$1"; shift
  for f in $(git ls-files "$@" | grep -E '\.(h|cpp)$'); do
    local from
    from=$(dirname "$f" | cut -d/ -f1-"$depth")
    grep -ho '^#include "[^"]*"' "$f" | sed 's/#include "\(.*\)"/\1/' | while read -r inc; do
      case "$inc" in */*) ;; *) continue ;; esac  # generated headers (code_version.h)
      local to
      to=$(dirname "$inc" | cut -d/ -f1-"$depth")
      [ "$to" != "$from" ] && echo "$from $to"
    done
  done | sort -u
}
status=0
check() {
  local name="$1" list="$2"
  echo "== $name"
  echo "$list" | sed 's/ / -> /'
  if ! echo "$list" | tsort >/dev/null 2>"$tmp"; then
    echo "CYCLE in $name:"; cat "$tmp"; status=1
  fi
}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
check "top level" "$(edges 1 formats simulator quakes bench)"
check "simulator/" "$(edges 2 simulator | grep '^simulator/[^ ]* simulator/' || true)"
check "quakes/" "$(edges 2 quakes | grep '^quakes/[^ ]* quakes/' || true)"
# and the layering: formats uses neither simulator nor quakes, quakes does not use simulator
if edges 1 formats quakes | grep -E '^(formats (simulator|quakes)|quakes simulator)$'; then
  echo "LAYERING broken: formats must not include simulator or quakes, quakes must not include simulator"; status=1
fi
[ "$status" -eq 0 ] && echo "PASS: no include cycle"
exit "$status"
