#!/usr/bin/env bash
# The tiny grid through the Snakemake workflow, as a user runs it (README "Sweeps"):
#  1. a first run is killed (SIGKILL to Snakemake and its jobs) as soon as one shear run has
#     finished while another has written a periodic checkpoint and not finished;
#  2. the same command then finishes, with only the missing work redone: the preparations and
#     the runs that had finished are not run again, and the killed run continues from its
#     checkpoint (its log says so) instead of starting over;
#  3. the same command once more has nothing to do.
# Exits 77 (skipped) when snakemake is not installed.
#   test_tiny_grid.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
command -v snakemake >/dev/null || { echo "SKIPPED: snakemake is not installed (Debian package snakemake)"; exit 77; }
work="$(mktemp -d /tmp/shearsim_workflow.XXXXXX)"
trap 'rm -rf "$work"' EXIT
out="$work/out"
# longer runs than the tiny.yaml default, with checkpoints, so that the kill lands inside a run
cmd=(snakemake --snakefile "$src/workflow/Snakefile" --configfile "$src/workflow/tiny.yaml"
     --config outdir="$out" bin="$bin" strain=0.4 checkpoint_every=3000 --cores 2 --directory "$work")

setsid "${cmd[@]}" >"$work/first.log" 2>&1 &
pid=$!
mid_run() {  # a run with a checkpoint and without run.done
  for d in "$out"/runs/*/; do [ -f "$d/run.ckpt.h5" ] && [ ! -f "$d/run.done" ] && return 0; done
  return 1
}
settled_done() {  # a run.done at least 2 s old: Snakemake has recorded that job as finished
  local now; now=$(date +%s)
  for f in "$out"/runs/*/run.done; do
    [ -f "$f" ] && [ $((now - $(stat -c %Y "$f"))) -ge 2 ] && return 0
  done
  return 1
}
for _ in $(seq 1 2400); do
  settled_done && mid_run && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.05
done
kill -9 -- "-$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
compgen -G "$out/runs/*/run.ckpt.h5" >/dev/null || { echo "FAIL: no shear run reached a checkpoint"; cat "$work/first.log"; exit 1; }
[ -f "$out/diagram.csv" ] && { echo "FAIL: the first run finished before the kill"; exit 1; }
echo "killed with: $(ls "$out"/runs/*/run.ckpt.h5 | wc -l) shear runs checkpointed, $(ls "$out"/runs/*/run.done 2>/dev/null | wc -l) finished"

# what existed before the rerun, with modification times
stamp() { for f in "$@"; do [ -e "$f" ] && echo "$f $(stat -c %Y.%y "$f")"; done; return 0; }
before_prep="$(stamp "$out"/prepare/*/prepared.ckpt.h5)"
before_done="$(stamp "$out"/runs/*/run.done)"
killed=()
for d in "$out"/runs/*/; do [ -f "$d/run.ckpt.h5" ] && [ ! -f "$d/run.done" ] && killed+=("$d"); done
[ ${#killed[@]} -ge 1 ] || { echo "FAIL: no run was killed in the middle"; exit 1; }
[ -n "$before_done" ] || { echo "FAIL: no run had finished at the kill"; exit 1; }

snakemake --snakefile "$src/workflow/Snakefile" --unlock --configfile "$src/workflow/tiny.yaml" \
  --config outdir="$out" bin="$bin" --directory "$work" >/dev/null 2>&1 || true
# --rerun-incomplete as the README says: a job killed between its last command and Snakemake's
# record of it leaves its output marked incomplete (this run's own timing avoids that case)
"${cmd[@]}" --rerun-incomplete >"$work/second.log" 2>&1 || { echo "FAIL: the rerun failed"; tail -40 "$work/second.log"; exit 1; }
[ -s "$out/diagram.csv" ] && [ -s "$out/diagram.png" ] || { echo "FAIL: no diagram after the rerun"; exit 1; }
[ "$(stamp "$out"/prepare/*/prepared.ckpt.h5 | grep -c .)" -eq 2 ] || { echo "FAIL: preparations missing"; exit 1; }
# the preparations and the finished runs were not redone
[ -z "$before_prep" ] || diff <(echo "$before_prep") <(stamp $(echo "$before_prep" | cut -d' ' -f1)) \
  || { echo "FAIL: a finished preparation was redone"; exit 1; }
[ -z "$before_done" ] || diff <(echo "$before_done") <(stamp $(echo "$before_done" | cut -d' ' -f1)) \
  || { echo "FAIL: a finished shear run was redone"; exit 1; }
for d in "${killed[@]}"; do
  grep -q "^\[workflow\] resuming from" "$d/log.txt" || { echo "FAIL: $d started over instead of resuming"; exit 1; }
done
echo "rerun: ${#killed[@]} killed run(s) resumed from their checkpoints; $(echo "$before_done" | grep -c . || true) finished run(s) and the preparations kept"
rows=$(grep -v '^#' "$out/diagram.csv" | tail -n +2 | grep -c .)
[ "$rows" -eq 4 ] || { echo "FAIL: diagram.csv has $rows grid points, expected 4"; cat "$out/diagram.csv"; exit 1; }

"${cmd[@]}" >"$work/third.log" 2>&1
grep -q "Nothing to be done" "$work/third.log" || { echo "FAIL: the third run had work to do"; cat "$work/third.log"; exit 1; }
echo "third run: nothing to be done"
echo "PASS"
