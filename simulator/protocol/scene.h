// simulator/protocol/scene.h -- building the initial state: generated or read from a file.
//
// generate_scene: N_A spheres of diameter 0.9 d and N_B of 1.1 d, all of mass m, placed at
// random without overlap (random sequential addition) between the walls of an oversized box of
// height Z_init = Z0 phi_mobile / phi_init; walls are square lattices of spacing d of spheres of
// diameter d at z = 0 and z = Z_init (SPEC sections 2-3).
// scene_from_file: a LAMMPS data file (atom_style sphere), extended XYZ, or a shearsim
// checkpoint (start.format = checkpoint: positions, velocities and spins of its state, types
// 3 and 4 its walls; its tangential histories, counters and configuration are not taken), wall
// spheres told apart by their atom types; the bottom wall is moved to z = 0 and Z0, phi, the
// shear rate and (with slipperiness) Vc are derived from the packing and written back into
// the Config. So one prepared packing can start runs of different physics.
#pragma once

#include "simulator/config/config.h"
#include "simulator/protocol/rng.h"
#include "simulator/start/start_file.h"
#include "simulator/core/state.h"

namespace sim {

struct Scene {
  Particles p;
  Box box;
  Walls walls;
};

Scene generate_scene(const Config& c, Rng& rng);
Scene scene_from_file(Config& c);
// The state of a checkpoint as a start configuration (x and y folded into the box).
StartConfig start_config_of_checkpoint(const std::string& path);

// The state as a start configuration (types 1, 2 mobile; 3 bottom wall; 4 top wall), for
// write_lammps_data / write_extxyz: mobile densities from mass and radius, wall spheres given
// density wall_density and their wall's velocity, x and y folded into the box, z bounds one d
// beyond the walls.

StartConfig to_start_config(const Particles& p, const Box& box, const Walls& w, double d, double wall_density = 1000.0);

}  // namespace sim
