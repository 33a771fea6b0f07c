// simulator/kernel/pair_lanes.h -- the AVX-512 pair pass: eight pairs at a time in one vector
// per quantity (contact::Lanes8), with the pairs' results transposed in registers into whole
// 64-byte record rows.
//
// The portable pair pass (pair_loop in fast_forces.h) is a loop GCC vectorises by itself; GCC
// then builds every sphere value from scalar loads and writes each pair's 8 or 16 record
// values with one scalar store each. Here the same pair_math runs on lanes of eight
// consecutive pairs. Each sphere's position, velocity and spin is loaded whole and the eight
// are transposed into lanes (load_vec3x8); the record values are transposed back (8 x 8
// transposes of shuffles) and stored as whole rows; the histories, which lie three doubles a
// pair, are (de)interleaved with two shuffles a component. The same operations in the same
// order as the portable pass: the same bits (tested: FastKernel.EveryInstructionSetGivesTheSameBits).
//
// pair_loop_lanes is compiled for x86-64-v4 (its target attribute, or the build's own target
// when that has AVX-512), so GCC's vector code for Lanes8 in it and in what it inlines is
// AVX-512; fast_forces.h calls it where the CPU has it.
#pragma once

// GCC on x86-64 only (vector extension, target attribute); elsewhere the portable pass runs.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SHEARSIM_KERNEL_LANES 1

#include <algorithm>
#include <cstdint>
#include <cstring>

#include <immintrin.h>

#include "simulator/contact/lane_math.h"
#include "simulator/kernel/lanes.h"
#include "simulator/kernel/pair_math.h"
#include "simulator/kernel/pair_table.h"

// For x86-64-v4 unless the build's own target has AVX-512 already: in a -march=native build the
// attribute would take instructions away (the intrinsics would then fail to inline).
#ifdef __AVX512F__
#define SHEARSIM_LANES_TARGET
#else
#define SHEARSIM_LANES_TARGET __attribute__((target("arch=x86-64-v4")))
#endif

namespace sim {

// The 3-vectors v[s[0]] .. v[s[7]] of an array of them (x y z, 24 bytes each) as three lanes
// x, y, z: each loaded whole (a masked load of 3 doubles, which never reads past the array),
// then transposed with 11 shuffles. Measured (bench_paper, AMD EPYC with AVX-512): a CH step
// took 0.62 of the reference kernel's time this way, 0.73 with AVX-512 gathers (vgatherdpd).
__attribute__((always_inline)) SHEARSIM_LANES_TARGET inline void load_vec3x8(const double* v,
                                                                                const std::uint32_t* s,
                                                                                Lanes8& x, Lanes8& y, Lanes8& z) {
  typedef double D4 __attribute__((vector_size(32)));
  Lanes8 q[4];
  for (int l = 0; l < 4; ++l) {
    const D4 lo = (D4)_mm256_maskz_loadu_pd(0x7, v + 3 * static_cast<std::size_t>(s[l]));
    const D4 hi = (D4)_mm256_maskz_loadu_pd(0x7, v + 3 * static_cast<std::size_t>(s[l + 4]));
    q[l] = __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);  // [v_l | v_l+4]
  }
  // x0 x1 z0 z1 | x4 x5 z4 z5,  y0 y1 0 0 | y4 y5 0 0,  and the same for 2 3 | 6 7
  const Lanes8 t0 = __builtin_shuffle(q[0], q[1], Mask8{0, 8, 2, 10, 4, 12, 6, 14});
  const Lanes8 t1 = __builtin_shuffle(q[0], q[1], Mask8{1, 9, 3, 11, 5, 13, 7, 15});
  const Lanes8 t2 = __builtin_shuffle(q[2], q[3], Mask8{0, 8, 2, 10, 4, 12, 6, 14});
  const Lanes8 t3 = __builtin_shuffle(q[2], q[3], Mask8{1, 9, 3, 11, 5, 13, 7, 15});
  x = __builtin_shuffle(t0, t2, Mask8{0, 1, 8, 9, 4, 5, 12, 13});
  z = __builtin_shuffle(t0, t2, Mask8{2, 3, 10, 11, 6, 7, 14, 15});
  y = __builtin_shuffle(t1, t3, Mask8{0, 1, 8, 9, 4, 5, 12, 13});
}

