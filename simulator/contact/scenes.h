// simulator/contact/scenes.h -- the contact laws that exist, listed once.
//
// Every law is Hertz normal force with viscous normal damping and a Cundall-Strack tangential
// spring capped by a friction policy (SPEC section 2); the policies are in contact/friction.h.
// `Laws` below is the only list of them: the run-time names (contact.model), the help text, the
// validation, the engine's dispatch (simulator/engine/engine.cpp) and the typed tests
// (tests/simulator/test_laws.cpp) all come from it. A new law is a policy with model,
// description, uses_mu0, uses_v_c, from(), mu(), mu_lanes() and power_one() (the production
// kernel's forms; see friction.h), plus its #include and its entry here.
#pragma once

#include <string>

#include "simulator/contact/contact_law.h"
#include "simulator/contact/params.h"

namespace sim::contact {

template <class Friction>
using HertzLaw = ContactLaw<HertzNormal, ViscousDamping, CundallStrack<Friction>>;

using CoulombHertz = HertzLaw<CoulombFriction>;
using StribeckHertz = HertzLaw<StribeckFriction>;
using FrictionlessHertz = HertzLaw<NoFriction>;

template <class... Friction>
struct LawList {
  // Calls f(HertzLaw<F>{...}) for the law named model and returns its result; false when no
  // law has that name.
  template <class F>
  static bool visit(const ContactParams& cp, F&& f) {
    return ((cp.model == Friction::model ? (f(make<Friction>(cp)), true) : false) || ...);
  }
  template <class Fr>
  static HertzLaw<Fr> make(const ContactParams& cp) {
    return {HertzNormal(cp.k_n), ViscousDamping(cp.k_n, cp.tau, cp.limit_damping),
            CundallStrack<Fr>(cp.k_t, Fr::from(cp))};
  }
  // "ch, sh, frictionless": for messages and help.
  static std::string names(const char* sep = ", ") {
    std::string s;
    ((s += (s.empty() ? "" : sep), s += Friction::model), ...);
    return s;
  }
  // "ch: Coulomb-Hertz ...; sh: ...": for help.
  static std::string descriptions() {
    std::string s;
    ((s += (s.empty() ? "" : "; "), s += std::string(Friction::model) + ": " + Friction::description), ...);
    return s;
  }
  static bool known(const std::string& model) { return ((model == Friction::model) || ...); }
  static bool uses_mu0(const std::string& model) { return ((model == Friction::model && Friction::uses_mu0) || ...); }
  static bool uses_v_c(const std::string& model) { return ((model == Friction::model && Friction::uses_v_c) || ...); }
};

// The laws compiled into this build. SHEARSIM_CH_ONLY (bench/leave_out.sh) keeps only CH, to
// show that a Coulomb scene does not pay for the others.
#ifdef SHEARSIM_CH_ONLY
using Laws = LawList<CoulombFriction>;
#else
using Laws = LawList<CoulombFriction, StribeckFriction, NoFriction>;
#endif

}  // namespace sim::contact
