// simulator/contact/viscous_damping.h -- normal viscous damping of the Hertz contact.
//
//   F_d = K_N tau sqrt(delta R_ij) ddelta/dt     (N), tau in s
// so that F_N = sqrt(delta R_ij) K_N (delta + tau ddelta/dt) (SPEC section 2, paper App. A).
// Its damping coefficient c = K_N tau sqrt(R_ij delta) (kg/s) enters the stability limit.
// With limit_damping (LAMMPS's name) a total normal force that would be attractive is set to 0.
#pragma once

#include <stdexcept>
#include <string>

#include "simulator/contact/geometry.h"

namespace sim::contact {

// c = K_N tau sqrt(delta R_ij) (kg/s) for the given sqrt(delta R_ij) (m) or a sum of them: the
// one home of this formula (stability limit, recorded maxima, messages).
inline double damping_coefficient(double k_n, double tau, double sqrt_dr) { return k_n * tau * sqrt_dr; }

class ViscousDamping {
 public:
  static constexpr bool active = true;
  ViscousDamping(double k_n, double tau, bool limit_damping) : m_k_n_tau(k_n * tau), m_limit(limit_damping) {
    if (!(tau >= 0)) throw std::invalid_argument("contact.tau must be >= 0 s (got " + std::to_string(tau) + ")");
  }
  template <class T>  // double or Lanes8 (lane_math.h)
  __attribute__((always_inline)) T force(T sqrt_dr, T ddelta_dt) const {
    return m_k_n_tau * sqrt_dr * ddelta_dt;
  }
  double force(const Geometry& g) const { return force(g.sqrt_dr, g.ddelta_dt); }
  bool limit_damping() const { return m_limit; }

 private:
  double m_k_n_tau;
  bool m_limit;
};

}  // namespace sim::contact
