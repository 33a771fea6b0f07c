#!/usr/bin/env bash
# A campaign that outlives a session (README "Campaigns"): the tiny grid with two seeds and a
# products folder. Half the grid is finished (target seed1: every point's first seed); then
# everything but the committed products is deleted (records, checkpoints, preparations,
# Snakemake's .snakemake), as on a fresh clone; the rerun runs only the other half (seed 2),
# leaves the committed products untouched, and makes the table from all eight summaries.
# Exits 77 (skipped) when snakemake is not installed.
#   test_campaign_resume.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
command -v snakemake >/dev/null || { echo "SKIPPED: snakemake is not installed (Debian package snakemake)"; exit 77; }
work="$(mktemp -d /tmp/shearsim_campaign.XXXXXX)"
trap 'rm -rf "$work"' EXIT
out="$work/out"
prod="$work/products"
campaign=("$src/workflow/campaign.sh" "$src/workflow/tiny.yaml")
opts=(--directory "$work" --config outdir="$out" products="$prod" bin="$bin" "seeds=[1,2]")
fail() { echo "FAIL: $*"; exit 1; }

# half the grid: seed 1 of the four points
snakemake --snakefile "$src/workflow/Snakefile" --configfile "$src/workflow/tiny.yaml" --rerun-triggers mtime \
  --directory "$work" --config outdir="$out" products="$prod" bin="$bin" "seeds=[1,2]" --cores 2 seed1 \
  >"$work/first.log" 2>&1 || { tail -30 "$work/first.log"; fail "the first half failed"; }
n1=$(ls -d "$prod"/points/*_s1 | wc -l)
[ "$n1" -eq 4 ] || fail "seed 1 made $n1 points' products, expected 4"
compgen -G "$prod/points/*_s2" >/dev/null && fail "seed 2 ran in the first half"
for d in "$prod"/points/*_s1; do
  for f in summary.json increments.json increments.csv cdf.csv catalog.csv run.ini run_info.json; do
    [ -s "$d/$f" ] || fail "$d/$f missing or empty"
  done
done
before="$(cd "$prod/points" && find . -type f -printf '%p %T@\n' | sort)"
sums_before="$(cd "$prod/points" && find . -type f -exec sha256sum {} + | sort)"

# a fresh clone: only the committed products remain (and they are writable, as git leaves them)
rm -rf "$out" "$work/.snakemake"
chmod -R u+w "$prod"
"${campaign[@]}" status "${opts[@]}" >"$work/status0.log" 2>&1 || { cat "$work/status0.log"; fail "status failed"; }
grep -q "8 points, 4 done (committed), 0 started, 4 not started" "$work/status0.log" \
  || { cat "$work/status0.log"; fail "status does not count 4 of 8 done"; }

"${campaign[@]}" "${opts[@]}" >"$work/second.log" 2>&1 || { tail -40 "$work/second.log"; fail "the rerun failed"; }
shear_jobs=$(grep -cE "^rule shear:" "$work/second.log" || true)
prep_jobs=$(grep -cE "^rule prepare:" "$work/second.log" || true)
[ "$shear_jobs" -eq 4 ] || fail "the rerun ran $shear_jobs shear jobs, expected 4 (seed 2 only)"
[ "$prep_jobs" -eq 2 ] || fail "the rerun ran $prep_jobs preparations, expected 2 (seed 2's)"
ran=$(ls "$out/runs" | sort | tr '\n' ' ')
for p in $ran; do case "$p" in *_s2) ;; *) fail "the rerun ran $p, which was committed";; esac; done
[ "$(ls "$out/runs" | wc -l)" -eq 4 ] || fail "runs made in the rerun: $ran"
after="$(cd "$prod/points" && find . -path './*_s1/*' -type f -printf '%p %T@\n' | sort)"
[ "$before" = "$after" ] || fail "committed products were rewritten"$'\n'"$before"$'\n'"$after"
sums_after="$(cd "$prod/points" && find . -path './*_s1/*' -type f -exec sha256sum {} + | sort)"
[ "$sums_before" = "$sums_after" ] || fail "committed products changed"
grep -q "^# summaries: 8, grid points: 4" "$prod/diagram.csv" || { head -3 "$prod/diagram.csv"; fail "the table is not made of 8 summaries in 4 points"; }
rows=$(grep -v '^#' "$prod/diagram.csv" | tail -n +2 | awk -F, '$7 == 2' | wc -l)
[ "$rows" -eq 4 ] || fail "$rows of 4 table rows combine two seeds"
"${campaign[@]}" status "${opts[@]}" >"$work/status.log" 2>&1 || { cat "$work/status.log"; fail "status after the rerun"; }
grep -q "8 points, 8 done" "$work/status.log" || { cat "$work/status.log"; fail "status after the rerun"; }
echo "first half: 4 points; rerun: $shear_jobs shear jobs and $prep_jobs preparations (seed 2), committed products unchanged; table of 8 summaries"
echo "PASS"
