// simulator/kernel/lanes.h -- a 3-vector in four lanes, for the sphere pass's sums.
//
// GCC's vector extension (32 bytes: one AVX register, two SSE registers in a portable
// build). Lanes 0-2 hold x y z, lane 3 is kept at exactly 0. Every lane operation is the
// same IEEE operation, on the same operands and in the same order, as Eigen's on a Vec3, so
// a sum done in lanes has the bits of the same sum done on Vec3 (-ffp-contract=off: nothing
// is fused either way).
#pragma once

#include <cstring>

#include "simulator/core/state.h"


namespace sim {

typedef double Lane4 __attribute__((vector_size(32)));
typedef long long LaneIdx4 __attribute__((vector_size(32)));

__attribute__((always_inline)) inline Lane4 load_lanes(const double* p) {
  Lane4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// lanes a[i0] a[i1] a[i2] and 0 (indices 0-3 into a)
template <long long i0, long long i1, long long i2>
__attribute__((always_inline)) inline Lane4 pick3(Lane4 a) {
  const Lane4 zero = {0.0, 0.0, 0.0, 0.0};
  return __builtin_shuffle(a, zero, LaneIdx4{i0, i1, i2, 4});
}

// a[i] in every lane
template <long long i>
__attribute__((always_inline)) inline Lane4 broadcast(Lane4 a) {
  return __builtin_shuffle(a, LaneIdx4{i, i, i, i});
}

// a x b (lane 3 stays 0 when it is 0 in a and b), as Eigen's cross: the same products and
// differences, lane by lane
__attribute__((always_inline)) inline Lane4 cross_lanes(Lane4 a, Lane4 b) {
  const Lane4 a_yzx = __builtin_shuffle(a, LaneIdx4{1, 2, 0, 3}), a_zxy = __builtin_shuffle(a, LaneIdx4{2, 0, 1, 3});
  const Lane4 b_yzx = __builtin_shuffle(b, LaneIdx4{1, 2, 0, 3}), b_zxy = __builtin_shuffle(b, LaneIdx4{2, 0, 1, 3});
  return a_yzx * b_zxy - a_zxy * b_yzx;
}

__attribute__((always_inline)) inline Vec3 to_vec3(Lane4 a) { return Vec3(a[0], a[1], a[2]); }

}  // namespace sim

