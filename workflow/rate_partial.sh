#!/usr/bin/env bash
# workflow/rate_partial.sh -- the rate study's table and figure from the summaries committed so
# far: workflow/rate.yaml's points (data-samples/rate/points) and the U = 0.1 cm/s points of the
# same (phi, Sl) from workflow/paper-paths.yaml, into data-samples/rate/partial/.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$root/data-samples/rate/partial"
mkdir -p "$out"
files=()
for f in "$root"/data-samples/rate/points/*/summary.json; do [ -f "$f" ] && files+=("$f"); done
for pt in phi0.622_sh_sl0.1 phi0.622_sh_sl1 phi0.671_sh_sl0.01; do
  for f in "$root"/data-samples/paper-paths/u0.1/points/"${pt}"_u0.001_s*/summary.json; do [ -f "$f" ] && files+=("$f"); done
done
[ ${#files[@]} -gt 0 ] || { echo "rate_partial.sh: no summary committed yet" >&2; exit 1; }
/usr/bin/python3 "$root/workflow/scripts/plot_rate.py" "$out/rate.png" "$out/rate.csv" "${files[@]}"
echo "rate_partial.sh: ${#files[@]} runs -> $out/rate.png, rate.csv"
