#!/usr/bin/env bash
# The portable pair pass must be vector code for every contact law: GCC's own report
# (-fopt-info-vec-optimized) on the pair loop of each law's pair pass (its x86-64-v4 variant,
# which also does the last (n mod 8) pairs of the AVX-512 form), compiled with the project's
# floating-point flags. The same loop is what runs on CPUs without AVX-512 (its x86-64-v3 or
# portable variant). Until this check existed, the frictional
# laws' pair pass had silently stayed scalar (two pointer arguments kept GCC from vectorising
# it), at twice the run time. A build property, not a timing: it reads the compiler's report.
# (The form for alpha = 1, the paper's; with another alpha the law calls pow(), which GCC does
# not vectorise.)
#   tests/house/pair_pass_vectorises.sh <source dir> [c++ compiler] [Eigen include dir]
set -u
src="${1:?source dir}"
cxx="${2:-g++}"
eigen="${3:-/usr/include/eigen3}"
macros=$("$cxx" -dM -E -x c++ /dev/null 2>/dev/null)
if ! grep -q "__GNUC__" <<<"$macros" || grep -q "__clang__" <<<"$macros"; then
  echo "SKIP: needs GCC (its vectoriser's report); $cxx is not GCC"
  exit 77
fi
header="$src/simulator/kernel/fast_forces.h"
# the pair loop's line: the first per-pair loop of the header
line=$(grep -n "for (std::size_t k = k0; k < k1; ++k)" "$header" | head -1 | cut -d: -f1)
[ -n "$line" ] || { echo "FAIL: pair loop not found in $header"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
flags=(-std=c++20 -O3 -DNDEBUG -ffp-contract=off -fno-math-errno -fno-trapping-math -Wno-psabi -I"$src" -isystem "$eigen")
# The laws of this build, from the one list of them (contact/scenes.h: Laws).
cat > "$tmp/names.cpp" <<'CPP'
#include <cstdio>
#include "simulator/contact/scenes.h"
int main() { std::printf("%s\n", sim::contact::Laws::names(" ").c_str()); }
CPP
"$cxx" "${flags[@]}" "$tmp/names.cpp" -o "$tmp/names" || { echo "FAIL: cannot list the laws"; exit 1; }
read -r -a laws <<<"$("$tmp/names")"
fail=0
for i in "${!laws[@]}"; do
  cat > "$tmp/t.cpp" <<CPP
#include <tuple>
#include "simulator/kernel/fast_forces.h"
#include "simulator/contact/scenes.h"
namespace sim {
template <class List> struct Nth;
template <class... F> struct Nth<contact::LawList<F...>> { using T = std::tuple_element_t<$i, std::tuple<F...>>; };
using L = contact::HertzLaw<Nth<contact::Laws>::T>;
template void pair_pass<false, L>(const L&, const Particles&, VerletList&, PairTable&, double, std::size_t,
                                  std::size_t);
}
CPP
  report=$("$cxx" "${flags[@]}" -c "$tmp/t.cpp" -o "$tmp/t.o" -fopt-info-vec-optimized 2>&1)
  if ! grep -q "fast_forces.h:$line:[0-9]*: optimized: loop vectorized using 64 byte vectors" <<<"$report"; then
    echo "FAIL: ${laws[$i]}: the pair loop (fast_forces.h:$line) is not vectorised with 64-byte vectors"
    "$cxx" "${flags[@]}" -c "$tmp/t.cpp" -o "$tmp/t.o" -fopt-info-vec-missed 2>&1 | grep "fast_forces.h:$line:" | head -3
    fail=1
  else
    echo "ok: ${laws[$i]}: pair loop vectorised (fast_forces.h:$line)"
  fi
done
exit $fail
