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
// Sphere pass (gather, sphere_pass.h). Each sphere adds up its own pairs in a fixed order:
// first those where it is the second sphere j (in increasing i), then those where it is the
// first sphere i (in increasing j), the same order as the reference kernel's scatter; then the
// second half-kick of velocity Verlet, the energy audit's powers at the full-step velocities,
// the finite check and the per-step statistics. Per-sphere sums over pairs that do not touch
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
inline constexpr std::size_t kStatLanes = 8;     // lanes of the exact maxima (block statistics, drift)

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
