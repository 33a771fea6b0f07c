// simulator/kernel/drift.h -- the first half of the production kernel's step: the first
// half-kick and the drift of the mobile spheres, on flat arrays, for the instruction set in
// use (fast_forces.h; with AVX-512 eight spheres at a time, drift_lanes in pair_lanes.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "simulator/core/state.h"
#include "simulator/kernel/fast_forces.h"

namespace sim {

// The first half-kick and drift of the mobile spheres [a0, a1) (velocity Verlet: v += (dt/2)
// F/m, x += dt v, w += (dt/2) T/I, the same operations as Eigen's on Vec3), and the largest
// squared displacement since x0 (the list's build): the loops run on flat arrays that GCC
// makes vector code of, the largest in kStatLanes lanes (exact in any order; a NaN is never
// taken, as with std::max).
__attribute__((always_inline)) inline double drift_spheres(Particles& p, const std::vector<Vec3>& x0_at_build,
                                                           std::size_t a0, std::size_t a1, double dt) {
  double* __restrict x = flat(p.x);
  double* __restrict v = flat(p.v);
  double* __restrict w = flat(p.w);
  const double* __restrict f = flat(p.f);
  const double* __restrict t = flat(p.t);
  const double* __restrict x0 = flat(x0_at_build);
  const double* __restrict inv_m = p.inv_mass.data();
  const double* __restrict inv_i = p.inv_inertia.data();
  const double h = 0.5 * dt;
  double lanes_most = 0;
#ifdef SHEARSIM_KERNEL_LANES
  if (kernel_isa() == KernelIsa::v4) {  // eight spheres at a time (pair_lanes.h), the rest below
    std::size_t done = a0;
    lanes_most = drift_lanes(x, v, w, f, t, x0, inv_m, inv_i, a0, a1, dt, done);
    a0 = done;
  }
#endif
  for (std::size_t a = a0; a < a1; ++a) {
    const double sm = h * inv_m[a], si = h * inv_i[a];
    for (std::size_t c = 0; c < 3; ++c) {
      const std::size_t e = 3 * a + c;
      v[e] += sm * f[e];
      x[e] += dt * v[e];
      w[e] += si * t[e];
    }
  }
  double most[kStatLanes] = {};
  std::size_t a = a0;
  for (; a + kStatLanes <= a1; a += kStatLanes)
    for (std::size_t q = 0; q < kStatLanes; ++q) {
      const std::size_t e = 3 * (a + q);
      const double dx = x[e] - x0[e], dy = x[e + 1] - x0[e + 1], dz = x[e + 2] - x0[e + 2];
      const double d2 = (dx * dx + dy * dy) + dz * dz;  // as Eigen's squaredNorm
      most[q] = most[q] < d2 ? d2 : most[q];
    }
  for (std::size_t q = 0; a < a1; ++a, ++q) {
    const std::size_t e = 3 * a;
    const double dx = x[e] - x0[e], dy = x[e + 1] - x0[e + 1], dz = x[e + 2] - x0[e + 2];
    const double d2 = (dx * dx + dy * dy) + dz * dz;
    most[q] = most[q] < d2 ? d2 : most[q];
  }
  double moved = lanes_most;
  for (double m : most) moved = std::max(moved, m);
  return moved;
}

// drift_spheres for the instruction set in use.
inline double drift_isa(Particles& p, const std::vector<Vec3>& x0, std::size_t a0, std::size_t a1, double dt) {
  double moved = 0;
  run_on_kernel_isa([&]() __attribute__((always_inline)) { moved = drift_spheres(p, x0, a0, a1, dt); });
  return moved;
}

}  // namespace sim
