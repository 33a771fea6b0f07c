#!/usr/bin/env bash
# A file size limit (ulimit -f) under a run's record: the write fails with EFBIG and the run
# stops with the file error's exit code 3 and one line naming the record and "File too large",
# not SIGXFSZ (exit 153, no message); its checkpoint stays whole and resumes once the limit
# is lifted (the record, cut in the middle of an extension, is extended to its recorded end
# first) to the record of an uninterrupted run.   file_size_limit.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
rc=0
(ulimit -f 2000; exec "$bin/shearsim" --config "$src/simulator/scenes/tiny.ini" --protocol.strain_target=0.1 \
   --output.file=u.h5 --output.snapshot_every=500 --output.checkpoint_every=2000 --output.progress_seconds=0) \
   2>err || rc=$?
[ "$rc" -eq 3 ] || { echo "FAIL: exit code $rc under ulimit -f (153 is SIGXFSZ): $(tail -2 err)"; exit 1; }
[ "$(grep -c . err)" -eq 1 ] || { echo "FAIL: more than one line on stderr:"; cat err; exit 1; }
grep -q "u.h5" err && grep -q "File too large" err || { echo "FAIL: the message does not name the record and the cause: $(cat err)"; exit 1; }
"$bin/shearsim" --resume u.h5.ckpt.h5 2>resume.err || { echo "FAIL: the checkpoint does not resume: $(cat resume.err)"; exit 1; }
"$bin/shearsim" --config "$src/simulator/scenes/tiny.ini" --protocol.strain_target=0.1 --output.file=straight.h5 \
  --output.snapshot_every=500 --output.checkpoint_every=2000 --output.progress_seconds=0 2>/dev/null
/usr/bin/python3 "$src/tests/tools/same_record.py" straight.h5 u.h5 --only /observables --only /particles --only /contacts \
  || { echo "FAIL: the resumed record differs from the uninterrupted run's"; exit 1; }
echo "ulimit -f: exit 3, one line: $(cut -c1-120 err)"
echo PASS
