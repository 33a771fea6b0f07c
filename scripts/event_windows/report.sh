#!/usr/bin/env bash
# The figures of README "Measured on the paper's box" from the records of measure.sh.
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "${OUT:-$root/ew-runs}"
q="$root/build/bin/quakes"
for r in none1 none2 none3 win1 win2 win3 wintight periodic1 t2none t2win t2periodic; do
  [ -f "$r.done" ] || continue
  printf '%-10s %12s bytes  %s\n' "$r" "$(stat -c %s "$r.h5")" "$(grep -o 'shear stage: [0-9.]* s per unit strain' "$r.log")"
done
for r in win1 wintight periodic1 t2win t2periodic; do
  [ -f "$r.done" ] || continue
  "$q" export "$r.h5" --all -o "ex_$r" 2>&1 | tail -1
  case $r in *periodic*) ;; *) /usr/bin/python3 "$root/scripts/event_windows/margins.py" "$r.h5" "ex_$r" ;; esac
done
# the windows' exports against the periodic record's, file by file
for p in "win1 periodic1" "wintight periodic1" "t2win t2periodic"; do
  set -- $p
  [ -d "ex_$1" ] && [ -d "ex_$2" ] || continue
  n=0 d=0
  for f in "ex_$1"/event_*; do n=$((n + 1)); cmp -s "$f" "ex_$2/$(basename "$f")" || d=$((d + 1)); done
  echo "$1 against $2: $n export files, $d differ"
done
