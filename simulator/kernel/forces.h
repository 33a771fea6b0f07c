// simulator/kernel/forces.h -- the force loop: one contact law over the Verlet list.
//
// For each listed pair (i asc, j asc) that touches, builds the contact Geometry, lets the law
// evaluate it, and adds F = F_N n + F_T to i (minus to j) and the torques
// (-R_i n) x F_T to i and (-R_j n) x F_T to j (SPEC section 2). Non-touching pairs reset their
// history and add nothing, so sums run over touching pairs in a fixed order. Forces on wall
// spheres are accumulated too: they are the wall loads. kTally adds the per-sample statistics;
// a non-null sink receives every contact (snapshot steps only). Plain arrays, no allocation,
// no virtual calls, no look-ups inside the loop. One thread: this is the reference kernel that
// the production kernel (kernel/fast_forces.h) is tested against.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "formats/record.h"
#include "simulator/contact/geometry.h"
#include "simulator/neighbour/verlet_list.h"
#include "simulator/core/state.h"


namespace sim {

// Statistics of one force evaluation.
struct StepTally {
  // every step
  double e_damping = 0;          // J dissipated by normal damping over this step (set by the engine)
  double e_friction = 0;         // J dissipated by sliding over this step
  double e_tangential = 0;       // J absorbed by tangential forces over this step (set by the engine)
  double max_sqrt_dr = 0;        // largest sqrt(delta R_ij), m (stiffness and damping follow)
  double max_overlap_ratio = 0;  // largest delta / min(R_i, R_j)
  std::uint32_t worst_i = 0, worst_j = 0;  // pair of the largest overlap ratio
  std::int64_t n_clamped = 0;    // contacts clamped by limit_damping (every step)
  // tally steps only
  std::int64_t n_contacts = 0, n_wall_contacts = 0, n_sliding = 0;
  double sum_e_n = 0, sum_e_t = 0, sum_mu = 0;
};

// Every contact of a snapshot step, flat (3-vectors row-major): the record's contact rows.
using ContactSink = formats::ContactRows;

// A touching pair's share of the statistics-step sums, and its row in the sink if there is one.
template <class Law>
void tally_reference_contact(const Law& law, const contact::Geometry& g, const contact::Result& res, const Vec3& xi,
                             std::size_t i, std::uint32_t j, std::size_t n_mob, StepTally& tally, ContactSink* sink) {
  const double e_n = law.normal.energy(g);
  ++tally.n_contacts;
  tally.n_wall_contacts += (j >= n_mob);
  tally.n_sliding += res.sliding;
  tally.sum_e_n += e_n;
  tally.sum_mu += res.mu;
  if constexpr (Law::has_history) tally.sum_e_t += law.tangential.energy(g, xi);
  if (sink) sink->add(static_cast<std::int64_t>(i), j, g.delta, res.f_n, res.f_t.data(), xi.data(), e_n, res.sliding);
}

// The pairs of mobile spheres [i_begin, i_end), adding into f and t (the particles' own arrays,
// or one thread's buffers). dt_history is the step used for the spring increment: dt in a
// step, 0 for the set-up evaluation (as LAMMPS's setup leaves histories untouched).
template <bool kTally, class Law>
void pair_forces(const Law& law, const Particles& p, VerletList& list, double dt_history, std::size_t i_begin,
                 std::size_t i_end, Vec3* f, Vec3* t, Vec3* fd, Vec3* ft, double* s_sum, StepTally& tally_out,
                 ContactSink* sink) {
  // Accumulate on the stack: threads' tallies sit side by side in memory (false sharing).
  StepTally tally{};
  using contact::Geometry;
  using contact::Result;
  const std::size_t n_mob = p.n_mobile;
  const std::uint32_t* begin = list.m_begin.data();
  const std::uint32_t* nbr = list.m_j.data();
  const Vec3* shift = list.m_shift.data();
  Vec3* xi_all = list.m_xi.data();
  for (std::size_t i = i_begin; i < i_end; ++i) {
    const Vec3 xi_pos = p.x[i];
    const double ri = p.radius[i];
    Vec3 fi = Vec3::Zero(), ti = Vec3::Zero(), fdi = Vec3::Zero(), fti = Vec3::Zero();
    for (std::uint32_t k = begin[i]; k < begin[i + 1]; ++k) {
      const std::uint32_t j = nbr[k];
      const Vec3 d = xi_pos - p.x[j] + shift[k];
      const double rsum = ri + p.radius[j];
      const double rsq = d.squaredNorm();
      if (rsq >= rsum * rsum) {
        if constexpr (Law::has_history) xi_all[k].setZero();
        continue;
      }
      const double r = std::sqrt(rsq);
      const double rj = p.radius[j];
      Geometry g;
      g.n = d / r;
      g.delta = rsum - r;
      g.r_eff = ri * rj / rsum;
      g.sqrt_dr = std::sqrt(g.delta * g.r_eff);
      const Vec3 vr = p.v[i] - p.v[j];
      g.ddelta_dt = -vr.dot(g.n);
      if constexpr (Law::has_history) {
        const Vec3 vc = vr - (ri * p.w[i] + rj * p.w[j]).cross(g.n);
        g.v_t = vc - vc.dot(g.n) * g.n;
      }
      Result res;
      Vec3 no_history = Vec3::Zero();  // laws without history get a scratch value, never stored
      Vec3& xi = Law::has_history ? xi_all[k] : no_history;
      law.evaluate(g, xi, dt_history, res);
      const Vec3 fpair = res.f_n * g.n + res.f_t;
      fi += fpair;
      f[j] -= fpair;
      const Vec3 fdamp = (res.f_n - res.f_elastic) * g.n;
      fdi += fdamp;
      fd[j] -= fdamp;
      if constexpr (Law::has_history) {
        const Vec3 tq = -g.n.cross(res.f_t);
        ti += ri * tq;
        t[j] += rj * tq;
        fti += res.f_t;
        ft[j] -= res.f_t;
      }
      tally.e_friction += res.e_friction;
      tally.n_clamped += res.clamped;
      tally.max_sqrt_dr = std::max(tally.max_sqrt_dr, g.sqrt_dr);
      const double ratio = g.delta / std::min(ri, rj);
      if (ratio > tally.max_overlap_ratio) {
        tally.max_overlap_ratio = ratio;
        tally.worst_i = static_cast<std::uint32_t>(i);
        tally.worst_j = j;
      }
      if constexpr (kTally) {
        // per-sphere sums for the many-contact stability margin (stiffness and damping of a
        // contact are both proportional to sqrt(delta R_ij))
        s_sum[i] += g.sqrt_dr;
        s_sum[j] += g.sqrt_dr;
        tally_reference_contact(law, g, res, xi, i, j, n_mob, tally, sink);
      }
    }
    f[i] += fi;
    t[i] += ti;
    fd[i] += fdi;
    ft[i] += fti;
  }
  tally_out = tally;
}

inline void merge_tally(StepTally& into, const StepTally& a) {
  into.e_friction += a.e_friction;
  into.n_clamped += a.n_clamped;
  into.max_sqrt_dr = std::max(into.max_sqrt_dr, a.max_sqrt_dr);
  if (a.max_overlap_ratio > into.max_overlap_ratio) {
    into.max_overlap_ratio = a.max_overlap_ratio;
    into.worst_i = a.worst_i;
    into.worst_j = a.worst_j;
  }
  into.n_contacts += a.n_contacts;
  into.n_wall_contacts += a.n_wall_contacts;
  into.n_sliding += a.n_sliding;
  into.sum_e_n += a.sum_e_n;
  into.sum_e_t += a.sum_e_t;
  into.sum_mu += a.sum_mu;
}


// All contact forces, pairs in list order (i ascending, then j): the result does not depend
// on the skin, the list or timing. On tally steps s_sum (resized to the sphere count)
// receives each sphere's sum of sqrt(delta R_ij) over its contacts.
template <bool kTally, class Law>
void compute_forces(const Law& law, Particles& p, VerletList& list, double dt_history, StepTally& tally,
                    ContactSink* sink, std::vector<double>& s_sum) {
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    p.f[k].setZero();
    p.t[k].setZero();
    p.f_damp[k].setZero();
    p.f_tang[k].setZero();
  }
  if constexpr (kTally) s_sum.assign(n, 0.0);
  tally = StepTally{};
  pair_forces<kTally>(law, p, list, dt_history, 0, p.n_mobile, p.f.data(), p.t.data(), p.f_damp.data(),
                      p.f_tang.data(), s_sum.data(), tally, sink);
}

}  // namespace sim
