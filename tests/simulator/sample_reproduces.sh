#!/usr/bin/env bash
# The committed demo record (data-samples/demo/demo_series.h5) is what this build makes: the
# demo scene rerun as data-samples/make.sh runs it must give the same time series, bit for
# bit. A change that moves any rounding (an intended one too) fails here until the samples
# are remade with data-samples/make.sh. Usage: sample_reproduces.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
"$bin/shearsim" --config "$src/simulator/scenes/demo.ini" --output.file="$work/demo.h5" \
  --output.snapshot_every=0 --output.checkpoint="$work/demo.ckpt.h5" --output.progress_seconds=0 > "$work/log" 2>&1 ||
  { cat "$work/log"; exit 1; }
if ! /usr/bin/python3 "$src/tests/tools/same_record.py" "$src/data-samples/demo/demo_series.h5" "$work/demo.h5" \
     --only /observables > "$work/diff" 2>&1; then
  head -20 "$work/diff"
  echo "data-samples/demo/demo_series.h5 is not what this build makes: remake the samples with data-samples/make.sh"
  exit 1
fi
echo "the demo record's /observables are the committed sample's, bit for bit"
