#!/usr/bin/env bash
# workflow/campaign.sh CONFIG [status] [snakemake options...] -- a campaign that outlives a
# session. With a config that names `products` (a committed folder), runs the grid one seed at
# a time (every point's seed 1, then seed 2, ...) at low priority on the cores given
# (default 1), so that a campaign cut short still covers the whole grid; committed points are
# done and never rerun; a point cut short resumes from its checkpoint where it still exists.
#   workflow/campaign.sh workflow/paper-paths.yaml            # run what is left
#   workflow/campaign.sh workflow/paper-paths.yaml status     # points done / left, core-hours
#   workflow/campaign.sh workflow/paper-paths.yaml partial    # table and pictures of the points done so far
#   CORES=2 workflow/campaign.sh workflow/paper-paths.yaml    # two runs at a time
# Commit the products after each point (git add <products>/points; git commit).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
config="${1:?usage: campaign.sh CONFIG [status] [snakemake options...]}"
shift
sm=(snakemake --snakefile "$root/workflow/Snakefile" --configfile "$config" --rerun-triggers mtime)
if [ "${1:-}" = status ] || [ "${1:-}" = partial ]; then
  what="$1"
  shift
  exec "${sm[@]}" --quiet all --cores 1 --nolock "$what" "$@"
fi
seeds=$("${sm[@]}" --list "$@" 2>/dev/null | grep -E '^seed[0-9]+$' | sort -V || true)
[ -n "$seeds" ] || { echo "campaign.sh: $config names no products (the key 'products'), nothing to run" >&2; exit 2; }
# A round that fails (one run's error) does not stop the next: --keep-going runs the rest,
# and the failed point is tried again by the next call of this script.
failed=0
for target in $seeds; do
  echo "[campaign] $(date -u +%FT%TZ) $target" >&2
  nice -n 10 "${sm[@]}" --cores "${CORES:-1}" --keep-going --rerun-incomplete "$target" "$@" ||
    { failed=1; echo "[campaign] $target ended with errors; going on" >&2; }
done
nice -n 10 "${sm[@]}" --cores 1 --rerun-incomplete all "$@" || failed=1
exit "$failed"
