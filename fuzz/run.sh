#!/usr/bin/env bash
# fuzz/run.sh TARGET SECONDS [libFuzzer options...]
#
# Builds TARGET (fuzz_ini, fuzz_lammps_data, fuzz_extxyz, fuzz_record, fuzz_record_raw) in
# build-fuzz/ if needed, seeds its working corpus fuzz/corpus-work/TARGET/ from the
# repository on first use, and fuzzes for SECONDS of CPU time in one process. Crash, leak,
# timeout and out-of-memory inputs go to fuzz/crashes/TARGET/. Both folders are gitignored.
# Reproduce a crash: build-fuzz/fuzz/TARGET fuzz/crashes/TARGET/crash-...
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 TARGET SECONDS [libFuzzer options...]" >&2
  exit 2
fi
target=$1
seconds=$2
shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
build=${FUZZ_BUILD_DIR:-$root/build-fuzz}
seeds=$root/fuzz/seeds
corpus=$root/fuzz/corpus-work/$target
crashes=$root/fuzz/crashes/$target

if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang -DSHEARSIM_FUZZ=ON
fi
nice -n 19 cmake --build "$build" --target "$target" -j1

# Copies of repository files; an extended XYZ frame is cut to its first 4 atoms (the
# samples hold hundreds, which only slow every execution down).
seed_extxyz_head() {
  awk 'NR == 1 { n = $1 < 4 ? $1 : 4; print n; next } NR <= n + 2 { print }' "$1" > "$2"
}
if [ ! -d "$corpus" ] || [ -z "$(ls -A "$corpus")" ]; then
  mkdir -p "$corpus"
  case $target in
    fuzz_ini)
      cp "$root"/simulator/scenes/*.ini "$seeds"/ini/* "$corpus"/ ;;
    fuzz_lammps_data)
      cp "$seeds"/lammps_data/* "$corpus"/
      find "$root/data-samples" "$root/tests" "$root/bench" -name '*.data' -size -300k -exec cp {} "$corpus"/ \; ;;
    fuzz_extxyz)
      cp "$seeds"/extxyz/* "$corpus"/
      find "$root/data-samples" "$root/tests" \( -name '*.xyz' -o -name '*.extxyz' \) -print0 |
        while IFS= read -r -d '' f; do seed_extxyz_head "$f" "$corpus/$(basename "$f")"; done ;;
    fuzz_record)
      # Edit scripts: empty (the valid record as it is) and a few byte strings.
      : > "$corpus"/unedited
      printf '\x01\x02\x03\x04\x05\x06\x07\x08' > "$corpus"/eight
      head -c 64 /dev/zero | tr '\0' '\377' > "$corpus"/ones ;;
    fuzz_record_raw)
      # The structured target's valid base record, and the small HDF5 files of data-samples.
      nice -n 19 cmake --build "$build" --target fuzz_record -j1
      : > "$corpus/empty"
      FUZZ_RECORD_BASE_OUT="$corpus/base_record.h5" "$build"/fuzz/fuzz_record "$corpus/empty" > /dev/null 2>&1
      rm "$corpus/empty"
      find "$root/data-samples" -name '*.h5' -size -300k -exec cp {} "$corpus"/ \; ;;
    *) echo "unknown target $target" >&2; exit 2 ;;
  esac
fi
dict=()
case $target in
  fuzz_ini) dict=(-dict="$root/fuzz/dict/ini.dict") ;;
  fuzz_lammps_data) dict=(-dict="$root/fuzz/dict/lammps_data.dict") ;;
  fuzz_extxyz) dict=(-dict="$root/fuzz/dict/extxyz.dict") ;;
esac
mkdir -p "$crashes"
# -max_total_time counts wall time; at nice 19 on a shared machine CPU time may be less.
exec nice -n 19 "$build/fuzz/$target" -max_total_time="$seconds" -artifact_prefix="$crashes/" \
  -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 ${dict[@]+"${dict[@]}"} "$@" "$corpus"
