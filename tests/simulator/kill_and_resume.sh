#!/usr/bin/env bash
# A real crash: shearsim is killed with SIGKILL in the middle of its shear stage, resumed from
# its last checkpoint, and must end in the same state, bit for bit, as a run that was never
# interrupted; the killed run's record must read back (quakes reads it) and the resumed one
# must hold the same time series. Usage: kill_and_resume.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
opts=(--config "$src/simulator/scenes/tiny.ini" --protocol.strain_target=0.3 --output.checkpoint_every=2000
      --output.snapshot_every=4000 --output.progress_seconds=0)
"$bin/shearsim" "${opts[@]}" --output.file="$work/straight.h5" --output.checkpoint="$work/straight.ckpt.h5"

"$bin/shearsim" "${opts[@]}" --output.file="$work/killed.h5" --output.checkpoint="$work/killed.ckpt.h5" &
pid=$!
# wait until the run is well into its shear stage (stage 3 starts after ~52,800 steps)
for _ in $(seq 600); do
  sleep 0.1
  if [ -f "$work/killed.ckpt.h5" ]; then
    step=$(h5dump -a /step "$work/killed.ckpt.h5" 2>/dev/null | awk '/\(0\)/ {print $2}')
    if [ -n "$step" ] && [ "$step" -gt 70000 ]; then break; fi
  fi
done
kill -9 "$pid"
wait "$pid" 2>/dev/null || true
echo "killed at checkpoint step ${step:-none}"
[ -n "${step:-}" ] || { echo "no checkpoint inside the shear stage before the kill"; exit 1; }
# the record of the killed run reads back up to its last flush
"$bin/quakes" summary --json "$work/killed.h5" > /dev/null
# and as README "Reading a record" says: h5py opens it with swmr=True, refuses it plainly, and
# opens plainly a copy cleared with h5clear -s (checked where h5py is installed)
if /usr/bin/python3 -c "import h5py" 2>/dev/null; then
  cp "$work/killed.h5" "$work/copy.h5"
  h5clear -s "$work/copy.h5"
  /usr/bin/python3 - "$work/killed.h5" "$work/copy.h5" <<'PY'
import sys
import h5py
killed, copy = sys.argv[1], sys.argv[2]
with h5py.File(killed, "r", swmr=True) as f:
    n = int(f["flushed_counts"][0])
    assert n > 0 and f["observables/n_C/value"].shape[0] >= n, "swmr read"
try:
    h5py.File(killed, "r").close()
    sys.exit("README says plain h5py.File(killed, 'r') refuses a killed record, but it opened")
except OSError as e:
    assert "already open for write" in str(e), e
with h5py.File(copy, "r") as f:
    assert int(f["flushed_counts"][0]) == n, "the cleared copy"
print(f"killed record: swmr read {n} samples; plain read refused; cleared copy read plainly")
PY
fi
"$bin/shearsim" --resume "$work/killed.ckpt.h5" --output.progress_seconds=0
same="$src/tests/tools/same_record.py"
/usr/bin/python3 "$same" "$work/straight.ckpt.h5" "$work/killed.ckpt.h5" --only /particles --only /history \
  --only /accumulators || { echo "final state differs"; exit 1; }
/usr/bin/python3 "$same" "$work/straight.h5" "$work/killed.h5" --skip-attr config_text --skip-param run/run_id \
  --skip-param output/file --skip-param output/checkpoint || { echo "the records differ"; exit 1; }
echo "resumed run equals the uninterrupted one"
