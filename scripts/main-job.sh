#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the default scene end to end.
# Usage: scripts/main-job.sh [output-dir]   (default: out/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/ensure-deps.sh"
out="${1:-$root/out}"
mkdir -p "$out"
scene="$root/simulator/scenes/tiny.ini"
echo "main-job: simulating $scene -> $out/tiny.h5" >&2
"$root/build/bin/shearsim" --config "$scene" --output.file="$out/tiny.h5" --output.progress_seconds=5
echo "main-job: record written to $out/tiny.h5 (h5ls -r $out/tiny.h5 lists it)" >&2
