// simulator/contact/friction.h -- friction policies: mu as a function of the slip speed.
//
//   NoFriction:       mu = 0, and no tangential history is kept at all.
//   CoulombFriction:  mu = mu0                                  (CH model)
//   StribeckFriction: mu = mu(0)                 for v <= Vc    (SH model)
//                     mu = mu(0) (v / Vc)^-alpha for v >  Vc
// v = |v_T| of the current step (m/s). Sl = (l gdot / Vc)^alpha with l = d (SPEC section 2;
// paper Fig. 1a and section II). alpha = 1 takes a division instead of pow().
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

namespace sim::contact {

struct NoFriction {
  static constexpr bool active = false;
  static constexpr const char* name = "frictionless";
  double mu(double) const { return 0.0; }
};

class CoulombFriction {
 public:
  static constexpr bool active = true;
  static constexpr const char* name = "coulomb";
  explicit CoulombFriction(double mu0) : m_mu0(mu0) {
    if (!(mu0 > 0) || !std::isfinite(mu0))
      throw std::invalid_argument("contact.mu0 must be > 0 for the Coulomb model (got " + std::to_string(mu0) + ")");
  }
  double mu(double /*slip_speed*/) const { return m_mu0; }

 private:
  double m_mu0;
};

class StribeckFriction {
 public:
  static constexpr bool active = true;
  static constexpr const char* name = "stribeck";
  StribeckFriction(double mu0, double v_c, double alpha)
      : m_mu0(mu0), m_v_c(v_c), m_inv_v_c(1.0 / v_c), m_alpha(alpha), m_alpha_one(alpha == 1.0) {
    if (!(mu0 > 0) || !std::isfinite(mu0))
      throw std::invalid_argument("contact.mu0 (mu(0)) must be > 0 (got " + std::to_string(mu0) + ")");
    if (!(v_c > 0) || !std::isfinite(v_c))
      throw std::invalid_argument("contact.v_c must be > 0 m/s and finite (got " + std::to_string(v_c) + ")");
    if (!(alpha > 0) || !std::isfinite(alpha))
      throw std::invalid_argument("contact.alpha must be > 0 (got " + std::to_string(alpha) + ")");
  }
  double mu(double v) const {
    if (v <= m_v_c) return m_mu0;
    // alpha is run-constant, so this branch is always predicted the same way.
    if (m_alpha_one) return m_mu0 * m_v_c / v;
    return m_mu0 * std::pow(v * m_inv_v_c, -m_alpha);
  }
  double v_c() const { return m_v_c; }

 private:
  double m_mu0, m_v_c, m_inv_v_c, m_alpha;
  bool m_alpha_one;
};

}  // namespace sim::contact
