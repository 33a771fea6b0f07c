// simulator/kernel/lanes.h -- eight doubles in one vector (contact::Lanes8: one AVX-512
// register, two AVX or four SSE registers elsewhere), loaded and stored whole.
//
// The sphere pass keeps its sums in two of them, each half a pair record (pair_table.h):
// [F | D] and [t | F_T]. Every lane operation is the same IEEE operation, on the same operands
// and in the same order, as Eigen's on a Vec3, so a sum done in lanes has the bits of the same
// sum done on Vec3 (-ffp-contract=off: nothing is fused either way).
#pragma once

#include <cstring>

#include "simulator/contact/lane_math.h"

namespace sim {

using contact::Lanes8;
using contact::Mask8;

__attribute__((always_inline)) inline Lanes8 load8(const double* p) {
  Lanes8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
__attribute__((always_inline)) inline void store8(double* p, Lanes8 v) { std::memcpy(p, &v, sizeof v); }

}  // namespace sim
