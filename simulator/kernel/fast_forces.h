// simulator/kernel/fast_forces.h -- the production force kernel: a pass over pairs, then a
// pass over spheres.
//
// Pair pass (pair_pass). For every listed pair k, with no branches (pair_math.h): separation
// from the positions and the pair's periodic shift, the contact test on squares
// (r^2 < (R_i + R_j)^2), one sqrt and one division (1/r) for the normal, the contact law's
// normal and tangential parts in their branch-free forms (contact_law.h, cundall_strack.h),
// and the results written to the pair's own slots of the PairTable (pair_table.h): a record
// of the force, damping force, torque per lever arm and tangential force on i, ready for the
// sphere pass to add, and rows of statistics. A pair that does not touch writes zeros and
// resets its history. Nothing is summed here, so the pass is a pure map: any split of the
// pairs between threads gives the same bits. Two forms of it, with the same bits (tested):
// on a CPU with AVX-512, eight pairs at a time in explicit vectors (pair_lanes.h); elsewhere
// a loop that GCC vectorises by itself (pair_loop below). tests/house/pair_pass_vectorises.sh
// checks, from GCC's report, that the loop is vector code for every law (small changes, such
// as passing an array as a pointer, can keep GCC from it).
//
// Sphere pass (gather). Each sphere adds up its own pairs in a fixed order: first those where
// it is the second sphere j (in increasing i), then those where it is the first sphere i (in
// increasing j), the same order as the reference kernel's scatter, in two 8-lane vectors of
// half records ([F | D] and [t | F_T]); then, eight spheres at a time in lanes of spheres, the
// second half-kick of velocity Verlet, the energy audit's powers at the full-step velocities
// and the finite check, and the per-step statistics. Per-sphere sums over pairs that do not touch
// add exact zeros, so they do not depend on the skin either. Sums over spheres are kept per
// fixed block of kSphereBlock spheres and combined in block order: they depend on the sphere
// count only, never on the thread count, the skin or the list.
//
// The reference kernel (simulator/kernel/forces.h) does the same physics one pair at a time; the
// tests compare the two.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "simulator/contact/lane_math.h"
#include "simulator/kernel/forces.h"
#include "simulator/kernel/lanes.h"
#include "simulator/kernel/pair_lanes.h"
#include "simulator/kernel/pair_math.h"
#include "simulator/kernel/pair_table.h"
#include "simulator/neighbour/verlet_list.h"
#include "simulator/core/state.h"

