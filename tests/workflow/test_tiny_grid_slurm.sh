#!/usr/bin/env bash
# The tiny grid through `snakemake --slurm` against a real single-node Slurm cluster started on
# this machine (workflow/slurm/local_cluster.sh: its own munged, slurmctld and slurmd, stopped
# by their pids afterwards). Passes when every job ran as a Slurm job (sbatch) and completed,
# the diagram has its four points, and the same command again has nothing to do. Exits 77
# (skipped, with the reason) when snakemake or Slurm is missing or the daemons cannot start.
#   test_tiny_grid_slurm.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
command -v snakemake >/dev/null || { echo "SKIPPED: snakemake is not installed (Debian package snakemake)"; exit 77; }
command -v slurmctld >/dev/null || { echo "SKIPPED: Slurm is not installed (Debian packages slurm-wlm, munge)"; exit 77; }
work="$(mktemp -d /tmp/shearsim_slurm.XXXXXX)"
chmod 755 "$work"  # munged needs its socket directory reachable by others
trap 'rm -rf "$work"' EXIT
out="$work/out"
smk=(snakemake --snakefile "$src/workflow/Snakefile" --configfile "$src/workflow/tiny.yaml"
     --config outdir="$out" bin="$bin" --directory "$work" --slurm --jobs 4
     --default-resources slurm_partition=debug --max-status-checks-per-second 1)
set +e
"$src/workflow/slurm/local_cluster.sh" run "$work/cluster" -- bash -c '
  set -e
  "$@" > "'"$work"'/first.log" 2>&1 || { tail -40 "'"$work"'/first.log"; exit 1; }
  "$@" > "'"$work"'/second.log" 2>&1
  grep -q "Nothing to be done" "'"$work"'/second.log" || { echo "FAIL: the second run had work to do"; exit 1; }
  sinfo
' _ "${smk[@]}" 2> "$work/cluster.log"
rc=$?
set -e
cat "$work/cluster.log" >&2
[ "$rc" -eq 77 ] && { echo "SKIPPED: the local Slurm cluster could not start (see above)"; exit 77; }
[ "$rc" -eq 0 ] || { echo "FAIL: status $rc"; exit 1; }
jobs=$(grep -c "has been submitted with SLURM jobid" "$work/first.log" || true)
completed=$(grep -cE "^\s+[0-9]+\s+COMPLETED" "$work/cluster.log" || true)
echo "Slurm jobs submitted: $jobs, completed per the job records: $completed"
grep "has been submitted with SLURM jobid" "$work/first.log" | sed 's/ (log.*//'
# prepare (2), shear (4), analyse (4), aggregate (1): every rule but `all` is a Slurm job
[ "$jobs" -eq 11 ] || { echo "FAIL: expected 11 Slurm jobs"; exit 1; }
[ "$completed" -eq 11 ] || { echo "FAIL: expected 11 COMPLETED job records"; exit 1; }
rows=$(grep -v '^#' "$out/diagram.csv" | tail -n +2 | grep -c .)
[ "$rows" -eq 4 ] || { echo "FAIL: diagram.csv has $rows grid points, expected 4"; exit 1; }
echo "PASS"
