#!/usr/bin/env bash
# tests/tools/same_record.py, the comparison the resume tests trust: two runs of the tiny scene
# compare equal; a copy with one sample row more, one snapshot more, or one value changed
# does not.   same_record_sees_rows.sh BUILD_BIN_DIR SOURCE_DIR
set -euo pipefail
bin="$1"
src="$2"
/usr/bin/python3 -c "import h5py" 2>/dev/null || { echo "SKIPPED: needs Debian's python3-h5py"; exit 77; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
same=(/usr/bin/python3 "$src/tests/tools/same_record.py")
skip=(--skip-attr config_text --skip-param run/run_id --skip-param output/file --skip-param output/checkpoint)
for r in a b; do
  "$bin/shearsim" --config "$src/simulator/scenes/tiny.ini" --output.file="$work/$r.h5" --output.progress_seconds=0 2>/dev/null
done
"${same[@]}" "$work/a.h5" "$work/b.h5" "${skip[@]}" || { echo "FAIL: two runs of one scene differ"; exit 1; }
edit() {  # $1: name, $2: python acting on f
  cp "$work/b.h5" "$work/$1.h5"
  /usr/bin/python3 -c "import h5py, sys
with h5py.File(sys.argv[1], 'r+') as f:
$2" "$work/$1.h5"
  if "${same[@]}" "$work/a.h5" "$work/$1.h5" "${skip[@]}" > "$work/$1.out"; then
    echo "FAIL: same_record.py finds no difference after: $1"; exit 1
  fi
  echo "$1: $(sed -n 2p "$work/$1.out")"
}
edit sample_row_more "    d = f['observables/n_C/value']; n = d.shape[0]; d.resize((n + 1,)); d[n] = d[n - 1]"
edit snapshot_more "    d = f['particles/all/position/value']; n = d.shape[0]; d.resize((n + 1,) + d.shape[1:]); d[n] = d[n - 1]"
edit one_value "    d = f['observables/rho_EE/value']; d[3] = d[3] * (1 + 2**-52)"
if h5diff -d 0 "$work/a.h5" "$work/sample_row_more.h5" /observables/n_C/value /observables/n_C/value >/dev/null 2>&1; then
  echo "(h5diff -d 0 exits 0 on the record with a row more, which is why the tests no longer use it)"
fi
echo PASS
