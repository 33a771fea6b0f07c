#!/usr/bin/env bash
# The regime campaign of README "Regimes along phi = 0.671 and 0.622": the paper's box and
# preparation (simulator/scenes/paper.ini), SH friction, one run per (phi, Sl, seed) line of
# points.txt, two at a time. Resumable: a finished run leaves run.done; a stopped one resumes
# from its checkpoint. Records go to $OUT (default campaign/, not committed).
#   scripts/regimes/run_points.sh [points.txt] [jobs]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
points="${1:-$root/scripts/regimes/points.txt}"
jobs="${2:-2}"
out="${OUT:-$root/campaign}"
mkdir -p "$out"
# One binary for the whole campaign, even if build/ is rebuilt meanwhile.
[ -x "$out/shearsim" ] || cp "$root/build/bin/shearsim" "$out/shearsim"
"$out/shearsim" --help >/dev/null  # the frozen binary runs
one() {
  # phi sl seed U dt sample_every strain [tag]
  local phi=$1 sl=$2 seed=$3 u=$4 dt=$5 every=$6 strain=$7 tag=${8:-}
  local dir="$out/phi${phi}_sl${sl}_s${seed}${tag:+_$tag}"
  mkdir -p "$dir"
  [ -f "$dir/run.done" ] && return 0
  # one process per run, even with two runners over the same list
  exec 9>"$dir/lock"
  flock -n 9 || return 0
  local args=(--config "$root/simulator/scenes/paper.ini" --scene.phi="$phi" --contact.slipperiness="$sl"
              --protocol.seed="$seed" --protocol.wall_speed="$u" --protocol.strain_target="$strain"
              --integration.dt="$dt" --output.file="$dir/run.h5" --output.sample_every="$every"
              --output.snapshot_every=0 --output.checkpoint_every=200000 --output.progress_seconds=120)
  if [ -f "$dir/run.h5.ckpt.h5" ]; then
    "$out/shearsim" --resume "$dir/run.h5.ckpt.h5" >>"$dir/log.txt" 2>&1
  else
    "$out/shearsim" "${args[@]}" >"$dir/log.txt" 2>&1
  fi
  local rc=$?
  echo "$rc" >"$dir/rc"
  [ "$rc" -eq 0 ] && touch "$dir/run.done"
  return 0
}
export -f one
export root out
grep -v '^#' "$points" | grep -v '^\s*$' | xargs -P "$jobs" -L 1 bash -c 'one "$@"' _
