#!/usr/bin/env bash
# Regenerates data-samples/demo/ from a run of the main job: every file there comes from
# scripts/main-job.sh, except the record, which is rerun with snapshots off to stay small
# (the trajectory is the same bit for bit: snapshots only add output on their steps), and
# the OVITO export, of which two events are kept. Usage: data-samples/make.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="$(mktemp -d)"
"$root/scripts/main-job.sh" "$work" > "$work/main-job.txt"
dst="$root/data-samples/demo"
rm -rf "$dst"
mkdir -p "$dst/export" "$dst/plots"
cp "$work"/{summary.json,catalog.h5,catalog.csv,increments.json,increments.csv,cdf.csv,spectrum.csv,stats.json,main-job.txt} "$dst/"
cp "$work"/plots/*.png "$dst/plots/"
cp "$work"/export/{README.txt,export.json} "$dst/export/" 2>/dev/null || true
for k in 0000 0004; do cp "$work"/export/event_"$k".* "$dst/export/" 2>/dev/null || true; done
"$root/build/bin/shearsim" --config "$root/simulator/scenes/demo.ini" --output.file="$dst/demo_series.h5" \
  --output.snapshot_every=0 --output.checkpoint="$work/series.ckpt.h5" --output.progress_seconds=0
sed -i "s|$work|out|g" "$dst/main-job.txt"
du -sh "$dst"
