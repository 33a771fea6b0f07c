// simulator/contact/lane_math.h -- what the contact laws' branch-free forms need besides
// + - * / and comparisons, for one double and for eight.
//
// The laws' `_lanes` forms (contact_law.h, cundall_strack.h, friction.h) are templates on the
// value type T: double, which the portable pair pass's loop runs and GCC vectorises, or
// Lanes8, eight pairs in one vector (GCC's vector extension: one AVX-512 register), which the
// AVX-512 pair pass runs (kernel/pair_lanes.h). A comparison gives bool for double and Mask8
// (-1 or 0 in each lane) for Lanes8; select() picks by it. Every lane operation is the IEEE
// operation the double form does, so both give the same bits (-ffp-contract=off: nothing is
// fused). The loops over lanes below become one vector instruction where the target has it
// (vsqrtpd, vandpd), compiled with -fno-math-errno.
//
// GCC 12 and 512-bit masks: a mask that is negated, combined with another (&, nested
// selects) or handed out of the function that made it is built lane by lane, with a compare
// and a branch per lane (seen in the assembly; once an internal compiler error). So the laws
// use a mask only in selects next to its comparison, and hand results out as numbers (1 or 0).
#pragma once

#include <cmath>
#include <cstring>

namespace sim::contact {

typedef double Lanes8 __attribute__((vector_size(64)));
typedef decltype(Lanes8{} < Lanes8{}) Mask8;  // a comparison's result: -1 or 0 per lane

inline double lane_sqrt(double x) { return std::sqrt(x); }
__attribute__((always_inline)) inline Lanes8 lane_sqrt(Lanes8 x) {
  Lanes8 r;
  for (int l = 0; l < 8; ++l) r[l] = std::sqrt(x[l]);
  return r;
}
inline double lane_abs(double x) { return std::abs(x); }
__attribute__((always_inline)) inline Lanes8 lane_abs(Lanes8 x) {
  Lanes8 r;
  for (int l = 0; l < 8; ++l) r[l] = std::abs(x[l]);
  return r;
}
// b^e lane by lane (no vector pow: eight calls of the same std::pow)
inline double lane_pow(double b, double e) { return std::pow(b, e); }
__attribute__((always_inline)) inline Lanes8 lane_pow(Lanes8 b, double e) {
  Lanes8 r;
  for (int l = 0; l < 8; ++l) r[l] = std::pow(b[l], e);
  return r;
}

inline double select(bool m, double a, double b) { return m ? a : b; }
// by the bits (m is -1 or 0 in each lane): GCC 12 turns m ? a : b, for a mask passed in as a
// value, into a branch a lane; this form becomes one masked move
__attribute__((always_inline)) inline Lanes8 select(Mask8 m, Lanes8 a, Lanes8 b) {
  return (Lanes8)(((Mask8)a & m) | ((Mask8)b & ~m));
}

// false only when no lane of m is set. For one double it is always true: the portable loop
// over pairs then keeps no branch (GCC vectorises it), and skips nothing.
inline bool may_any(bool) { return true; }
// (halves OR-ed together down to two lanes: of the loop over all eight lanes GCC made as many
// lane extractions and scalar ORs)
__attribute__((always_inline)) inline bool may_any(Mask8 m) {
  typedef long long Half __attribute__((vector_size(32)));
  typedef long long Quarter __attribute__((vector_size(16)));
  Half lo, hi;
  std::memcpy(&lo, &m, sizeof lo);
  std::memcpy(&hi, reinterpret_cast<const char*>(&m) + sizeof lo, sizeof hi);
  const Half h = lo | hi;
  Quarter a, b;
  std::memcpy(&a, &h, sizeof a);
  std::memcpy(&b, reinterpret_cast<const char*>(&h) + sizeof a, sizeof b);
  const Quarter q = a | b;
  return (q[0] | q[1]) != 0;
}

// c in every lane
template <class T>
T splat(double c);
template <>
inline double splat<double>(double c) {
  return c;
}
template <>
__attribute__((always_inline)) inline Lanes8 splat<Lanes8>(double c) {
  return Lanes8{c, c, c, c, c, c, c, c};
}

}  // namespace sim::contact
