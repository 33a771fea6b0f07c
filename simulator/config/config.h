// simulator/config/config.h -- every option of shearsim: name, unit, default, allowed range.
//
// Options come from an INI file (sections [scene], [contact], [protocol], [integration],
// [neighbour], [limits], [output], [start], [run]) and from --section.key=value overrides on
// the command line, which win. Units are SI throughout. validate() refuses bad values with a
// message naming the option, the value and the allowed range, before anything runs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/record.h"
#include "simulator/engine/engine.h"

namespace sim {

struct Config {
  // [scene]
  double phi = 0.671;          // packing fraction in the convention below
  std::string phi_convention = "paper";  // paper: wall spheres' halves count; mobile: mobile spheres only
  std::int64_t n_small = 576;  // N_A, diameter 0.9 d
  std::int64_t n_large = 1091; // N_B, diameter 1.1 d
  double d = 0.01;             // m, wall-sphere diameter and length unit l
  double box_x = 0.12;         // m, X0
  double box_y = 0.08;         // m, Y0
  double mass = 1e-3;          // kg, every mobile sphere
  // [contact]
  ContactParams contact;
  double slipperiness = 0.01;  // Sl; if > 0, v_c = d gdot / Sl^(1/alpha). The default makes the
                               // defaults a valid scene (the paper's, SH at Sl = 0.01); a v_c given
                               // without a slipperiness is used as it is (see parse_command_line)
  // [protocol]
  std::int64_t seed = 1;         // >= 0 (an unsigned option would take -1 as 2^64 - 1)
  double phi_init = 0.3;        // packing fraction of the oversized box of the random placement
  double compress_speed = 0.01; // m/s, top-wall speed while compressing or dilating
  std::string compress_model = "same";  // contact law while compressing (same = contact.model)
  double relax_time = 0.1;      // s, rest at Z0 after compressing
  std::int64_t decorrelate_cycles = 0;
  double decorrelate_strain = 1.0;
  double decorrelate_dilation = 0.05;  // relative opening of Z0 during a cycle
  double wall_speed = 1e-3;     // m/s, U (relative wall speed)
  double strain_target = 30;    // shear strain of the final stage
  // [integration]
  std::string dt_text = "1e-5"; // integration.dt as written: seconds, or "auto"
  double dt_prepare = 0;        // s, preparation stages (0: same as dt)
  double dt_safety = 0.5;       // integration.dt = auto: fraction of the stable dt
  double dt_max = 0;            // s, integration.dt = auto: largest dt (0: the limit at the overlap bound)
  // [neighbour]
  double skin = 1e-3;           // m
  // [limits]
  std::int64_t monitor_every = 100;  // steps between checks of the contact-network stability margin
  double max_overlap_ratio = 0.5;   // a guard against blow-up, not a physical limit
  // [output]
  std::string output = "run.h5";
  std::int64_t sample_every = 1000;      // steps; 0 = no time series
  double sample_strain = 0;              // strain between shear-stage samples (integration.dt = auto)
  std::int64_t snapshot_every = 0;       // steps; 0 = no snapshots
  std::int64_t event_snapshot_every = 0; // steps between held snapshots of the shear stage; 0 = no event windows
  double event_window_before = 0.006;    // strain of held snapshots written when the trigger fires (= trigger.dt_q)
  double event_window_after = 0.004;     // strain of snapshots written after it
  std::int64_t checkpoint_every = 0;     // steps; 0 = only at stage ends
  std::string checkpoint = "";           // path; "" = <output>.ckpt.h5
  double progress_seconds = 10;          // s of wall time between progress lines; 0 = quiet
  bool async_writer = true;              // record written by a thread of its own (same file either way)
  // [trigger] the online quake trigger of the event windows (record/quake_trigger.h)
  double trigger_dt_q = 0.006;           // strain of the n_C increments
  double trigger_threshold = 5;          // noise scales (1.4826 running MAD)
  double trigger_merge_gap = 0.003;      // strain within which same-sign jumps are one event
  std::int64_t trigger_history = 2000;   // increments in the running median and MAD
  std::int64_t trigger_warmup = 100;     // increments before the trigger may fire
  // [start]
  std::string start_file = "";           // LAMMPS data or extended XYZ; "" = generate
  std::string start_format = "lammps";   // lammps | extxyz
  std::string start_units = "si";        // si | cgs (LAMMPS data only)
  std::int32_t bottom_type = 3;          // atom type of the bottom-wall spheres in the start file
  std::int32_t top_type = 4;             // atom type of the top-wall spheres in the start file
  // [run]
  std::int32_t threads = 1;              // threads of the force passes (records identical for any count)
  double spin_us = 50;                   // us a waiting thread spins before it sleeps

  // Derived (filled by validate()).
  bool dt_auto = false;  // integration.dt = auto (integrate/step_control.h)
  double dt = 1e-5;      // s, the shear stage's fixed dt (under auto: dt_prepare, the first step's)
  double z0 = 0;         // m
  double phi_paper = 0;  // (V_mobile + V_wall inside the centre planes) / (X0 Y0 Z0)
  double phi_mobile = 0; // V_mobile / (X0 Y0 Z0)
  double shear_rate = 0; // 1/s
};

struct Cli {
  Config config;
  std::string resolved_ini;   // every option with its value, for the record and checkpoint
  std::string resume;         // checkpoint to resume from, "" for a new run
  std::string config_file;    // the --config file, "" if none
  std::string command;        // the command line, for the lock files' holder text
  bool help = false;
  bool dry_run = false;       // --dry-run: validate, print resolved and derived values, exit
  std::string help_text;
};

// Parses argv (and the --config file). Throws std::invalid_argument with a clear message.
Cli parse_command_line(int argc, const char* const* argv);
// Parses an INI text plus overrides (used when resuming from a checkpoint's stored config).
Config parse_ini_text(const std::string& ini, const std::vector<std::string>& overrides, std::string* resolved,
                      const std::string& source = "configuration text");
// Checks ranges and derives z0 and shear_rate. Throws std::invalid_argument.
void validate(Config& c);
// For a law that reads contact.v_c (contact/scenes.h), in the run or in its compression: Vc from
// Sl when contact.slipperiness > 0 (v_c = d gdot / Sl^(1/alpha), gdot = c.shear_rate), then
// refuses a v_c that is not > 0. Nothing for the other laws.
void derive_v_c(Config& c);
// Volume of the generated mobile spheres, and the part of the two generated wall lattices
// between the wall centre planes (half of every wall sphere), m^3.
double mobile_volume(const Config& c);
double wall_volume_inside(const Config& c);
// Parameters with units for the record header.
std::vector<formats::Parameter> parameter_list(const Config& c);

}  // namespace sim
