#!/usr/bin/env bash
# A full disk while writing: a checkpoint, a record, a catalog. Each must stop with the file
# error's exit code 3 and a one-line message naming the file and "No space left on device", never
# a signal (HDF5 used to crash at exit, SIGSEGV, after a failed close); leave no temporary file;
# keep the last good checkpoint; and a run stopped by its full record must, once space is free
# again, resume from its checkpoint to the same series as a run that never stopped.
# The disk is an 8 MiB tmpfs filled up to a few KB; skipped (77) where it cannot be mounted.
#   disk_full.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
work="$(mktemp -d)"
disk="$work/disk"
mkdir -p "$disk"
if ! mount -t tmpfs -o size=8m tmpfs "$disk" 2>/dev/null; then
  echo "SKIPPED: cannot mount a tmpfs here (needs root and mount rights)"
  rm -rf "$work"
  exit 77
fi
trap 'umount "$disk" 2>/dev/null; rm -rf "$work"' EXIT
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }

fill_to() {  # leave $1 KB free on the tmpfs
  rm -f "$disk"/*
  local avail
  avail=$(df -k --output=avail "$disk" | tail -1)
  dd if=/dev/zero of="$disk/filler" bs=1k count=$((avail - $1)) status=none
}
# the run's exit code must be 3 and its last stderr line a one-line, named disk-full message
expect_disk_full() {  # label rc errfile path
  local label="$1" rc="$2" err="$3" path="$4"
  [ "$rc" -eq 3 ] || fail "$label: exit code $rc, expected 3 (file error)$([ "$rc" -gt 128 ] && echo ", signal $((rc - 128))")"
  grep -q "No space left on device" "$err" || fail "$label: no 'No space left on device' in: $(tail -2 "$err")"
  grep -q "$path" "$err" || fail "$label: the message does not name $path"
  # the error line and the next line must not be one message broken in two
  local line
  line=$(grep -n "error:" "$err" | tail -1 | cut -d: -f1)
  [ -n "$line" ] && [ "$(sed -n "$((line + 1))p" "$err")" = "" ] || fail "$label: the message runs over more than one line"
  if ls "$disk"/*.tmp >/dev/null 2>&1; then fail "$label: temporary file left: $(ls "$disk"/*.tmp)"; fi
}

scene=(--config "$src/simulator/scenes/tiny.ini" --output.progress_seconds=0)

# 1. checkpoints on the full disk (the record elsewhere): the first or a later checkpoint fails
for free in 40 80 120 180; do
  fill_to "$free"
  rc=0
  "$bin/shearsim" "${scene[@]}" --output.file="$work/r$free.h5" --output.checkpoint="$disk/c.h5" \
    --output.checkpoint_every=2000 >"$work/out" 2>"$work/err" || rc=$?
  expect_disk_full "checkpoint, $free KB free" "$rc" "$work/err" "$disk/c.h5"
  if [ -f "$disk/c.h5" ]; then  # a checkpoint that is there is a whole one
    h5dump -a /step "$disk/c.h5" >/dev/null 2>&1 || fail "checkpoint, $free KB free: the checkpoint left does not read"
  fi
done

# 2. the record on the full disk: the run stops, the record reads up to its last flush, and
#    with space again the run resumes from its checkpoint to the uninterrupted run's series
"$bin/shearsim" "${scene[@]}" --output.file="$work/straight.h5" --output.checkpoint="$work/straight.ckpt.h5" \
  --output.checkpoint_every=2000 >/dev/null 2>&1
fill_to 600
rc=0
"$bin/shearsim" "${scene[@]}" --output.file="$disk/r.h5" --output.checkpoint="$work/c.h5" \
  --output.checkpoint_every=2000 >"$work/out" 2>"$work/err" || rc=$?
expect_disk_full "record, 600 KB free" "$rc" "$work/err" "$disk/r.h5"
h5dump -H "$disk/r.h5" >/dev/null 2>&1 || fail "record, 600 KB free: the stopped record does not open"
rm -f "$disk/filler"
rc=0
"$bin/shearsim" --resume "$work/c.h5" >"$work/out" 2>"$work/err" || rc=$?
if [ "$rc" -ne 0 ]; then
  fail "resume after the disk was freed: exit code $rc: $(tail -2 "$work/err")"
elif ! /usr/bin/python3 "$src/tests/tools/same_record.py" "$work/straight.h5" "$disk/r.h5" --only /observables \
       --only /particles --only /contacts >"$work/cmp" 2>&1; then
  fail "the resumed record differs from the uninterrupted run's: $(sed -n 2,4p "$work/cmp")"
fi

# 3. a catalog on the full disk (the catalog and its CSV are both on it)
for free in 8 12 16 24; do
  fill_to "$free"
  rc=0
  "$bin/quakes" catalog "$work/straight.h5" -o "$disk/cat.h5" --csv "$disk/cat.csv" >"$work/out" 2>"$work/err" || rc=$?
  expect_disk_full "catalog, $free KB free" "$rc" "$work/err" "$disk/cat"
  [ ! -e "$disk/cat.h5" ] || fail "catalog, $free KB free: a catalog was left although the command failed"
done

[ "$fails" -eq 0 ] || exit 1
echo "PASS"
