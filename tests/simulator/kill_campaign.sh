#!/usr/bin/env bash
# Kills at random and at the writer's named stages, each resumed to the end and compared with
# an uninterrupted run, bit for bit, in every dataset of the record (/observables, /particles,
# /contacts, /flushed_counts) and in the final checkpoint's state. The tiny scene with event
# windows (held snapshots) and periodic snapshots, the asynchronous writer (the default).
# Named stages (SHEARSIM_FAULT, simulator/protocol/protocol.cpp): after the record's flush,
# after the held-snapshot file, after the checkpoint's rename, at checkpoints inside the
# shear stage, where windows are open. Random kills: SIGKILL after a random time.
#   kill_campaign.sh BUILD_BIN_DIR SOURCE_DIR [RANDOM_KILLS]
set -euo pipefail
bin="$1"
src="$2"
n_random="${3:-20}"
command -v /usr/bin/python3 >/dev/null && /usr/bin/python3 -c "import h5py" 2>/dev/null ||
  { echo "SKIPPED: needs Debian's python3-h5py"; exit 77; }
work="$(mktemp -d /tmp/shearsim_kills.XXXXXX)"
trap 'rm -rf "$work"' EXIT
same="$src/tests/tools/same_record.py"
opts=(--config "$src/simulator/scenes/tiny.ini" --protocol.strain_target=0.2 --output.event_snapshot_every=100
      --trigger.warmup=50 --trigger.threshold=2.5 --output.checkpoint_every=2000 --output.snapshot_every=4000
      --output.progress_seconds=0)
"$bin/shearsim" "${opts[@]}" --output.file="$work/straight.h5" > "$work/straight.log" 2>&1 ||
  { cat "$work/straight.log"; exit 1; }
windows=$(/usr/bin/python3 -c "import h5py,sys; f=h5py.File(sys.argv[1],'r'); w=f['particles/all/event_window/value'][...]; print(int(w.max())+1 if len(w) else 0)" "$work/straight.h5")
[ "$windows" -ge 1 ] || { echo "FAIL: the straight run opened no event window"; exit 1; }

compare() {  # the resumed run against the straight one
  local d="$1"
  /usr/bin/python3 "$same" "$work/straight.h5" "$d/r.h5" --skip-attr config_text --skip-param run/run_id \
    --skip-param output/file --skip-param output/checkpoint > "$d/cmp" 2>&1 || { cat "$d/cmp"; return 1; }
  /usr/bin/python3 "$same" "$work/straight.h5.ckpt.h5" "$d/r.h5.ckpt.h5" --only /particles --only /history \
    --only /accumulators > "$d/cmp_ck" 2>&1 || { cat "$d/cmp_ck"; return 1; }
}

finish() {  # resume until the run ends (a kill before the first checkpoint: start again)
  local d="$1"
  for _ in 1 2 3; do
    if [ -f "$d/r.h5.ckpt.h5" ]; then
      "$bin/shearsim" --resume "$d/r.h5.ckpt.h5" --output.progress_seconds=0 >> "$d/log" 2>&1 && return 0
    else
      "$bin/shearsim" "${opts[@]}" --output.file="$d/r.h5" >> "$d/log" 2>&1 && return 0
    fi
  done
  cat "$d/log"
  return 1
}

killed=0 identical=0 k=0
run_case() {  # $1: label; the rest: how the first attempt runs
  local label="$1"
  shift
  k=$((k + 1))
  local d="$work/case$k"
  mkdir -p "$d"
  local rc=0
  "$@" "$d" || rc=$?
  if [ "$rc" -ne 137 ]; then
    echo "FAIL: case $k ($label) was not killed (rc $rc)"
    cat "$d/log"
    exit 1
  fi
  killed=$((killed + 1))
  finish "$d" || { echo "FAIL: case $k ($label): the resume failed"; exit 1; }
  if compare "$d"; then
    identical=$((identical + 1))
  else
    echo "FAIL: case $k ($label): the resumed run differs from the uninterrupted one"
    exit 1
  fi
  rm -rf "$d"
}

at_stage() {  # $1 stage, $2 n, $3 dir
  SHEARSIM_FAULT="$1:$2" "$bin/shearsim" "${opts[@]}" --output.file="$3/r.h5" > "$3/log" 2>&1
}
at_random() {  # $1 seconds, $2 dir; a run that ends before its kill (a faster machine than the
  # straight run's) is run again with half the time, up to four times
  local t="$1" rc=0
  for _ in 1 2 3 4; do
    rm -f "$2"/r.h5*
    "$bin/shearsim" "${opts[@]}" --output.file="$2/r.h5" > "$2/log" 2>&1 &
    local pid=$!
    sleep "$t"
    kill -9 "$pid" 2>/dev/null || true
    rc=0
    wait "$pid" || rc=$?
    [ "$rc" -eq 0 ] || return "$rc"
    t=$(awk -v t="$t" 'BEGIN { printf "%.2f", t / 2 }')
  done
  return "$rc"
}

# checkpoints 28 to 48 lie in the shear stage of this run (every 2000 steps from step 52 800 on)
for stage in record_flush held_file checkpoint_rename; do
  for n in 28 31 34 37 40 43 46; do run_case "$stage at checkpoint $n" at_stage "$stage" "$n"; done
done
# the straight run's length sets the range of the random times
total=$(awk '/wall time/ {for (i = 1; i <= NF; i++) if ($i == "time") print $(i + 1)}' "$work/straight.log")
RANDOM=12345
for _ in $(seq "$n_random"); do
  t=$(awk -v r="$RANDOM" -v T="$total" 'BEGIN { printf "%.2f", 0.1 + (r / 32767) * 0.85 * T }')
  run_case "random kill after $t s" at_random "$t"
done
echo "$identical of $killed killed runs resumed bit-identical to the uninterrupted one ($windows event windows in it)"
[ "$identical" -eq "$killed" ] && [ "$killed" -ge 40 ] || { echo "FAIL"; exit 1; }
echo "PASS"
