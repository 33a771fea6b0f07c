// simulator/contact/cundall_strack.h -- Cundall-Strack tangential spring with a friction cap.
//
// History xi (m) per contact, zero when the contact forms. One step, in the order of LAMMPS
// pair gran/hertz/history (docs/model.md):
//   1. xi += v_T dt                           accumulate the slip displacement
//   2. xi -= (xi . n) n                       project onto the current tangent plane (no rescale)
//   3. F_T = -sqrt(delta R_ij) K_T xi         trial force (N), K_T in Pa
//   4. if |F_T| > mu |F_N|: F_T and xi scaled by mu |F_N| / |F_T|   (so the spring gives F_T)
// mu comes from the Friction policy at the slip speed |v_T|. F_N is the whole normal force,
// damping included. There is no tangential damping (the paper has none).
// Spring energy E_T = K_T sqrt(delta R_ij) |xi|^2 / 2 (J). Sliding dissipation of a capped step
// is estimated as the capped force times the slip removed from the spring, mu|F_N| |xi_trial - xi|.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "simulator/contact/friction.h"
#include "simulator/contact/geometry.h"
#include "simulator/contact/lane_math.h"

namespace sim::contact {

template <class Friction>
class CundallStrack {
 public:
  static constexpr bool active = Friction::active;

  CundallStrack(double k_t, Friction friction) : m_k_t(k_t), m_friction(friction) {
    if (!(k_t > 0)) throw std::invalid_argument("contact.k_t must be > 0 Pa (got " + std::to_string(k_t) + ")");
  }
  const Friction& friction() const { return m_friction; }

  // Advances the history xi of one contact by dt and fills r.f_t, r.mu, r.sliding, r.e_friction.
  void update(const Geometry& g, Vec3& xi, double dt, Result& r) const {
    xi += g.v_t * dt;
    xi -= xi.dot(g.n) * g.n;
    const double k = m_k_t * g.sqrt_dr;
    Vec3 f_t = -k * xi;
    const double speed = g.v_t.norm();
    const double mu = m_friction.mu(speed);
    const double cap = mu * std::abs(r.f_n);
    const double f_t_mag = f_t.norm();
    r.mu = mu;
    if (f_t_mag > cap) {
      const double scale = cap / f_t_mag;
      r.sliding = true;
      r.e_friction = cap * (1.0 - scale) * xi.norm();
      xi *= scale;
      f_t *= scale;
    }
    r.f_t = f_t;
  }
  // The same step without branches, on doubles or lanes of them (T, see lane_math.h), for the
  // production kernel (simulator/kernel/fast_forces.h): the cap becomes a factor that is
  // exactly 1 where it is not reached, and it is tested on squares, |F_T|^2 > (mu |F_N|)^2. xi
  // is updated in place; capped_out is 1 where the cap acted, 0 elsewhere.
  template <bool kPowerOne, class T>
  __attribute__((always_inline)) void update_lanes(T nx, T ny, T nz, T sqrt_dr, T f_n_abs, T vtx, T vty, T vtz, double dt, T& xix, T& xiy, T& xiz,
                    T& ftx, T& fty, T& ftz, T& mu_out, T& capped_out, T& e_friction) const {
    xix += vtx * dt;
    xiy += vty * dt;
    xiz += vtz * dt;
    const T xn = xix * nx + xiy * ny + xiz * nz;
    xix -= xn * nx;
    xiy -= xn * ny;
    xiz -= xn * nz;
    const T k = m_k_t * sqrt_dr;
    ftx = -k * xix;
    fty = -k * xiy;
    ftz = -k * xiz;
    const T mu = m_friction.template mu_lanes<kPowerOne>(lane_sqrt(vtx * vtx + vty * vty + vtz * vtz));
    const T cap = mu * f_n_abs;
    const T ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const auto capped = ft2 > cap * cap;
    T scale = splat<T>(1.0);
    e_friction = splat<T>(0.0);
    // eight pairs of which none slides (most, in the paper's runs) skip two square roots and
    // a division; their values are those of the select below where not capped
    if (may_any(capped)) {
      const T ft_mag = lane_sqrt(ft2);
      const T xi_mag = lane_sqrt(xix * xix + xiy * xiy + xiz * xiz);
      const T q = cap / select(ft_mag > 0.0, ft_mag, splat<T>(1.0));
      scale = select(capped, q, splat<T>(1.0));
      e_friction = select(capped, cap * (1.0 - scale) * xi_mag, splat<T>(0.0));
    }
    xix *= scale;
    xiy *= scale;
    xiz *= scale;
    ftx *= scale;
    fty *= scale;
    ftz *= scale;
    mu_out = mu;
    capped_out = select(capped, splat<T>(1.0), splat<T>(0.0));
  }
  double energy(double sqrt_dr, double xi_sq) const { return 0.5 * m_k_t * sqrt_dr * xi_sq; }
  double energy(const Geometry& g, const Vec3& xi) const { return 0.5 * m_k_t * g.sqrt_dr * xi.squaredNorm(); }

 private:
  double m_k_t;
  Friction m_friction;
};

}  // namespace sim::contact
