#!/usr/bin/env bash
# Run time with and without event windows, measured as alternating short runs (strain 0.5 from
# measure.sh's prepared state at phi 0.671), so that a drift of the machine's speed hits both
# alike. Prints each run's shear-stage seconds per unit strain, then the medians.
#   scripts/event_windows/timing.sh [pairs]      (after measure.sh has made prep.ckpt.h5)
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "${OUT:-$root/ew-runs}"
pairs="${1:-5}"
a=(--config "$root/simulator/scenes/paper.ini" --protocol.seed=1 --output.progress_seconds=0
   --scene.phi=0.671 --contact.slipperiness=0.01 --protocol.wall_speed=0.01 --integration.dt=8e-5
   --start.file=prep.ckpt.h5 --start.format=checkpoint --protocol.strain_target=0.5
   --output.sample_every=100 --output.checkpoint_every=0 --output.snapshot_every=0)
per_strain() { grep -o 'shear stage: [0-9.]*' "$1" | awk '{print $3}'; }
: > timing.txt
for k in $(seq "$pairs"); do
  ./shearsim "${a[@]}" --output.file=tnone.h5 > tnone.log 2>&1
  ./shearsim "${a[@]}" --output.file=twin.h5 --output.event_snapshot_every=100 > twin.log 2>&1
  echo "none $(per_strain tnone.log) windows $(per_strain twin.log)" | tee -a timing.txt
done
/usr/bin/python3 -c "
import statistics as st
rows=[l.split() for l in open('timing.txt')]
n=[float(r[1]) for r in rows]; w=[float(r[3]) for r in rows]
print('median none %.2f, windows %.2f s per unit strain: windows/none = %.3f' % (st.median(n), st.median(w), st.median(w)/st.median(n)))"
rm -f tnone.h5 twin.h5 tnone.h5.ckpt.h5 twin.h5.ckpt.h5 twin.h5.ckpt.h5.held-a.h5 twin.h5.ckpt.h5.held-b.h5
