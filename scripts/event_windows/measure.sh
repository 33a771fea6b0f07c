#!/usr/bin/env bash
# README "Measured on the paper's box" (event windows): one prepared state, then strain 3
# without snapshots, with event windows, and with periodic snapshots at the same cadence;
# then the same for the Type-II point phi 0.622, Sl 1, U = 0.1 cm/s. Records go to $OUT
# (default ew-runs/, not committed; the periodic records are several GB). Resumable: a
# finished run leaves NAME.done. About an hour on one core of the 2-core machine.
#   scripts/event_windows/measure.sh            then   scripts/event_windows/report.sh
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="${OUT:-$root/ew-runs}"
mkdir -p "$out" && cd "$out"
[ -x shearsim ] || cp "$root/build/bin/shearsim" shearsim
one() {  # name args...
  local name=$1; shift
  [ -f "$name.done" ] && return
  rm -f "$name.h5" "$name.h5.ckpt.h5" "$name.h5.ckpt.h5.held-a.h5" "$name.h5.ckpt.h5.held-b.h5"
  ./shearsim "$@" --output.file="$name.h5" > "$name.log" 2>&1 && touch "$name.done"
}
prepare() {  # checkpoint args...
  local ck=$1; shift
  [ -f "$ck" ] || ./shearsim "$@" --protocol.strain_target=0 --output.file="${ck%.ckpt.h5}.h5" \
      --output.checkpoint="$ck" --output.snapshot_every=0 > "${ck%.ckpt.h5}.log" 2>&1
}
paper=(--config "$root/simulator/scenes/paper.ini" --protocol.seed=1 --output.progress_seconds=60)
# Type-I point: phi 0.671, Sl 0.01, U = 1 cm/s, dt 8e-5 s; a sample and a dense snapshot every 100 steps
a=("${paper[@]}" --scene.phi=0.671 --contact.slipperiness=0.01 --protocol.wall_speed=0.01 --integration.dt=8e-5)
prepare prep.ckpt.h5 "${a[@]}"
a+=(--start.file=prep.ckpt.h5 --start.format=checkpoint --protocol.strain_target=3
    --output.sample_every=100 --output.checkpoint_every=0)
for k in 1 2 3; do
  one "none$k" "${a[@]}" --output.snapshot_every=0
  one "win$k" "${a[@]}" --output.snapshot_every=0 --output.event_snapshot_every=100
done
one wintight "${a[@]}" --output.snapshot_every=0 --output.event_snapshot_every=100 \
    --output.event_window_before=0.004 --output.event_window_after=0.003
one periodic1 "${a[@]}" --output.snapshot_every=100
# Type-II point: phi 0.622, Sl 1, U = 0.1 cm/s, dt 2e-4 s; every 400 steps (strain 4.6e-4)
b=("${paper[@]}" --scene.phi=0.622 --contact.slipperiness=1 --protocol.wall_speed=0.001 --integration.dt=2e-4)
prepare prep2.ckpt.h5 "${b[@]}"
b+=(--start.file=prep2.ckpt.h5 --start.format=checkpoint --protocol.strain_target=3
    --output.sample_every=400 --output.checkpoint_every=0)
one t2none "${b[@]}" --output.snapshot_every=0
one t2win "${b[@]}" --output.snapshot_every=0 --output.event_snapshot_every=400
one t2periodic "${b[@]}" --output.snapshot_every=400
