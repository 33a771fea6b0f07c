#!/usr/bin/env bash
# One writer per record (issue 27's reproducers 1 and 2, and a stale lock): while a run writes
# a record, a second run on that record and a resume of the live run's checkpoint are refused
# with exit code 2 naming the holder's pid, and the live run's record ends whole and equal to
# an uninterrupted run's; after a kill -9 the lock file stays behind but is stale, and the
# resume takes it.   one_writer.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
/usr/bin/python3 -c "import h5py" 2>/dev/null || { echo "SKIPPED: needs Debian's python3-h5py"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
opts=(--config "$src/simulator/scenes/tiny.ini" --protocol.strain_target=0.3 --output.event_snapshot_every=100
      --trigger.warmup=50 --trigger.threshold=2.5 --output.checkpoint_every=2000 --output.progress_seconds=0)
same=(/usr/bin/python3 "$src/tests/tools/same_record.py" --skip-attr config_text --skip-param run/run_id
      --skip-param output/file --skip-param output/checkpoint)
"$bin/shearsim" "${opts[@]}" --output.file=straight.h5 2>/dev/null

wait_for_checkpoint() {
  for _ in $(seq 400); do [ -f "$1" ] && return 0; sleep 0.02; done
  fail "no checkpoint $1 appeared"
}
"$bin/shearsim" "${opts[@]}" --output.file=same.h5 2>live.err &
live=$!
wait_for_checkpoint same.h5.ckpt.h5
rc=0; "$bin/shearsim" "${opts[@]}" --output.file=same.h5 2>second.err || rc=$?
[ "$rc" -eq 2 ] || fail "a second run on a live record exited $rc: $(cat second.err)"
grep -q "being written by another run: pid $live " second.err || fail "the refusal does not name pid $live: $(cat second.err)"
rc=0; "$bin/shearsim" --resume same.h5.ckpt.h5 2>resume.err || rc=$?
[ "$rc" -eq 2 ] || fail "a resume of the live run exited $rc: $(cat resume.err)"
grep -q "pid $live " resume.err || fail "the resume's refusal does not name pid $live: $(cat resume.err)"
wait "$live" || fail "the live run failed: $(cat live.err)"
"${same[@]}" straight.h5 same.h5 >cmp || { cat cmp; fail "the live run's record differs from the uninterrupted run's"; }
[ ! -e same.h5.lock ] && [ ! -e same.h5.ckpt.h5.lock ] || fail "lock files left after a run that ended"
echo "second run and live resume refused naming pid $live; the live run's record is whole"

# a stale lock: the process that held it was killed
"$bin/shearsim" "${opts[@]}" --output.file=k.h5 2>/dev/null &
pid=$!
wait_for_checkpoint k.h5.ckpt.h5
sleep 0.3
kill -9 "$pid"; wait "$pid" 2>/dev/null || true
[ -e k.h5.lock ] || fail "the killed run left no lock file (the test needs one)"
"$bin/shearsim" --resume k.h5.ckpt.h5 --output.progress_seconds=0 2>resume2.err || fail "resume after a kill: $(cat resume2.err)"
"${same[@]}" straight.h5 k.h5 >cmp2 || { cat cmp2; fail "the resumed record differs"; }
echo "the killed run's stale lock was taken by the resume; its record equals the uninterrupted one"
echo PASS