// The same for spheres s[0] .. s[7] that all lie among the five spheres s[0] .. s[0] + 4, as
// the first spheres of eight consecutive pairs mostly do (the list orders pairs by first
// sphere): their 15 doubles in two masked loads (never past the array's n spheres), and each
// component picked from them by one permutation. idx3[l] = 3 (s[l] - s[0]) (near_index).
__attribute__((always_inline)) SHEARSIM_LANES_TARGET inline void load_vec3x8_near(const double* v, std::uint32_t s0,
                                                                                     std::size_t n, __m512i idx3,
                                                                                     Lanes8& x, Lanes8& y, Lanes8& z) {
  const double* b = v + 3 * static_cast<std::size_t>(s0);
  const std::size_t avail = 3 * (n - s0);  // doubles from b to the array's end
  const auto m_lo = static_cast<__mmask8>(avail >= 8 ? 0xFF : (1u << avail) - 1);
  const auto m_hi = static_cast<__mmask8>(avail >= 15 ? 0x7F : avail > 8 ? (1u << (avail - 8)) - 1 : 0);
  const __m512d lo = _mm512_maskz_loadu_pd(m_lo, b), hi = _mm512_maskz_loadu_pd(m_hi, b + 8);
  const __m512i one = _mm512_set1_epi64(1);
  const __m512i idx_y = _mm512_add_epi64(idx3, one), idx_z = _mm512_add_epi64(idx_y, one);
  x = (Lanes8)_mm512_permutex2var_pd(lo, idx3, hi);
  y = (Lanes8)_mm512_permutex2var_pd(lo, idx_y, hi);
  z = (Lanes8)_mm512_permutex2var_pd(lo, idx_z, hi);
}

// 3 (s[l] - s[0]) for l = 0 .. 7, for load_vec3x8_near.
__attribute__((always_inline)) SHEARSIM_LANES_TARGET inline __m512i near_index(const std::uint32_t* s) {
  const __m512i rel = _mm512_sub_epi64(
      _mm512_maskz_cvtepu32_epi64(0xFF, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(s))),
      _mm512_set1_epi64(s[0]));
  return _mm512_add_epi64(_mm512_add_epi64(rel, rel), rel);
}

// Eight int32 as doubles (exact).
__attribute__((always_inline)) inline Lanes8 to_lanes(const std::int32_t* p) {
  typedef std::int32_t I8 __attribute__((vector_size(32)));
  I8 v;
  std::memcpy(&v, p, sizeof v);
  return __builtin_convertvector(v, Lanes8);
}

// The three loops of the pair pass (pair_loop_lanes), each for the eight pairs k .. k + 7.
// The first spheres of eight pairs are loaded with load_vec3x8_near when they lie within five
// consecutive spheres (the usual case), otherwise with load_vec3x8.
//
// What the three loops read and write, found once per pass.
struct LanesArrays {
  const double *x, *v, *w, *xi, *ri, *rj, *r_eff;
  double *xi_out, *rec, *ratio, *sqrt_dr, *flags, *mu, *delta;
  const std::uint32_t *i, *j;
  const std::int32_t *cx, *cy;
  double m_lx, m_ly;
  std::size_t n_spheres;
  LanesArrays(const Particles& p, VerletList& list, PairTable& pt)
      : x(flat(p.x)), v(flat(p.v)), w(flat(p.w)), xi(flat(list.m_xi)), ri(pt.ri.data()), rj(pt.rj.data()),
        r_eff(pt.r_eff.data()), xi_out(flat(pt.xi_next)), rec(pt.records()), ratio(pt.row(PairTable::kRatio)),
        sqrt_dr(pt.row(PairTable::kSqrtDr)), flags(pt.row(PairTable::kFlags)), mu(pt.row(PairTable::kMu)),
        delta(pt.row(PairTable::kDelta)), i(pt.i.data()), j(pt.j.data()), cx(pt.cx.data()), cy(pt.cy.data()),
        m_lx(-pt.lx), m_ly(-pt.ly), n_spheres(p.size()) {}
};

