// simulator/kernel/lanes.h -- eight doubles in one vector (contact::Lanes8: one AVX-512
// register, two AVX or four SSE registers elsewhere): loaded and stored whole, transposed
// (8 x 8), and split into or joined from 3-vectors (x y z of eight of them).
//
// The sphere pass keeps its sums in two of them, each half a pair record (pair_table.h):
// [F | D] and [t | F_T], and ends eight spheres at a time with lanes of spheres. Every lane
// operation is the same IEEE operation, on the same operands and in the same order, as
// Eigen's on a Vec3, so a sum done in lanes has the bits of the same sum done on Vec3
// (-ffp-contract=off: nothing is fused either way).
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

// Rows r[0..7] transposed in place (row f: field f of items 0..7 becomes item f's fields
// 0..7, and back).
__attribute__((always_inline)) inline void transpose8(Lanes8 r[8]) {
  Lanes8 u[8], v[8];
  for (int q = 0; q < 8; q += 2) {
    u[q] = __builtin_shuffle(r[q], r[q + 1], Mask8{0, 8, 2, 10, 4, 12, 6, 14});
    u[q + 1] = __builtin_shuffle(r[q], r[q + 1], Mask8{1, 9, 3, 11, 5, 13, 7, 15});
  }
  for (int q = 0; q < 8; q += 4)
    for (int s = 0; s < 2; ++s) {
      v[q + s] = __builtin_shuffle(u[q + s], u[q + s + 2], Mask8{0, 1, 8, 9, 4, 5, 12, 13});
      v[q + s + 2] = __builtin_shuffle(u[q + s], u[q + s + 2], Mask8{2, 3, 10, 11, 6, 7, 14, 15});
    }
  for (int s = 0; s < 4; ++s) {
    r[s] = __builtin_shuffle(v[s], v[s + 4], Mask8{0, 1, 2, 3, 8, 9, 10, 11});
    r[s + 4] = __builtin_shuffle(v[s], v[s + 4], Mask8{4, 5, 6, 7, 12, 13, 14, 15});
  }
}

// 24 doubles x0 y0 z0 x1 ... z7 into the lanes x, y, z, and back.
__attribute__((always_inline)) inline void deinterleave3(const double* p, Lanes8 c[3]) {
  const Lanes8 l0 = load8(p), l1 = load8(p + 8), l2 = load8(p + 16);
  c[0] = __builtin_shuffle(__builtin_shuffle(l0, l1, Mask8{0, 3, 6, 9, 12, 15, 0, 0}), l2,
                           Mask8{0, 1, 2, 3, 4, 5, 10, 13});
  c[1] = __builtin_shuffle(__builtin_shuffle(l0, l1, Mask8{1, 4, 7, 10, 13, 0, 0, 0}), l2,
                           Mask8{0, 1, 2, 3, 4, 8, 11, 14});
  c[2] = __builtin_shuffle(__builtin_shuffle(l0, l1, Mask8{2, 5, 8, 11, 14, 0, 0, 0}), l2,
                           Mask8{0, 1, 2, 3, 4, 9, 12, 15});
}
__attribute__((always_inline)) inline void interleave3(const Lanes8 c[3], double* p) {
  store8(p, __builtin_shuffle(__builtin_shuffle(c[0], c[1], Mask8{0, 8, 0, 1, 9, 0, 2, 10}), c[2],
                              Mask8{0, 1, 8, 3, 4, 9, 6, 7}));
  store8(p + 8, __builtin_shuffle(__builtin_shuffle(c[0], c[1], Mask8{0, 3, 11, 0, 4, 12, 0, 5}), c[2],
                                  Mask8{10, 1, 2, 11, 4, 5, 12, 7}));
  store8(p + 16, __builtin_shuffle(__builtin_shuffle(c[0], c[1], Mask8{13, 0, 6, 14, 0, 7, 15, 0}), c[2],
                                   Mask8{0, 13, 2, 3, 14, 5, 6, 15}));
}

}  // namespace sim
