#!/usr/bin/env bash
# Leave-out check: does a CH scene run as fast when the Stribeck and frictionless laws are not
# compiled in at all? Builds bench_paper a second time with -DSHEARSIM_CH_ONLY=ON, then runs
# both binaries on the same cached paper state, alternating, and prints each CH figure and the
# ratio. Usage: bench/leave_out.sh [steps] [rounds]   (after scripts/ensure-deps.sh)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
steps="${1:-20000}"
rounds="${2:-3}"
cmake -S "$root" -B "$root/build-ch-only" -DCMAKE_BUILD_TYPE=Release -DSHEARSIM_CH_ONLY=ON >/dev/null
cmake --build "$root/build-ch-only" --target bench_paper -j"$(nproc)" >/dev/null
state="$root/build/bench_paper_sheared.ckpt.h5"
full="$root/build/bin/bench_paper"
only="$root/build-ch-only/bin/bench_paper"
opts=(--state "$state" --threads-list 1 --no-lammps --identity-steps 0)
[ -f "$state" ] || "$full" "${opts[@]}" --steps 100 --repeats 1 >/dev/null
# the CH row of the production kernel: "ours ch fast 1 <us/particle-step> ..."
ch_figure() { awk '$1 == "ours" && $2 == "ch" && $3 == "fast" && $4 == 1 {print $5}'; }
for r in $(seq "$rounds"); do
  a=$("$full" "${opts[@]}" --steps "$steps" | ch_figure)
  b=$("$only" "${opts[@]}" --steps "$steps" | ch_figure)
  echo "round $r: CH us/particle-step, all laws compiled: $a   CH only: $b   ratio all/only: $(echo "$a / $b" | bc -l | cut -c1-5)"
done
