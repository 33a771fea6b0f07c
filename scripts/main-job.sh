#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the demo scene end to end:
# simulate (simulator/scenes/demo.ini, about 20 s), detect and catalog the quakes, export every
# event for OVITO, and plot. Usage: scripts/main-job.sh [output-dir]   (default: out/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-deps.sh"
out="$(mkdir -p "${1:-$root/out}" && cd "${1:-$root/out}" && pwd)"
bin="$root/build/bin"
record="$out/demo.h5"
rm -f "$record" "$record.ckpt.h5"

echo "main-job: [1/5] simulating simulator/scenes/demo.ini -> $record" >&2
"$bin/shearsim" --config "$root/simulator/scenes/demo.ini" --output.file="$record"

echo "main-job: [2/5] detecting and cataloguing quakes" >&2
"$bin/quakes" summary --json "$record" > "$out/summary.json"
"$bin/quakes" catalog "$record" -o "$out/catalog.h5" --csv "$out/catalog.csv"
"$bin/quakes" increments "$record" --series "$out/increments.csv" --cdf "$out/cdf.csv" -o "$out/increments.json"
"$bin/quakes" spectrum "$record" -o "$out/spectrum.csv"
"$bin/quakes" stats "$record" -o "$out/stats.json"

echo "main-job: [3/5] exporting every event for OVITO" >&2
"$bin/quakes" export "$record" --all -o "$out/export"

echo "main-job: [4/5] plotting" >&2
/usr/bin/python3 "$root/scripts/plot_quakes.py" "$record" "$out" >&2

echo "main-job: [5/5] done" >&2
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
s = json.loads(open(out + "/summary.json").readline())
print("events: %d (Type-I %d, Type-II %d); regime: %s" % (s["n_events"], s["n_type1"], s["n_type2"], s["regime"]))
print("C(drho_EE, dn_C) = %.3f; CDF of drho_EE/mean at 0 = %.3f; time with drho_EE/mean < -0.1: %.2f %%"
      % (s["corr_drho_dn"], s["cdf_drho_at_zero"], 100 * s["frac_drho_below_minus_0p1"]))
print("mean n_C = %.3f, mean rho_EE = %.4g Pa, largest inertia number %.2g" % (s["mean_nC"], s["mean_rhoEE"], s["max_inertia_number"]))
print("record      %s/demo.h5 (h5ls -r to list; formats/SCHEMA.md)" % out)
print("catalog     %s/catalog.h5 and catalog.csv" % out)
print("analysis    %s/summary.json increments.json stats.json spectrum.csv cdf.csv increments.csv" % out)
print("OVITO files %s/export/ (README.txt there says how to open them)" % out)
print("plots       %s/plots/*.png" % out)
PY
