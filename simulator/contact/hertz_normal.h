// simulator/contact/hertz_normal.h -- Hertz elastic normal force and energy.
//
//   F_el = K_N sqrt(delta R_ij) delta           (N),  K_N in Pa
//   E_N  = sqrt(R_ij) K_N delta^2.5 / 2.5       (J)   the paper's elastic energy, App. A
//   k    = dF_el/ddelta = 1.5 K_N sqrt(R_ij delta)  (N/m), the stiffness for the stability limit
// Tsai et al., "Two types of quaking", Appendix A; LAMMPS pair gran/hertz/history.
#pragma once

#include <stdexcept>
#include <string>

#include "simulator/contact/geometry.h"

namespace sim::contact {

// k = 1.5 K_N sqrt(delta R_ij) (N/m) for the given sqrt(delta R_ij) (m) or a sum of them: the one
// home of this formula (stability limit, recorded maxima, messages).
inline double hertz_stiffness(double k_n, double sqrt_dr) { return 1.5 * k_n * sqrt_dr; }

class HertzNormal {
 public:
  static constexpr bool active = true;
  explicit HertzNormal(double k_n) : m_k_n(k_n) {
    if (!(k_n > 0)) throw std::invalid_argument("contact.k_n must be > 0 Pa (got " + std::to_string(k_n) + ")");
  }
  // sqrt_dr = sqrt(delta R_ij) (m), delta (m): the forms the vectorised kernel calls.
  // (T: double or Lanes8, lane_math.h)
  template <class T>
  __attribute__((always_inline)) T force(T sqrt_dr, T delta) const {
    return m_k_n * sqrt_dr * delta;
  }
  double energy(double sqrt_dr, double delta) const { return m_k_n * sqrt_dr * delta * delta / 2.5; }
  double force(const Geometry& g) const { return force(g.sqrt_dr, g.delta); }
  double energy(const Geometry& g) const { return energy(g.sqrt_dr, g.delta); }
  double stiffness(double sqrt_dr) const { return hertz_stiffness(m_k_n, sqrt_dr); }

 private:
  double m_k_n;
};

}  // namespace sim::contact