// Geometry: positions, the contact test, the normal, the overlap (pair_geometry); the ratio row.
SHEARSIM_LANES_TARGET __attribute__((always_inline)) inline void lanes_geometry(const LanesArrays& t, std::size_t k,
                                                                                PairGeometry<Lanes8>& g) {
  const std::uint32_t* si = t.i + k;
  const std::uint32_t* sj = t.j + k;
  Lanes8 xa[3], xb[3];
  if (si[7] - si[0] <= 4)
    load_vec3x8_near(t.x, si[0], t.n_spheres, near_index(si), xa[0], xa[1], xa[2]);
  else
    load_vec3x8(t.x, si, xa[0], xa[1], xa[2]);
  load_vec3x8(t.x, sj, xb[0], xb[1], xb[2]);
  PairIn<Lanes8> in;
  in.dx = xa[0] - xb[0] + t.m_lx * to_lanes(t.cx + k);
  in.dy = xa[1] - xb[1] + t.m_ly * to_lanes(t.cy + k);
  in.dz = xa[2] - xb[2];
  in.ri = load8(t.ri + k);
  in.rj = load8(t.rj + k);
  in.r_eff = load8(t.r_eff + k);
  Lanes8 ratio;
  pair_geometry(in, g, ratio);
  store8(t.ratio + k, ratio);
}

// Motion: velocities and spins, the overlap's rate and the slip velocity (pair_motion).
template <bool kHistory>
SHEARSIM_LANES_TARGET __attribute__((always_inline)) inline void lanes_motion(const LanesArrays& t, std::size_t k,
                                                                              const PairGeometry<Lanes8>& g,
                                                                              PairMotion<Lanes8>& m) {
  const std::uint32_t* si = t.i + k;
  const std::uint32_t* sj = t.j + k;
  Lanes8 va[3], vb[3];
  PairIn<Lanes8> in;
  if (si[7] - si[0] <= 4) {
    const __m512i idx3 = near_index(si);
    load_vec3x8_near(t.v, si[0], t.n_spheres, idx3, va[0], va[1], va[2]);
    if constexpr (kHistory) load_vec3x8_near(t.w, si[0], t.n_spheres, idx3, in.wa[0], in.wa[1], in.wa[2]);
  } else {
    load_vec3x8(t.v, si, va[0], va[1], va[2]);
    if constexpr (kHistory) load_vec3x8(t.w, si, in.wa[0], in.wa[1], in.wa[2]);
  }
  load_vec3x8(t.v, sj, vb[0], vb[1], vb[2]);
  in.vrx = va[0] - vb[0];
  in.vry = va[1] - vb[1];
  in.vrz = va[2] - vb[2];
  if constexpr (kHistory) {
    in.ri = load8(t.ri + k);
    in.rj = load8(t.rj + k);
    load_vec3x8(t.w, sj, in.wb[0], in.wb[1], in.wb[2]);
  }
  pair_motion<kHistory>(in, g, m);
}

// Response: the history, the law and the record (pair_response), stored.
template <bool kTally, bool kPowerOne, class Law>
SHEARSIM_LANES_TARGET __attribute__((always_inline)) inline void lanes_response(const Law& law, const LanesArrays& t,
                                                                                double dt_history, std::size_t k,
                                                                                const PairGeometry<Lanes8>& g,
                                                                                const PairMotion<Lanes8>& m) {
  constexpr std::size_t kWidth = PairTable::record_width(Law::has_history);
  PairIn<Lanes8> in;
  if constexpr (Law::has_history) deinterleave3(t.xi + 3 * k, in.xi);
  PairOut<Lanes8> o;
  pair_response<kPowerOne>(law, in, g, m, dt_history, o);
  if constexpr (Law::has_history) interleave3(o.xi, t.xi_out + 3 * k);
  for (std::size_t half = 0; half < kWidth; half += 8) {
    transpose8(o.rec + half);
    for (std::size_t r = 0; r < 8; ++r) store8(t.rec + kWidth * (k + r) + half, o.rec[half + r]);
  }
  store8(t.sqrt_dr + k, o.sqrt_dr);
  store8(t.flags + k, o.flags);
  if constexpr (kTally) {
    store8(t.mu + k, o.mu);
    store8(t.delta + k, o.delta);
  }
}

