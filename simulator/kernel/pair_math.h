// simulator/kernel/pair_math.h -- one step of one pair's contact, on doubles or on lanes of
// eight pairs: the arithmetic both pair passes share.
//
// T is double (the portable pair pass, a loop over pairs that GCC vectorises) or
// contact::Lanes8 (the AVX-512 pair pass, eight pairs at a time; kernel/pair_lanes.h). The
// two passes differ only in how they load a pair's spheres and store its results; the
// operations here are the same for both, in the same order, so they give the same bits.
#pragma once

#include "simulator/contact/lane_math.h"

namespace sim {

// What a pair's step reads: the minimum-image separation r_i - r_j (m), the radii (m), the
// relative velocity v_i - v_j (m/s), the spins (rad/s) and the history before the step (m).
template <class T>
struct PairIn {
  T dx, dy, dz, ri, rj, r_eff, vrx, vry, vrz;  // r_eff = R_i R_j / (R_i + R_j)
  T wa[3], wb[3], xi[3];  // laws with friction only
};

// What it gives: the pair's record in PairTable::Field order (0 for a pair apart), the history
// after the step, and the rows of PairTable::Row.
template <class T>
struct PairOut {
  T rec[16];
  T xi[3];
  T sqrt_dr, ratio, flags, mu, delta;
};

// v_c = v_r - (R_i w_i + R_j w_j) x n,  v_T = v_c - (v_c . n) n.
template <class T>
__attribute__((always_inline)) inline void slip_velocity(T nx, T ny, T nz, const PairIn<T>& in, T& vtx, T& vty,
                                                         T& vtz) {
  const T ox = in.ri * in.wa[0] + in.rj * in.wb[0], oy = in.ri * in.wa[1] + in.rj * in.wb[1],
          oz = in.ri * in.wa[2] + in.rj * in.wb[2];
  const T vcx = in.vrx - (oy * nz - oz * ny);
  const T vcy = in.vry - (oz * nx - ox * nz);
  const T vcz = in.vrz - (ox * ny - oy * nx);
  const T vcn = vcx * nx + vcy * ny + vcz * nz;
  vtx = vcx - vcn * nx;
  vty = vcy - vcn * ny;
  vtz = vcz - vcn * nz;
}

// The geometry of a pair's step: the contact test on squares, one sqrt and one division for
// the normal n (from j to i), the overlap and sqrt(delta R_eff). `apart` is 1 for a pair apart,
// 0 otherwise (a number, not a mask: see lane_math.h); it is 0 for a non-finite position: such
// a pair counts as touching, and its NaN reaches the sphere pass's finite check, as in the
// reference kernel.
template <class T>
struct PairGeometry {
  T nx, ny, nz, delta, sqrt_dr, apart;
};
template <class T>
__attribute__((always_inline)) inline void pair_geometry(const PairIn<T>& in, PairGeometry<T>& g, T& ratio) {
  using contact::select;
  const T zero = contact::splat<T>(0.0);
  const T rsq = in.dx * in.dx + in.dy * in.dy + in.dz * in.dz;
  const T rs = in.ri + in.rj;
  // (selects by apart rather than by its negation: GCC 12 builds a negated 512-bit mask lane
  // by lane)
  const auto apart = rsq >= rs * rs;
  const T r = contact::lane_sqrt(rsq);
  const T inv_r = 1.0 / r;
  g.nx = in.dx * inv_r;
  g.ny = in.dy * inv_r;
  g.nz = in.dz * inv_r;
  g.delta = select(apart, zero, rs - r);
  g.sqrt_dr = contact::lane_sqrt(g.delta * in.r_eff);
  g.apart = select(apart, contact::splat<T>(1.0), zero);
  ratio = g.delta / select(in.ri < in.rj, in.ri, in.rj);
}

// The pair's relative motion, from its geometry: the overlap's rate (-(v_r . n)) and, for a
// law with friction, the slip velocity v_T. Reads the velocities, spins and radii of `in`.
template <class T>
struct PairMotion {
  T ddelta_dt, vtx, vty, vtz;
};
template <bool kHistory, class T>
__attribute__((always_inline)) inline void pair_motion(const PairIn<T>& in, const PairGeometry<T>& g,
                                                       PairMotion<T>& m) {
  m.ddelta_dt = -(in.vrx * g.nx + in.vry * g.ny + in.vrz * g.nz);
  if constexpr (kHistory) slip_velocity(g.nx, g.ny, g.nz, in, m.vtx, m.vty, m.vtz);
}

// The rest of the pair's step, from its geometry and motion: the law's normal and tangential
// parts and the record. Reads the history of `in`. dt_history: dt in a step, 0 for the set-up
// evaluation.
template <bool kPowerOne, class Law, class T>
__attribute__((always_inline)) inline void pair_response(const Law& law, const PairIn<T>& in,
                                                         const PairGeometry<T>& g, const PairMotion<T>& m,
                                                         double dt_history, PairOut<T>& o) {
  using contact::select;
  const T zero = contact::splat<T>(0.0);
  const auto apart = g.apart != zero;
  const T nx = g.nx, ny = g.ny, nz = g.nz, delta = g.delta, sqrt_dr = g.sqrt_dr;
  const T ddelta_dt = m.ddelta_dt;
  T f_el, clamped;
  const T f_n = law.normal_lanes(sqrt_dr, delta, ddelta_dt, f_el, clamped);
  T ftx = zero, fty = zero, ftz = zero, mu = zero, e_fric = zero, capped = zero;
  if constexpr (Law::has_history) {
    const T vtx = m.vtx, vty = m.vty, vtz = m.vtz;
    T xix = in.xi[0], xiy = in.xi[1], xiz = in.xi[2];
    law.tangential.template update_lanes<kPowerOne>(nx, ny, nz, sqrt_dr, contact::lane_abs(f_n), vtx, vty, vtz,
                                                    dt_history, xix, xiy, xiz, ftx, fty, ftz, mu, capped, e_fric);
    o.xi[0] = select(apart, zero, xix);
    o.xi[1] = select(apart, zero, xiy);
    o.xi[2] = select(apart, zero, xiz);
  }
  // the record: the sphere pass's former per-pair sums, done here in lanes of pairs
  const T f_d = f_n - f_el;
  o.rec[0] = select(apart, zero, f_n * nx + ftx);
  o.rec[1] = select(apart, zero, f_n * ny + fty);
  o.rec[2] = select(apart, zero, f_n * nz + ftz);
  o.rec[3] = select(apart, zero, f_n);
  o.rec[4] = select(apart, zero, f_d * nx);
  o.rec[5] = select(apart, zero, f_d * ny);
  o.rec[6] = select(apart, zero, f_d * nz);
  o.rec[7] = select(apart, zero, f_d);
  if constexpr (Law::has_history) {
    o.rec[8] = select(apart, zero, -(ny * ftz - nz * fty));
    o.rec[9] = select(apart, zero, -(nz * ftx - nx * ftz));
    o.rec[10] = select(apart, zero, -(nx * fty - ny * ftx));
    o.rec[11] = zero;
    o.rec[12] = select(apart, zero, ftx);
    o.rec[13] = select(apart, zero, fty);
    o.rec[14] = select(apart, zero, ftz);
    // lane 3 of T: the sliding energy, which the sphere pass sums over the first sphere's own
    // pairs with their T (that lane of a sum is read for nothing else)
    o.rec[15] = e_fric;
  }
  o.sqrt_dr = sqrt_dr;
  // (e_fric is +0 already for a pair apart: its cap test, 0 > cap^2, is false, also for a NaN;
  // a select by `apart` on top would make GCC combine the two masks and build them lane by lane)
  o.flags = select(apart, zero, capped + 2.0 * clamped);
  o.mu = select(apart, zero, mu);
  o.delta = delta;
}

// The pair's whole step without branches (geometry, motion, response).
template <bool kPowerOne, class Law, class T>
__attribute__((always_inline)) inline void pair_math(const Law& law, const PairIn<T>& in, double dt_history,
                                                     PairOut<T>& o) {
  PairGeometry<T> g;
  pair_geometry(in, g, o.ratio);
  PairMotion<T> m;
  pair_motion<Law::has_history>(in, g, m);
  pair_response<kPowerOne>(law, in, g, m, dt_history, o);
}

}  // namespace sim
