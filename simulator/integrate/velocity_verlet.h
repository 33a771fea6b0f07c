// simulator/integrate/velocity_verlet.h -- velocity Verlet for translation and rotation.
//
// Half kick, drift, (walls move, forces), half kick, as LAMMPS fix nve/sphere:
//   v += dt/2 F/m;  x += dt v;  w += dt/2 T/I          (first_half)
//   v += dt/2 F/m;  w += dt/2 T/I                       (second_half)
// with I = (2/5) m R^2. Only mobile spheres are integrated; walls are kinematic.
#pragma once

#include "simulator/core/state.h"

namespace sim {

inline void first_half(Particles& p, double dt) {
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < p.n_mobile; ++i) {
    p.v[i] += (h * p.inv_mass[i]) * p.f[i];
    p.x[i] += dt * p.v[i];
    p.w[i] += (h * p.inv_inertia[i]) * p.t[i];
  }
}

inline void second_half(Particles& p, double dt) {
  const double h = 0.5 * dt;
  for (std::size_t i = 0; i < p.n_mobile; ++i) {
    p.v[i] += (h * p.inv_mass[i]) * p.f[i];
    p.w[i] += (h * p.inv_inertia[i]) * p.t[i];
  }
}

}  // namespace sim
