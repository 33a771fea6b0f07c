// simulator/contact/geometry.h -- what every contact evaluator is given about a touching pair.
//
// For spheres i, j with centres r_i, r_j (minimum image), radii R_i, R_j:
//   n     = (r_i - r_j) / |r_i - r_j|            unit normal from j to i
//   delta = R_i + R_j - |r_i - r_j| > 0          overlap (m)
//   R_ij  = (1/R_i + 1/R_j)^-1                   effective radius (m)
//   ddelta/dt = -(v_i - v_j) . n                 overlap rate (m/s)
//   v_T   = v_c - (v_c . n) n,  v_c = (v_i - v_j) - (R_i w_i + R_j w_j) x n
// (SPEC section 2; the full radii as lever arms, as LAMMPS gran/hertz/history does).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sim::contact {

using Vec3 = Eigen::Vector3d;

struct Geometry {
  Vec3 n;             // unit normal, from j to i
  double delta;       // overlap, m (> 0)
  double r_eff;       // R_ij, m
  double ddelta_dt;   // overlap rate, m/s
  double sqrt_dr;     // sqrt(delta R_ij), m: the Hertz factor shared by every piece
  Vec3 v_t = Vec3::Zero();  // tangential slip velocity at the contact, m/s (unused without friction)
};

// Forces on sphere i (those on j are the opposites) and per-contact bookkeeping.
struct Result {
  double f_n = 0;        // normal force on i along n, N (> 0 repulsive; damping included)
  double f_elastic = 0;  // elastic part of f_n, N
  Vec3 f_t = Vec3::Zero();  // tangential force on i, N
  double mu = 0;         // friction coefficient used this step
  bool sliding = false;  // Coulomb cap active
  bool clamped = false;  // limit_damping clamped f_n at zero
  double p_damping = 0;  // power dissipated by normal damping, W (>= 0)
  double e_friction = 0; // energy dissipated by sliding this step, J (>= 0)
};

}  // namespace sim::contact
