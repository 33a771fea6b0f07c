// simulator/contact/friction.h -- friction policies: mu as a function of the slip speed.
//
//   NoFriction:       mu = 0, and no tangential history is kept at all.
//   CoulombFriction:  mu = mu0                                  (CH model)
//   StribeckFriction: mu = mu(0)                 for v <= Vc    (SH model)
//                     mu = mu(0) (v / Vc)^-alpha for v >  Vc
// v = |v_T| of the current step (m/s). Sl = (l gdot / Vc)^alpha with l = d (docs/model.md;
// paper Fig. 1a and section II). alpha = 1 takes a division instead of pow().
//
// A policy names its law (model: the contact.model value), says which [contact] options it
// reads (uses_mu0, uses_v_c: validation and the derivation of Vc from Sl follow them) and is
// built from ContactParams (from). contact/scenes.h lists the policies; that list is the only
// place a law is named.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "simulator/contact/lane_math.h"
#include "simulator/contact/params.h"

namespace sim::contact {

struct NoFriction {
  static constexpr bool active = false;
  static constexpr const char* model = "frictionless";
  static constexpr const char* description = "Hertz with viscous damping, no friction";
  static constexpr bool uses_mu0 = false, uses_v_c = false;
  static NoFriction from(const ContactParams&) { return {}; }
  double mu(double) const { return 0.0; }
  template <bool kPowerOne, class T>
  __attribute__((always_inline)) T mu_lanes(T) const {
    return splat<T>(0.0);
  }
  bool power_one() const { return true; }
};

class CoulombFriction {
 public:
  static constexpr bool active = true;
  static constexpr const char* model = "ch";
  static constexpr const char* description = "Coulomb-Hertz: constant mu = contact.mu0";
  static constexpr bool uses_mu0 = true, uses_v_c = false;
  static CoulombFriction from(const ContactParams& cp) { return CoulombFriction(cp.mu0); }
  explicit CoulombFriction(double mu0) : m_mu0(mu0) {
    if (!(mu0 > 0) || !std::isfinite(mu0))
      throw std::invalid_argument("contact.mu0 must be > 0 for the Coulomb model (got " + std::to_string(mu0) + ")");
  }
  double mu(double /*slip_speed*/) const { return m_mu0; }
  template <bool kPowerOne, class T>
  __attribute__((always_inline)) T mu_lanes(T) const {
    // 0 + mu0 is mu0 exactly (mu0 > 0); splat<T>(m_mu0) alone, GCC 12 built in the AVX-512 pair
    // pass lane by lane, with eight masked broadcasts a step of eight pairs
    return splat<T>(0.0) + m_mu0;
  }
  bool power_one() const { return true; }

 private:
  double m_mu0;
};

class StribeckFriction {
 public:
  static constexpr bool active = true;
  static constexpr const char* model = "sh";
  static constexpr const char* description = "Stribeck-Hertz: mu falls as (v / contact.v_c)^-alpha above Vc";
  static constexpr bool uses_mu0 = true, uses_v_c = true;
  static StribeckFriction from(const ContactParams& cp) { return StribeckFriction(cp.mu0, cp.v_c, cp.alpha); }
  StribeckFriction(double mu0, double v_c, double alpha)
      : m_mu0(mu0), m_v_c(v_c), m_alpha(alpha), m_alpha_one(alpha == 1.0) {
    if (!(mu0 > 0) || !std::isfinite(mu0))
      throw std::invalid_argument("contact.mu0 (mu(0)) must be > 0 (got " + std::to_string(mu0) + ")");
    if (!(v_c > 0) || !std::isfinite(v_c))
      throw std::invalid_argument("contact.v_c must be > 0 m/s and finite (got " + std::to_string(v_c) + ")");
    if (!(alpha > 0) || !std::isfinite(alpha))
      throw std::invalid_argument("contact.alpha must be > 0 (got " + std::to_string(alpha) + ")");
  }
  // Branch-free in v (a select and one division), so that the vectorised kernel keeps its
  // lanes: for v <= Vc the quotient is Vc / Vc = 1 exactly and mu = mu(0) bit for bit.
  double mu(double v) const { return m_alpha_one ? mu_lanes<true>(v) : mu_lanes<false>(v); }
  // The vectorised kernel picks the form once per pass (power_one()), so that its loop holds
  // no call to pow() when alpha = 1.
  // T: double or Lanes8 (lane_math.h).
  template <bool kPowerOne, class T>
  __attribute__((always_inline)) T mu_lanes(T v) const {
    const T v_eff = select(v > m_v_c, v, splat<T>(m_v_c));
    if constexpr (kPowerOne) return m_mu0 * (m_v_c / v_eff);
    return m_mu0 * lane_pow(v_eff / m_v_c, -m_alpha);
  }
  bool power_one() const { return m_alpha_one; }

 private:
  double m_mu0, m_v_c, m_alpha;
  bool m_alpha_one;
};

}  // namespace sim::contact
