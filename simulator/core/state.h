// simulator/core/state.h -- the simulated system as plain arrays.
//
// All spheres live in one set of arrays: mobile spheres [0, n_mobile), then the bottom wall
// [n_mobile, n_mobile + n_bottom), then the top wall. Wall spheres are kinematic: infinite
// mass, no rotation, moved by the wall velocities (SPEC section 2). Positions
// are unwrapped (never folded into the box); periodic images enter only through the pair
// shifts of the neighbour list. SI units: m, kg, s, rad.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sim {

using Vec3 = Eigen::Vector3d;

inline constexpr std::int32_t kTypeSmall = 1;
inline constexpr std::int32_t kTypeLarge = 2;
inline constexpr std::int32_t kTypeBottomWall = 3;
inline constexpr std::int32_t kTypeTopWall = 4;

// The bidisperse mixture (SPEC section 2): diameters 0.9 d (A, small) and 1.1 d (B, large), in
// units of the wall-sphere diameter d. Their cubes are written out (0.729, 1.331) rather than
// computed: the mobile volume, and through it Z0, keep the bits of every earlier record.
inline constexpr double kDiameterSmall = 0.9;
inline constexpr double kDiameterLarge = 1.1;
inline constexpr double kDiameterSmallCubed = 0.729;
inline constexpr double kDiameterLargeCubed = 1.331;

struct Box {
  double lx = 0;  // periodic span X0, m
  double ly = 0;  // periodic span Y0, m
};

struct Walls {
  double bottom_x = 0;   // displacement of the bottom lattice along x, m
  double top_x = 0;      // displacement of the top lattice along x, m
  double top_z = 0;      // centre plane of the top wall, m (bottom is at z = 0)
  double bottom_vx = 0;  // m/s
  double top_vx = 0;     // m/s
  double top_vz = 0;     // m/s
};

struct Particles {
  std::size_t n_mobile = 0;
  std::size_t n_bottom = 0;
  std::size_t n_top = 0;
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> type;
  std::vector<double> radius;
  std::vector<double> mass;         // kg (walls: 0, meaning kinematic)
  std::vector<double> inv_mass;     // 1/kg, mobile only meaningful
  std::vector<double> inv_inertia;  // 1/(kg m^2), 1 / (2/5 m R^2)
  std::vector<Vec3> x, v, w, f, t;  // position, velocity, spin, force, torque
  // The parts of f from normal damping and from tangential forces (t is tangential alone),
  // for the energy audit: their power at full-step velocities is what the scheme dissipates.
  std::vector<Vec3> f_damp, f_tang;

  std::size_t size() const { return x.size(); }
  bool is_top(std::size_t i) const { return i >= n_mobile + n_bottom; }
};

// Walls sliding apart at relative speed u along x (bottom -u/2, top +u/2), as in the shear
// stage, with the top wall at rest in z.
inline void set_shearing(Walls& w, double u) {
  w.bottom_vx = -0.5 * u;
  w.top_vx = 0.5 * u;
  w.top_vz = 0;
}

// Fills the derived data of a particle set whose positions, masses and radii are given:
// velocities and spins default to zero, forces and torques are cleared, and the inverse mass
// and inverse moment of inertia (solid sphere, 2/5 m r^2) are set for mobile spheres (wall
// spheres keep 0: they are not integrated).
inline void finish_particles(Particles& p) {
  const std::size_t n = p.x.size();
  p.v.resize(n, Vec3::Zero());
  p.w.resize(n, Vec3::Zero());
  p.f.assign(n, Vec3::Zero());
  p.t.assign(n, Vec3::Zero());
  p.f_damp.assign(n, Vec3::Zero());
  p.f_tang.assign(n, Vec3::Zero());
  p.inv_mass.assign(n, 0.0);
  p.inv_inertia.assign(n, 0.0);
  for (std::size_t i = 0; i < p.n_mobile; ++i) {
    p.inv_mass[i] = 1.0 / p.mass[i];
    p.inv_inertia[i] = 1.0 / (0.4 * p.mass[i] * p.radius[i] * p.radius[i]);
  }
}

// Gives every wall sphere its wall's velocity (walls do not rotate).
inline void sync_wall_velocities(Particles& p, const Walls& w) {
  const std::size_t first_top = p.n_mobile + p.n_bottom;
  for (std::size_t k = p.n_mobile; k < p.size(); ++k) {
    p.v[k] = k < first_top ? Vec3(w.bottom_vx, 0, 0) : Vec3(w.top_vx, 0, w.top_vz);
    p.w[k].setZero();
  }
}

// Advances both walls by dt. Wall spheres move incrementally (x += v dt) rather than from a
// reference lattice, so a checkpoint of positions alone restarts them bit-exactly.
inline void move_walls(Particles& p, Walls& w, double dt) {
  sync_wall_velocities(p, w);
  w.bottom_x += w.bottom_vx * dt;
  w.top_x += w.top_vx * dt;
  w.top_z += w.top_vz * dt;
  const std::size_t first_top = p.n_mobile + p.n_bottom;
  for (std::size_t k = p.n_mobile; k < p.size(); ++k) {
    p.x[k] += dt * p.v[k];
    if (k >= first_top) p.x[k].z() = w.top_z;
  }
}

// Puts the top wall exactly at height z (end of a compression), keeping its x positions.
inline void set_top_z(Particles& p, Walls& w, double z) {
  w.top_z = z;
  for (std::size_t k = p.n_mobile + p.n_bottom; k < p.size(); ++k) p.x[k].z() = z;
}

}  // namespace sim