// The pair pass over pairs [k0, k1) eight at a time; the remaining (k1 - k0) % 8 pairs go to
// tail(k, k1), the portable loop. Arguments as pair_loop's. In chunks of kChunk pairs, three
// loops: the geometry of all the chunk's pairs (positions, the sqrt, the division and the
// overlap's sqrt), their motion, and their response, what one hands the next kept in buffers
// that stay in L1. Each split made the pass a few per cent faster (README, Speed); probably
// because one loop doing all of it held too many instructions for the core to work on the
// next eight pairs while the long chain of dependent square roots and divisions of the current
// ones ran.
template <bool kTally, bool kPowerOne, class Law, class Tail>
SHEARSIM_LANES_TARGET void pair_loop_lanes(const Law& law, const Particles& p, VerletList& list, PairTable& pt,
                                           double dt_history, std::size_t k0, std::size_t k1, const Tail& tail) {
  constexpr std::size_t kChunk = 64;
  const LanesArrays t(p, list, pt);
  PairGeometry<Lanes8> geo[kChunk / 8];
  PairMotion<Lanes8> motion[kChunk / 8];
  std::size_t k = k0;
  while (k + 8 <= k1) {
    const std::size_t n_steps = std::min(kChunk, k1 - k) / 8;
    for (std::size_t q = 0; q < n_steps; ++q) lanes_geometry(t, k + 8 * q, geo[q]);
    for (std::size_t q = 0; q < n_steps; ++q) lanes_motion<Law::has_history>(t, k + 8 * q, geo[q], motion[q]);
    for (std::size_t q = 0; q < n_steps; ++q, k += 8)
      lanes_response<kTally, kPowerOne>(law, t, dt_history, k, geo[q], motion[q]);
  }
  if (k < k1) tail(k, k1);
}

// The drift (first half-kick and move) of mobile spheres [a0, a0 + 8 m) eight at a time, for
// drift_spheres in fast_forces.h, which does the rest: the 24 doubles of eight spheres' x, v,
// w, F and T as three vectors each, the per-sphere factors (dt/2)/m and (dt/2)/I spread over
// their three components by a permutation, and the same operations on each component as the
// scalar form. The squared displacement of each sphere, (dx^2 + dy^2) + dz^2, from the stored
// new positions and x0 split into components (deinterleave3); its largest in lanes. Returns
// the largest, and the end of the spheres done.
SHEARSIM_LANES_TARGET inline double drift_lanes(double* x, double* v, double* w, const double* f, const double* t,
                                                const double* x0, const double* inv_m, const double* inv_i,
                                                std::size_t a0, std::size_t a1, double dt, std::size_t& done) {
  const double h = 0.5 * dt;
  const Mask8 spread[3] = {{0, 0, 0, 1, 1, 1, 2, 2}, {2, 3, 3, 3, 4, 4, 4, 5}, {5, 5, 6, 6, 6, 7, 7, 7}};
  Lanes8 most = {};
  std::size_t a = a0;
  for (; a + 8 <= a1; a += 8) {
    const std::size_t e = 3 * a;
    const Lanes8 sm = h * load8(inv_m + a), si = h * load8(inv_i + a);
    for (int q = 0; q < 3; ++q) {
      const Lanes8 cm = __builtin_shuffle(sm, spread[q]), ci = __builtin_shuffle(si, spread[q]);
      const Lanes8 vq = load8(v + e + 8 * q) + cm * load8(f + e + 8 * q);
      store8(v + e + 8 * q, vq);
      store8(x + e + 8 * q, load8(x + e + 8 * q) + dt * vq);
      store8(w + e + 8 * q, load8(w + e + 8 * q) + ci * load8(t + e + 8 * q));
    }
    Lanes8 c[3], c0[3];
    deinterleave3(x + e, c);
    deinterleave3(x0 + e, c0);
    const Lanes8 dx = c[0] - c0[0], dy = c[1] - c0[1], dz = c[2] - c0[2];
    const Lanes8 d2 = (dx * dx + dy * dy) + dz * dz;
    most = contact::select(most < d2, d2, most);
  }
  done = a;
  double m = 0;
  for (int l = 0; l < 8; ++l) m = m < most[l] ? most[l] : m;
  return m;
}

}  // namespace sim

#endif  // SHEARSIM_KERNEL_LANES
