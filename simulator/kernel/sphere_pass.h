// simulator/kernel/sphere_pass.h -- the production kernel's sphere pass (fast_forces.h): each
// sphere sums its pairs' records, then the second half-kick, the audit's powers, the finite
// check and the per-step statistics.
//
// The sums are kept in one of two forms with the same bits. With AVX-512 (WideSums): two
// 8-lane vectors of half records, [F | D] and [t | F_T], two 512-bit loads a record, and the
// spheres ended eight at a time in lanes of spheres (finish_eight). Elsewhere (QuadSums): four
// 4-lane vectors (one AVX register each), F, D, t and F_T, and the spheres ended one by one:
// GCC makes poor code of 8-lane vectors without AVX-512 (measured with --isa v3 on this
// kernel: 0.22-0.25 us per particle-step against 0.12-0.13).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "simulator/contact/lane_math.h"
#include "simulator/kernel/fast_forces.h"
#include "simulator/kernel/lanes.h"
#include "simulator/kernel/pair_table.h"

namespace sim {

// A 3-vector in four lanes (lane 3 summed along and never read), for QuadSums.
typedef double Lane4 __attribute__((vector_size(32)));
__attribute__((always_inline)) inline Lane4 load4(const double* p) {
  Lane4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

// Lanes o, o + 1 and o + 2 of v as a 3-vector.
template <class V>
__attribute__((always_inline)) inline Vec3 lanes_xyz(const V& v, int o) {
  return Vec3(v[o], v[o + 1], v[o + 2]);
}

// One sphere's sums over pairs in which it is the first sphere (kOnI: records added) or the
// second (subtracted, the torque added), for a sphere of radius ra. Lane 3 of T holds the
// pair's sliding energy (pair_table.h), so e_fric() of a first sphere's sums is its share of
// it, summed in pair order; vectors() gives the sphere's force, damping force, torque and
// tangential force.
struct WideSums {
  // fd = [F | D]; ct = [t | F_T] += m [C | T] with m = [R R R R s s s s], s = 1 for i and -1
  // for j: (-1) T is -T exactly, the same bits as subtracting T
  Lanes8 fd = {}, ct = {}, m;
  // (m from two broadcasts: the list {ra, ..., s} made GCC warn that m may be used uninitialized)
  WideSums(double ra, double s)
      : m(__builtin_shuffle(contact::splat<Lanes8>(ra), contact::splat<Lanes8>(s), Mask8{0, 1, 2, 3, 8, 9, 10, 11})) {}
  template <bool kOnI, bool kHistory>
  __attribute__((always_inline)) void add(const double* r) {
    if constexpr (kOnI)
      fd += load8(r + PairTable::kFx);
    else
      fd -= load8(r + PairTable::kFx);
    if constexpr (kHistory) ct += m * load8(r + PairTable::kCx);
  }
  __attribute__((always_inline)) void add(const WideSums& o) {
    fd += o.fd;
    ct += o.ct;
  }
  double e_fric() const { return ct[7]; }
  void vectors(Vec3& f3, Vec3& fd3, Vec3& t3, Vec3& ft3) const {
    f3 = lanes_xyz(fd, 0), fd3 = lanes_xyz(fd, 4), t3 = lanes_xyz(ct, 0), ft3 = lanes_xyz(ct, 4);
  }
};
struct QuadSums {
  Lane4 f = {}, fd = {}, t = {}, ft = {};
  double ra;
  QuadSums(double r, double /*sign*/) : ra(r) {}
  template <bool kOnI, bool kHistory>
  __attribute__((always_inline)) void add(const double* r) {
    if constexpr (kOnI) {
      f += load4(r + PairTable::kFx);
      fd += load4(r + PairTable::kDx);
    } else {
      f -= load4(r + PairTable::kFx);
      fd -= load4(r + PairTable::kDx);
    }
    if constexpr (kHistory) {
      t += ra * load4(r + PairTable::kCx);
      if constexpr (kOnI)
        ft += load4(r + PairTable::kTx);
      else
        ft -= load4(r + PairTable::kTx);
    }
  }
  __attribute__((always_inline)) void add(const QuadSums& o) {
    f += o.f;
    t += o.t;
    fd += o.fd;
    ft += o.ft;
  }
  double e_fric() const { return ft[3]; }
  void vectors(Vec3& f3, Vec3& fd3, Vec3& t3, Vec3& ft3) const {
    f3 = lanes_xyz(f, 0), fd3 = lanes_xyz(fd, 0), t3 = lanes_xyz(t, 0), ft3 = lanes_xyz(ft, 0);
  }
};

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

// The end of sphere a's sums: stored as its forces and torque, with kKick the second
// half-kick and the powers, and the finite check.
template <bool kKick, class Sums>
__attribute__((always_inline)) inline void finish_sphere(Particles& p, std::size_t a, double h, const Sums& sums,
                                                         BlockSums& s) {
  Vec3 f3, fd3, t3, ft3;  // force, damping force, torque, tangential force
  sums.vectors(f3, fd3, t3, ft3);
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

// finish_sphere for the eight spheres a0 .. a0 + 7 at once, from their WideSums fd and ct, in
// lanes of spheres: the same operations on each, the stores as whole vectors (interleave3), and the powers added to the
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
// block's sums. s_sum (statistics steps) receives each sphere's sum of sqrt(delta R_ij). Sums:
// WideSums or QuadSums; with WideSums the spheres are ended eight at a time (the last ones
// of a block whose count is not a multiple of eight one by one).
template <bool kKick, bool kTally, class Sums, class Law>
__attribute__((always_inline)) inline void gather(const Law& law, Particles& p, const VerletList& list,
                                                  const PairTable& pt, double dt, std::size_t a0, std::size_t a1,
                                                  double* s_sum, BlockSums& out) {
  BlockSums s{};
  const double* rec = pt.records();
  constexpr std::size_t kWidth = PairTable::record_width(Law::has_history);
  constexpr bool kWide = std::is_same_v<Sums, WideSums>;
  const double* sq = pt.row(PairTable::kSqrtDr);
  const Vec3* xi = Law::has_history ? pt.xi_next.data() : nullptr;  // the new histories (swapped in after the pass)
  const double h = 0.5 * dt;
  const std::size_t n_mob = p.n_mobile;
  for (std::size_t g0 = a0; g0 < a1; g0 += 8) {
    const std::size_t g1 = std::min(a1, g0 + 8);
    Lanes8 group_fd[8], group_ct[8];  // (WideSums only)
    for (std::size_t a = g0; a < g1; ++a) {
      const double ra = p.radius[a];
      // pairs (i, a), i < a: the forces on a are the opposites of those on i
      Sums sums(ra, -1.0);
      double ssum = 0;
      for (std::uint32_t u = pt.j_begin[a]; u < pt.j_begin[a + 1]; ++u) {
        const std::uint32_t k = pt.j_pairs[u];
        sums.template add<false, Law::has_history>(rec + kWidth * k);
        if constexpr (kTally) ssum += sq[k];
      }
      if (a < n_mob) {
        // pairs (a, j), j > a, summed apart and then added, as the reference kernel does
        Sums own(ra, 1.0);
        for (std::uint32_t k = list.m_begin[a]; k < list.m_begin[a + 1]; ++k) {
          own.template add<true, Law::has_history>(rec + kWidth * k);
          if constexpr (kTally) {
            ssum += sq[k];
            if (sq[k] > 0.0) tally_contact(law, pt, k, xi, n_mob, s.tally);
          }
        }
        if constexpr (Law::has_history) s.tally.e_friction += own.e_fric();
        sums.add(own);
      }
      if constexpr (kTally) s_sum[a] = ssum;
      if constexpr (kWide) {
        group_fd[a - g0] = sums.fd;
        group_ct[a - g0] = sums.ct;
        if (g1 - g0 < 8) finish_sphere<kKick>(p, a, h, sums, s);
      } else {
        finish_sphere<kKick>(p, a, h, sums, s);
      }
    }
    if constexpr (kWide)
      if (g1 - g0 == 8) finish_eight<kKick>(p, g0, h, group_fd, group_ct, s);
  }
  // the block's own pairs (i among its spheres: one contiguous range of pairs)
  if (a0 < n_mob) block_pair_stats(pt, list.m_begin[a0], list.m_begin[std::min(a1, n_mob)], s.tally);
  out = s;
}

// The sphere pass for the instruction set in use: WideSums with AVX-512, QuadSums otherwise.
template <bool kKick, bool kTally, class Law>
void gather_isa(const Law& law, Particles& p, const VerletList& list, const PairTable& pt, double dt, std::size_t a0,
                std::size_t a1, double* s_sum, BlockSums& out) {
  if (kernel_isa() == KernelIsa::v4)
    run_on_kernel_isa([&]() __attribute__((always_inline)) {
      gather<kKick, kTally, WideSums>(law, p, list, pt, dt, a0, a1, s_sum, out);
    });
  else
    run_on_kernel_isa([&]() __attribute__((always_inline)) {
      gather<kKick, kTally, QuadSums>(law, p, list, pt, dt, a0, a1, s_sum, out);
    });
}

}  // namespace sim