namespace sim {

// Sums of one block of spheres: the step's statistics (StepTally, combined with merge_tally)
// and the audit's powers and the finite check.
struct BlockSums {
  StepTally tally;
  double p_damp = 0, p_tang = 0;  // W: damping and tangential power at full-step velocities
  bool finite = true;
  std::uint32_t first_bad = 0;  // first sphere with a non-finite force or torque
};

inline constexpr std::size_t kSphereBlock = 32;  // spheres per block of sums in the sphere pass

// Which spheres, pairs and blocks each thread does. Thread t drifts the mobile spheres
// [pair_begin[t], pair_begin[t+1]) and computes their pairs (i, j) with i among them, cut so
// that the pairs follow pair_share, which the engine moves towards each thread's measured
// pace. The sphere pass interleaves with the pair pass: a block of spheres all of whose pairs
// have their first sphere in the thread's own range (early[t], in order) is summed as soon as
// the thread has computed the pairs up to the block's last sphere's own ones (a block with
// wall spheres: all its pairs), while their records are still in the core's cache (pairs are
// ordered by first sphere, and a sphere's pairs as second sphere have a lower first sphere).
// Summing it kicks its mobile spheres, which no pair still to come reads: a pair (i, j) with
// i < j computed later has i past the block, or belongs to another thread and then the block
// would not be early. The other blocks (late[t]: those with pairs from several threads'
// ranges) are summed after all pairs, cut in block order into equal shares of their work. The plan never changes results: the pairs are the same, and the
// sums are per block, whoever does the block and whenever.
struct ThreadPlan {
  std::size_t n_threads = 0;
  std::int64_t built_from = -1;  // PairTable::built_from it was made for
  std::vector<std::size_t> pair_begin;
  std::vector<std::vector<std::size_t>> early, late;
  std::vector<double> pair_share;  // fractions of the pairs' work (equal when empty)
  void build(const Particles& p, const VerletList& list, const PairTable& pt, std::size_t n_threads);
};


// The portable pair pass over pairs [k0, k1): pair_math on doubles, a loop GCC vectorises.
// dt_history: dt in a step, 0 for the set-up evaluation. The new histories go to
// pt.xi_next; after all pairs, list.m_xi.swap(pt.xi_next).
template <bool kTally, bool kPowerOne, class Law>
__attribute__((always_inline)) inline void pair_loop(const Law& law, const Particles& p, VerletList& list, PairTable& pt,
                                                     double dt_history, std::size_t k0, std::size_t k1) {
  const double* __restrict x = flat(p.x);
  const double* __restrict v = flat(p.v);
  const double* __restrict w = flat(p.w);
  const std::uint32_t* __restrict pi = pt.i.data();
  const std::uint32_t* __restrict pj = pt.j.data();
  const std::int32_t* __restrict cx = pt.cx.data();
  const std::int32_t* __restrict cy = pt.cy.data();
  const double m_lx = -pt.lx, m_ly = -pt.ly;
  // radii from the spheres (a few kB, always in cache) rather than per-pair copies: the pass
  // is bound by memory traffic more than by arithmetic
  const double* __restrict radius = p.radius.data();
  // Histories are read from the list and written to pt.xi_next (the caller swaps the two):
  // reading and writing the same interleaved array would keep GCC from vectorising.
  const double* __restrict xi = Law::has_history ? flat(list.m_xi) : nullptr;
  double* __restrict xi_out = Law::has_history ? flat(pt.xi_next) : nullptr;
  constexpr std::size_t kWidth = PairTable::record_width(Law::has_history);
  double* __restrict rec = pt.records();
  double* __restrict o_sq = pt.row(PairTable::kSqrtDr);
  double* __restrict o_ratio = pt.row(PairTable::kRatio);
  double* __restrict o_flags = pt.row(PairTable::kFlags);
  double* __restrict o_mu = pt.row(PairTable::kMu);
  double* __restrict o_delta = pt.row(PairTable::kDelta);
  // Every pair reads the spheres and writes only its own slots: no dependence between pairs.
#pragma GCC ivdep
  for (std::size_t k = k0; k < k1; ++k) {
    const std::int32_t a = 3 * static_cast<std::int32_t>(pi[k]), b = 3 * static_cast<std::int32_t>(pj[k]);
    PairIn<double> in;
    in.dx = x[a] - x[b] + m_lx * static_cast<double>(cx[k]);
    in.dy = x[a + 1] - x[b + 1] + m_ly * static_cast<double>(cy[k]);
    in.dz = x[a + 2] - x[b + 2];
    in.ri = radius[pi[k]];
    in.rj = radius[pj[k]];
    in.r_eff = in.ri * in.rj / (in.ri + in.rj);  // as the reference kernel's, and the table's r_eff
    in.vrx = v[a] - v[b];
    in.vry = v[a + 1] - v[b + 1];
    in.vrz = v[a + 2] - v[b + 2];
    if constexpr (Law::has_history) {
      // the spins read into locals, by index as x and v are: passed as pointers w + a, w + b
      // they kept GCC from vectorising the loop (the frictional laws' pass ran scalar)
      for (int c = 0; c < 3; ++c) {
        in.wa[c] = w[a + c];
        in.wb[c] = w[b + c];
        in.xi[c] = xi[3 * k + c];
      }
    }
    PairOut<double> o;
    pair_math<kPowerOne>(law, in, dt_history, o);
    if constexpr (Law::has_history)
      for (int c = 0; c < 3; ++c) xi_out[3 * k + c] = o.xi[c];
    for (std::size_t f = 0; f < kWidth; ++f) rec[kWidth * k + f] = o.rec[f];
    o_sq[k] = o.sqrt_dr;
    o_ratio[k] = o.ratio;
    o_flags[k] = o.flags;
    if constexpr (kTally) {
      o_mu[k] = o.mu;
      o_delta[k] = o.delta;
    }
  }
}

// Instruction sets of the two passes. Each pass is compiled up to three times from the same
// source: for the build's target (portable x86-64 unless SHEARSIM_ARCH says otherwise), and,
// where the build's target lacks them, for x86-64-v3 (AVX2) and x86-64-v4 (AVX-512) through
// GCC's target attribute; the fastest the CPU runs is taken at run time. Every operation is
// IEEE-754 and none is fused (-ffp-contract=off), so all give the same bits (tested).
// `portable` names the build's own target.
enum class KernelIsa { portable, v3, v4 };
KernelIsa kernel_isa();                      // the one in use (the best the CPU has, unless forced)
KernelIsa best_kernel_isa();                 // the best the CPU has
void force_kernel_isa(KernelIsa isa);        // for tests and benchmarks; throws if the CPU lacks it
const char* kernel_isa_name(KernelIsa isa);

// f(), an always-inline lambda around one pass, inlined into a function of the target: its
// code is then generated for that instruction set. A variant exists only for instruction sets
// beyond the build's own (a build for AVX-512 already compiles the passes for it).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SHEARSIM_KERNEL_DISPATCH 1
#ifndef __AVX512F__
#define SHEARSIM_KERNEL_V4 1
template <class F>
__attribute__((target("arch=x86-64-v4"))) void run_v4(const F& f) { f(); }
#endif
#ifndef __AVX2__
#define SHEARSIM_KERNEL_V3 1
template <class F>
__attribute__((target("arch=x86-64-v3"))) void run_v3(const F& f) { f(); }
#endif
#endif

// f() compiled for the instruction set in use.
template <class F>
void run_on_kernel_isa(const F& f) {
#ifdef SHEARSIM_KERNEL_V4
  if (kernel_isa() == KernelIsa::v4) return run_v4(f);
#endif
#ifdef SHEARSIM_KERNEL_V3
  if (kernel_isa() == KernelIsa::v3) return run_v3(f);
#endif
  f();
}

// The pair pass over pairs [k0, k1) for the instruction set in use: with AVX-512 eight pairs
// at a time (pair_lanes.h), otherwise the portable loop. Both give the same bits.
template <bool kTally, bool kPowerOne, class Law>
void pair_pass_form(const Law& law, const Particles& p, VerletList& list, PairTable& pt, double dt_history,
                    std::size_t k0, std::size_t k1) {
#ifdef SHEARSIM_KERNEL_LANES
  if (kernel_isa() == KernelIsa::v4)
    return pair_loop_lanes<kTally, kPowerOne>(law, p, list, pt, dt_history, k0, k1,
                                              [&](std::size_t a, std::size_t b) __attribute__((always_inline)) {
                                                pair_loop<kTally, kPowerOne>(law, p, list, pt, dt_history, a, b);
                                              });
#endif
  run_on_kernel_isa([&]() __attribute__((always_inline)) {
    pair_loop<kTally, kPowerOne>(law, p, list, pt, dt_history, k0, k1);
  });
}

template <bool kTally, class Law>
void pair_pass(const Law& law, const Particles& p, VerletList& list, PairTable& pt, double dt_history, std::size_t k0,
               std::size_t k1) {
  if (law.tangential.friction().power_one())
    pair_pass_form<kTally, true>(law, p, list, pt, dt_history, k0, k1);
  else
    pair_pass_form<kTally, false>(law, p, list, pt, dt_history, k0, k1);
}

// Pair record r added to one of its spheres' sums, two 8-lane vectors (lanes.h): fd = [F | D],
// added for sphere i (kOnI), subtracted for sphere j; ct = [t | F_T] += m [C | T] with m =
// [R R R R 1 1 1 1] for i and [R R R R -1 -1 -1 -1] for j (R: the sphere's radius): the torque
// R C added for both, T added for i and, as (-1) T, which is -T exactly, subtracted for j.
template <bool kOnI, bool kHistory>
__attribute__((always_inline)) inline void add_pair_record(const double* r, const Lanes8& m, Lanes8& fd, Lanes8& ct) {
  if constexpr (kOnI)
    fd += load8(r + PairTable::kFx);
  else
    fd -= load8(r + PairTable::kFx);
  if constexpr (kHistory) ct += m * load8(r + PairTable::kCx);
}

// A touching pair's share of the statistics-step sums (pair k of the pass, i < j).
template <class Law>
__attribute__((always_inline)) inline void tally_contact(const Law& law, const PairTable& pt, std::uint32_t k,
                                                         const Vec3* xi, std::size_t n_mob, StepTally& t) {
  const double sq = pt.row(PairTable::kSqrtDr)[k];
  const double flags = pt.row(PairTable::kFlags)[k];
  ++t.n_contacts;
  t.n_wall_contacts += (pt.j[k] >= n_mob);
  t.n_sliding += static_cast<std::int64_t>(flags) & 1;
  t.sum_e_n += law.normal.energy(sq, pt.row(PairTable::kDelta)[k]);
  t.sum_mu += pt.row(PairTable::kMu)[k];
  if constexpr (Law::has_history) t.sum_e_t += law.tangential.energy(sq, xi[k].squaredNorm());
}

// The second half-kick of sphere a (when it moves and its forces are finite) and its share of
// the damping and tangential powers.
__attribute__((always_inline)) inline void kick_and_powers(Particles& p, std::size_t a, bool kick, double h,
                                                           const Vec3& f, const Vec3& t, const Vec3& fdv,
                                                           const Vec3& ftv, BlockSums& s) {
  if (kick) {
    p.v[a] += (h * p.inv_mass[a]) * f;
    p.w[a] += (h * p.inv_inertia[a]) * t;
  }
  s.p_damp += fdv.dot(p.v[a]);
  s.p_tang += ftv.dot(p.v[a]) + t.dot(p.w[a]);
}

// The statistics of the pairs [k0, k1) (one block's own pairs) into t: the clamped count, the
// largest sqrt(delta R) and the largest overlap ratio with its pair. They are kept in
// kStatLanes interleaved lanes (pair k0 + q in lane q mod kStatLanes), one vector each, and
// combined at the end: taken one pair at a time, each was a chain of dependent scalar
// operations. None of them depends on the order: the maxima are exact (a NaN
// is never taken, as with a sequential `>`), the pair of the largest ratio is the first in
// pair order that has it, the count is whole. The sliding energy, a sum whose rounding does
// depend on the order, is summed per sphere in gather: in lanes here it would depend on where
// the pairs apart sit in the list, so on the skin (TinyScene.TrajectoryDoesNotDependOnTheSkin),
// and one sum over the block's pairs in order was a chain of dependent additions that took
// about 8 % of a step.
inline constexpr std::size_t kStatLanes = 8;
__attribute__((always_inline)) inline void block_pair_stats(const PairTable& pt, std::size_t k0, std::size_t k1,
                                                            StepTally& t) {
  const double* __restrict flags = pt.row(PairTable::kFlags);
  const double* __restrict sq = pt.row(PairTable::kSqrtDr);
  const double* __restrict ratio = pt.row(PairTable::kRatio);
  // per lane: clamped count, largest sqrt(delta R), largest ratio and its pair, in vectors of
  // kStatLanes written with the vector extension. Left to itself, GCC made vector code of the
  // count only and kept the maxima and the pair's index in scalar code with a branch a lane.
  using contact::select;
  static_assert(kStatLanes == 8);
  const Lanes8 zero = {}, one = zero + 1.0, two = zero + 2.0;
  Lanes8 vcl = zero, vsq = zero, vr = zero, vat = zero;
  Lanes8 kv = Lanes8{0, 1, 2, 3, 4, 5, 6, 7} + static_cast<double>(k0);  // exact: far below 2^53
  std::size_t k = k0;
  for (; k + kStatLanes <= k1; k += kStatLanes, kv += 8.0) {
    const Lanes8 r = load8(ratio + k), s = load8(sq + k), fl = load8(flags + k);
    vcl += select(fl >= two, one, zero);  // flags: capped + 2 clamped
    vsq = select(vsq < s, s, vsq);
    vat = select(r > vr, kv, vat);  // (before vr moves: both compare with the old largest)
    vr = select(r > vr, r, vr);
  }
  double clamped[kStatLanes], msq[kStatLanes], mr[kStatLanes], at[kStatLanes];
  std::memcpy(clamped, &vcl, sizeof vcl);
  std::memcpy(msq, &vsq, sizeof vsq);
  std::memcpy(mr, &vr, sizeof vr);
  std::memcpy(at, &vat, sizeof vat);
  for (std::size_t q = 0; k < k1; ++k, ++q) {
    clamped[q] += flags[k] >= 2.0 ? 1.0 : 0.0;
    msq[q] = msq[q] < sq[k] ? sq[k] : msq[q];
    if (ratio[k] > mr[q]) {
      mr[q] = ratio[k];
      at[q] = static_cast<double>(k);
    }
  }
  double n_cl = 0, best = t.max_overlap_ratio, best_at = -1.0;
  for (std::size_t q = 0; q < kStatLanes; ++q) {
    n_cl += clamped[q];
    t.max_sqrt_dr = std::max(t.max_sqrt_dr, msq[q]);
    // the largest ratio, and of equal ones the earliest pair (a tie with t's own value, which
    // no pair here set, does not count: best_at is still -1 then)
    if (mr[q] > best || (mr[q] == best && best_at >= 0.0 && at[q] < best_at)) {
      best = mr[q];
      best_at = at[q];
    }
  }
  if (best_at >= 0.0) {
    const auto kb = static_cast<std::size_t>(best_at);
    t.max_overlap_ratio = best;
    t.worst_i = pt.i[kb];
    t.worst_j = pt.j[kb];
  }
  t.n_clamped += static_cast<std::int64_t>(n_cl);
}

// The end of sphere a's sums fd = [F | D] and ct = [t | F_T] (add_pair_record): stored as its
// forces and torque, with kKick the second half-kick and the powers, and the finite check.
template <bool kKick>
__attribute__((always_inline)) inline void finish_sphere(Particles& p, std::size_t a, double h, const Lanes8& fd,
                                                         const Lanes8& ct, BlockSums& s) {
  const Vec3 f3(fd[0], fd[1], fd[2]), fd3(fd[4], fd[5], fd[6]), t3(ct[0], ct[1], ct[2]), ft3(ct[4], ct[5], ct[6]);
  const double size2 = f3.squaredNorm() + t3.squaredNorm();
  const bool ok = std::isfinite(size2);
  if (!ok && s.finite) {
    s.finite = false;
    s.first_bad = static_cast<std::uint32_t>(a);
  }
  p.f[a] = f3;
  p.t[a] = t3;
  p.f_damp[a] = fd3;
  p.f_tang[a] = ft3;
  if constexpr (kKick) kick_and_powers(p, a, a < p.n_mobile && ok, h, f3, t3, fd3, ft3, s);
}

// finish_sphere for the eight spheres a0 .. a0 + 7 at once, in lanes of spheres: the same
// operations on each, the stores as whole vectors (interleave3), and the powers added to the
// block's sums sphere by sphere in order.
template <bool kKick>
__attribute__((always_inline)) inline void finish_eight(Particles& p, std::size_t a0, double h, Lanes8 fd[8],
                                                        Lanes8 ct[8], BlockSums& s) {
  using contact::select;
  transpose8(fd);  // fd[c]: component c of the eight spheres' [F | D]
  transpose8(ct);
  const Lanes8 f[3] = {fd[0], fd[1], fd[2]}, d[3] = {fd[4], fd[5], fd[6]};
  const Lanes8 t[3] = {ct[0], ct[1], ct[2]}, ft[3] = {ct[4], ct[5], ct[6]};
  const std::size_t e = 3 * a0;
  interleave3(f, flat(p.f) + e);
  interleave3(t, flat(p.t) + e);
  interleave3(d, flat(p.f_damp) + e);
  interleave3(ft, flat(p.f_tang) + e);
  const Lanes8 size2 = ((f[0] * f[0] + f[1] * f[1]) + f[2] * f[2]) + ((t[0] * t[0] + t[1] * t[1]) + t[2] * t[2]);
  const Lanes8 finite = select(contact::lane_abs(size2) <= 1.7976931348623157e308, contact::splat<Lanes8>(1.0),
                               contact::splat<Lanes8>(0.0));  // 0 for an infinity or a NaN
  for (std::size_t l = 0; l < 8; ++l)
    if (finite[l] == 0.0 && s.finite) {
      s.finite = false;
      s.first_bad = static_cast<std::uint32_t>(a0 + l);
    }
  if constexpr (kKick) {
    Lanes8 v[3], w[3];
    deinterleave3(flat(p.v) + e, v);
    deinterleave3(flat(p.w) + e, w);
    const Lanes8 sm = h * load8(p.inv_mass.data() + a0), si = h * load8(p.inv_inertia.data() + a0);
    // kicked: mobile, with finite forces (lanes past n_mobile: the walls, never kicked)
    const Lanes8 lane = Lanes8{0, 1, 2, 3, 4, 5, 6, 7} + static_cast<double>(a0);
    const Lanes8 kick = select(lane < static_cast<double>(p.n_mobile), finite, contact::splat<Lanes8>(0.0));
    for (int c = 0; c < 3; ++c) {
      v[c] = select(kick != 0.0, v[c] + sm * f[c], v[c]);
      w[c] = select(kick != 0.0, w[c] + si * t[c], w[c]);
    }
    interleave3(v, flat(p.v) + e);
    interleave3(w, flat(p.w) + e);
    const Lanes8 p_d = (d[0] * v[0] + d[1] * v[1]) + d[2] * v[2];
    const Lanes8 p_t = ((ft[0] * v[0] + ft[1] * v[1]) + ft[2] * v[2]) + ((t[0] * w[0] + t[1] * w[1]) + t[2] * w[2]);
    for (std::size_t l = 0; l < 8; ++l) {
      s.p_damp += p_d[l];
      s.p_tang += p_t[l];
    }
  }
}

// The sphere pass over spheres [a0, a1) of one block: forces and torques (walls included:
// they are the wall loads), with kKick the second half-kick and the audit powers, and the
// block's sums. s_sum (statistics steps) receives each sphere's sum of sqrt(delta R_ij). The
// sums are made sphere by sphere and ended eight spheres at a time (finish_eight); a block
// whose sphere count is not a multiple of eight ends its last ones one by one.
template <bool kKick, bool kTally, class Law>
__attribute__((always_inline)) inline void gather(const Law& law, Particles& p, const VerletList& list, const PairTable& pt, double dt, std::size_t a0,
            std::size_t a1, double* s_sum, BlockSums& out) {
  BlockSums s{};
  const double* rec = pt.records();
  constexpr std::size_t kWidth = PairTable::record_width(Law::has_history);
  const double* sq = pt.row(PairTable::kSqrtDr);
  const Vec3* xi = Law::has_history ? pt.xi_next.data() : nullptr;  // the new histories (swapped in after the pass)
  const double h = 0.5 * dt;
  const std::size_t n_mob = p.n_mobile;
  Lanes8 group_fd[8], group_ct[8];
  for (std::size_t g0 = a0; g0 < a1; g0 += 8) {
    const std::size_t g1 = std::min(a1, g0 + 8);
    for (std::size_t a = g0; a < g1; ++a) {
      const double ra = p.radius[a];
      const Lanes8 m_j = {ra, ra, ra, ra, -1.0, -1.0, -1.0, -1.0}, m_i = {ra, ra, ra, ra, 1.0, 1.0, 1.0, 1.0};
      // pairs (i, a), i < a: the forces on a are the opposites of those on i
      Lanes8 fd = {}, ct = {};
      double ssum = 0;
      for (std::uint32_t u = pt.j_begin[a]; u < pt.j_begin[a + 1]; ++u) {
        const std::uint32_t k = pt.j_pairs[u];
        add_pair_record<false, Law::has_history>(rec + kWidth * k, m_j, fd, ct);
        if constexpr (kTally) ssum += sq[k];
      }
      if (a < n_mob) {
        // pairs (a, j), j > a, summed apart and then added, as the reference kernel does; lane 7
        // of cto sums the sliding energy of the sphere's own pairs, in order: its share
        Lanes8 fdo = {}, cto = {};
        for (std::uint32_t k = list.m_begin[a]; k < list.m_begin[a + 1]; ++k) {
          add_pair_record<true, Law::has_history>(rec + kWidth * k, m_i, fdo, cto);
          if constexpr (kTally) {
            ssum += sq[k];
            if (sq[k] > 0.0) tally_contact(law, pt, k, xi, n_mob, s.tally);
          }
        }
        if constexpr (Law::has_history) s.tally.e_friction += cto[7];
        fd += fdo;
        ct += cto;
      }
      if constexpr (kTally) s_sum[a] = ssum;
      group_fd[a - g0] = fd;
      group_ct[a - g0] = ct;
    }
    if (g1 - g0 == 8)
      finish_eight<kKick>(p, g0, h, group_fd, group_ct, s);
    else
      for (std::size_t a = g0; a < g1; ++a) finish_sphere<kKick>(p, a, h, group_fd[a - g0], group_ct[a - g0], s);
  }
  // the block's own pairs (i among its spheres: one contiguous range of pairs)
  if (a0 < n_mob) block_pair_stats(pt, list.m_begin[a0], list.m_begin[std::min(a1, n_mob)], s.tally);
  out = s;
}

// The sphere pass for the instruction set in use (its lanes are one AVX-512 register).
template <bool kKick, bool kTally, class Law>
void gather_isa(const Law& law, Particles& p, const VerletList& list, const PairTable& pt, double dt, std::size_t a0,
                std::size_t a1, double* s_sum, BlockSums& out) {
  run_on_kernel_isa([&]() __attribute__((always_inline)) {
    gather<kKick, kTally>(law, p, list, pt, dt, a0, a1, s_sum, out);
  });
}

// Block sums combined in block order.
inline void add_block(BlockSums& into, const BlockSums& b) {
  merge_tally(into.tally, b.tally);
  into.p_damp += b.p_damp;
  into.p_tang += b.p_tang;
  if (!b.finite && into.finite) {
    into.finite = false;
    into.first_bad = b.first_bad;
  }
}

// Every touching pair into the sink, in pair order (snapshot steps; after a kTally pass).
template <class Law>
void collect_sink(const Law& law, const VerletList& list, const PairTable& pt, ContactSink& sink) {
  for (std::size_t k = 0; k < pt.n_pairs; ++k) {
    const double sq = pt.row(PairTable::kSqrtDr)[k], delta = pt.row(PairTable::kDelta)[k];
    if (!(sq > 0.0)) continue;
    const double* r = pt.records() + PairTable::record_width(Law::has_history) * k;
    const double zeros[3] = {0.0, 0.0, 0.0};
    const double *xi = zeros, *f_t = zeros;  // a law without friction has neither
    if constexpr (Law::has_history) {
      xi = list.m_xi[k].data();
      f_t = r + PairTable::kTx;
    }
    sink.add(pt.i[k], pt.j[k], delta, r[PairTable::kFn], f_t, xi, law.normal.energy(sq, delta),
             (static_cast<int>(pt.row(PairTable::kFlags)[k]) & 1) != 0);
  }
}

}  // namespace sim
