// simulator/contact/contact_law.h -- the composer of normal, damping and tangential pieces.
//
//   F on i = F_N n + F_T,  F_N = F_el + F_d  (clamped at 0 with limit_damping)
// A piece whose `active` is false is dropped at compile time (if constexpr): a frictionless
// law computes no slip velocity and keeps no history. Damping dissipation power is
// (F_N - F_el) ddelta/dt (W), which is also right when the clamp replaced the damping force.
#pragma once

#include "simulator/contact/cundall_strack.h"
#include "simulator/contact/geometry.h"
#include "simulator/contact/hertz_normal.h"
#include "simulator/contact/lane_math.h"
#include "simulator/contact/viscous_damping.h"

namespace sim::contact {

template <class Normal, class Damping, class Tangential>
struct ContactLaw {
  static constexpr bool has_history = Tangential::active;

  Normal normal;
  Damping damping;
  Tangential tangential;

  // Evaluates one touching contact; xi is the contact's history (unused without friction).
  void evaluate(const Geometry& g, Vec3& xi, double dt, Result& r) const {
    const double f_el = normal.force(g);
    double f_n = f_el;
    if constexpr (Damping::active) {
      f_n += damping.force(g);
      if (damping.limit_damping() && f_n < 0.0) {
        f_n = 0.0;
        r.clamped = true;
      }
      r.p_damping = (f_n - f_el) * g.ddelta_dt;
    }
    r.f_elastic = f_el;
    r.f_n = f_n;
    if constexpr (Tangential::active) tangential.update(g, xi, dt, r);
  }

  // The normal part of evaluate() without branches, on doubles or lanes of them (T, see
  // lane_math.h), for the production kernel: returns F_N and sets the elastic part, and
  // `clamped` to 1 where the clamp acted, 0 elsewhere (a number, not a mask: see lane_math.h).
  template <class T>
  __attribute__((always_inline)) T normal_lanes(T sqrt_dr, T delta, T ddelta_dt, T& f_el, T& clamped) const {
    f_el = normal.force(sqrt_dr, delta);
    T f_n = f_el;
    const T zero = splat<T>(0.0);
    clamped = zero;
    if constexpr (Damping::active) {
      f_n += damping.force(sqrt_dr, ddelta_dt);
      const bool limit = damping.limit_damping();
      const auto attractive = f_n < 0.0;
      clamped = select(attractive, limit ? splat<T>(1.0) : zero, zero);
      f_n = select(attractive, limit ? zero : f_n, f_n);
    }
    return f_n;
  }
};

}  // namespace sim::contact
