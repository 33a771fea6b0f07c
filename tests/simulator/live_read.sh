#!/usr/bin/env bash
# quakes reading a record while shearsim writes it: every read sees a consistent prefix. A
# read may find too little shear yet (exit 4, a data error naming the record); it must never
# fail on the file (exit 3: a lock held by the writer, a dataset shorter than
# /flushed_counts). At least 55 reads during one run.   live_read.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
"$bin/shearsim" --config "$src/simulator/scenes/tiny.ini" --protocol.strain_target=1.0 --output.file=live.h5 --output.checkpoint_every=4000 \
  --output.snapshot_every=2000 --output.progress_seconds=0 2>run.err &
pid=$!
reads=0 ok=0 short=0
while kill -0 "$pid" 2>/dev/null || [ "$reads" -lt 55 ]; do
  [ -e live.h5 ] || { sleep 0.01; continue; }
  rc=0
  "$bin/quakes" summary live.h5 >out 2>err || rc=$?
  reads=$((reads + 1))
  case "$rc" in
    0) ok=$((ok + 1)) ;;
    4) short=$((short + 1)) ;;
    *) echo "FAIL: read $reads of the live record exited $rc: $(cat err)"; kill "$pid" 2>/dev/null; exit 1 ;;
  esac
  kill -0 "$pid" 2>/dev/null || [ "$reads" -lt 200 ] || break
done
wait "$pid" || { echo "FAIL: the run failed: $(cat run.err)"; exit 1; }
echo "$reads reads of the live record: $ok analysed, $short with too little shear yet (exit 4), none failed on the file"
[ "$reads" -ge 55 ] || { echo "FAIL: only $reads reads"; exit 1; }
echo PASS
