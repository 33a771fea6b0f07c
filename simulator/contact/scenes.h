// simulator/contact/scenes.h -- the contact laws that exist, listed once.
//
// CH (Coulomb-Hertz), SH (Stribeck-Hertz) and frictionless Hertz, all with Hertz normal force
// and viscous normal damping (SPEC section 2). The run-time name (contact.model) maps to these
// three instantiations only; see simulator/engine/engine.cpp.
#pragma once

#include "simulator/contact/contact_law.h"

namespace sim::contact {

using CoulombHertz = ContactLaw<HertzNormal, ViscousDamping, CundallStrack<CoulombFriction>>;
using StribeckHertz = ContactLaw<HertzNormal, ViscousDamping, CundallStrack<StribeckFriction>>;
using FrictionlessHertz = ContactLaw<HertzNormal, ViscousDamping, CundallStrack<NoFriction>>;

}  // namespace sim::contact
