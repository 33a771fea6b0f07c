// formats/checkpoint.h -- full simulator state in one HDF5 file, for bit-identical restart.
//
// A checkpoint holds everything the next step depends on: positions (unwrapped), velocities,
// spins, forces and torques of the last evaluation, every contact's tangential history,
// wall kinematics, the random generator state, the protocol stage and step counters, and the
// resolved configuration text. Written to "<path>.tmp" and renamed, so an existing checkpoint
// is never left half-overwritten. Every array carries the SHA-256 of its values and the root
// the SHA-256 of the other scalars; read_checkpoint verifies them and names what differs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/record.h"

namespace formats {

struct CheckpointData {
  std::string creator_version;
  std::string config_text;       // resolved INI the run was started with
  std::string rng_state;         // textual std::mt19937_64 state
  std::int64_t step = 0;         // global step counter
  double time = 0;               // s
  std::int32_t stage = 0;        // protocol stage index
  std::int64_t stage_step = 0;   // steps done inside that stage
  std::int64_t n_mobile = 0;
  // wall kinematics
  double bottom_x_offset = 0, top_x_offset = 0;  // m, displacement of each wall lattice
  double top_z = 0;                              // m, top wall centre plane
  double strain = 0;                             // accumulated shear strain
  // run-integrated energy bookkeeping (same meaning as the observables)
  std::vector<double> accumulators;
  // per-sphere arrays, all spheres (mobile first), flat 3-vectors
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> type;
  std::vector<double> radius, mass;
  std::vector<double> position, velocity, spin, force, torque;
  // tangential histories: pairs (i < j) with xi (3 per pair)
  std::vector<std::int64_t> hist_i, hist_j;
  std::vector<double> hist_xi;
  double box_x = 0, box_y = 0;
  // step control (optional in the file: older checkpoints read as these defaults)
  double dt = 0;                      // s, the next step's dt; 0: take it from config_text
  std::int64_t interval_steps_left = 0;  // integration.dt = auto only
  std::int64_t intervals_done = 0;       // integration.dt = auto only
  // run identity and what the record held when this was written (version 2; older: "" and -1)
  std::string run_id;
  std::int64_t record_samples = -1, record_frames = -1, record_contacts = -1;
  std::int32_t held_slot = -1;  // <path>.held-a.h5 (0) or -b (1) holds the event windows' snapshots; -1: none
};

void write_checkpoint(const std::string& path, const CheckpointData& c);  // throws FormatError
CheckpointData read_checkpoint(const std::string& path);                // throws FormatError

}  // namespace formats
