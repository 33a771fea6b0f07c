// simulator/config/option_table.cpp -- see option_table.h.
#include "simulator/config/option_table.h"

#include <string>

#include "simulator/contact/scenes.h"

namespace sim {
namespace {

// scene, contact, protocol, integration, neighbour and limits
std::vector<OptionSpec> physics_options(Config& c) {
  static const std::string law_names = contact::Laws::names(" | ");
  static const std::string compress_names = "same | " + law_names;
  static const std::string law_help = "friction law: " + contact::Laws::descriptions();
  ContactParams& k = c.contact;
  return {
      {"scene.phi", &c.phi, "1", "(0, 0.9)", "packing fraction in scene.phi_convention; sets Z0"},
      {"scene.phi_convention", &c.phi_convention, "", "paper | mobile",
       "paper: phi = (V_mobile + half of every wall sphere) / (X0 Y0 Z0), as the paper counts; "
       "mobile: phi = V_mobile / (X0 Y0 Z0)"},
      {"scene.n_small", &c.n_small, "1", ">= 0", "N_A, spheres of diameter 0.9 d"},
      {"scene.n_large", &c.n_large, "1", ">= 0", "N_B, spheres of diameter 1.1 d"},
      {"scene.d", &c.d, "m", "> 0", "wall-sphere diameter, lattice spacing and length unit l"},
      {"scene.box_x", &c.box_x, "m", "multiple of d, > 2 cut-off", "periodic span X0"},
      {"scene.box_y", &c.box_y, "m", "multiple of d, > 2 cut-off", "periodic span Y0"},
      {"scene.mass", &c.mass, "kg", "> 0", "mass of every mobile sphere"},
      {"contact.model", &k.model, "", law_names.c_str(), law_help.c_str()},
      {"contact.k_n", &k.k_n, "Pa", "> 0", "K_N, Hertz normal modulus"},
      {"contact.k_t", &k.k_t, "Pa", "> 0", "K_T, tangential modulus"},
      {"contact.tau", &k.tau, "s", ">= 0", "normal damping time"},
      {"contact.mu0", &k.mu0, "1", "> 0", "Coulomb mu0 (ch) or plateau mu(0) (sh)"},
      {"contact.v_c", &k.v_c, "m/s", "> 0 (sh, unless slipperiness)", "Stribeck threshold speed Vc"},
      {"contact.slipperiness", &c.slipperiness, "1", ">= 0 (0: use v_c)",
       "Sl = (d gdot / Vc)^alpha; sets Vc (a contact.v_c given without it is used instead)"},
      {"contact.alpha", &k.alpha, "1", "> 0", "Stribeck exponent"},
      {"contact.limit_damping", &k.limit_damping, "", "true | false", "clamp attractive normal forces to 0"},
      {"protocol.seed", &c.seed, "1", ">= 0", "seed of the random placement"},
      {"protocol.phi_init", &c.phi_init, "1", "(0, 0.35]",
       "mobile-sphere packing fraction of the oversized placement box"},
      {"protocol.compress_speed", &c.compress_speed, "m/s", "> 0", "top-wall speed while compressing/dilating"},
      {"protocol.compress_model", &c.compress_model, "", compress_names.c_str(),
       "contact law during the compression (same = contact.model); frictionless packs denser before jamming"},
      {"protocol.relax_time", &c.relax_time, "s", ">= 0", "rest at Z0 after compressing"},
      {"protocol.decorrelate_cycles", &c.decorrelate_cycles, "1", ">= 0", "dilate-shear-compress cycles before the shear"},
      {"protocol.decorrelate_strain", &c.decorrelate_strain, "1", "> 0", "shear strain of one cycle"},
      {"protocol.decorrelate_dilation", &c.decorrelate_dilation, "1", "(0, 1)", "relative opening of Z0 in a cycle"},
      {"protocol.wall_speed", &c.wall_speed, "m/s", "> 0", "U, relative speed of the walls (each moves U/2)"},
      {"protocol.strain_target", &c.strain_target, "1", ">= 0", "strain of the final shear stage"},
      {"integration.dt", &c.dt_text, "s", "> 0, below the stability limit; or auto",
       "time step of the shear stage; auto: dt_safety times the largest stable dt, planned per sample "
       "interval of output.sample_strain"},
      {"integration.dt_prepare", &c.dt_prepare, "s", ">= 0 (0: = dt; > 0 with dt = auto)",
       "time step of the preparation stages"},
      {"integration.dt_safety", &c.dt_safety, "1", "(0, 1)", "dt = auto: fraction of the largest stable dt"},
      {"integration.dt_max", &c.dt_max, "s", ">= 0 (0: the single-contact limit at the overlap bound)",
       "dt = auto: the largest dt taken"},
      {"neighbour.skin", &c.skin, "m", "> 0", "Verlet skin"},
      {"limits.max_overlap_ratio", &c.max_overlap_ratio, "1", "(0, 1)", "stop when delta / min(R) exceeds it"},
      {"limits.monitor_every", &c.monitor_every, "steps", ">= 1",
       "interval of the contact-network stability check (summed stiffness and damping per sphere)"},
  };
}

// output, trigger, start and run
std::vector<OptionSpec> output_options(Config& c) {
  return {
      {"output.file", &c.output, "", "path", "HDF5 record"},
      {"output.sample_every", &c.sample_every, "steps", ">= 0 (0: none)",
       "interval of the time series (with dt = auto: of the preparation stages)"},
      {"output.sample_strain", &c.sample_strain, "1", "> 0 with dt = auto, else 0",
       "dt = auto: strain between the shear stage's samples"},
      {"output.snapshot_every", &c.snapshot_every, "steps", ">= 0 (0: none)", "interval of full snapshots"},
      {"output.event_snapshot_every", &c.event_snapshot_every, "steps", ">= 0 (0: no event windows)",
       "interval of the shear stage's held snapshots, written only around the trigger's quakes"},
      {"output.event_window_before", &c.event_window_before, "1", ">= 0",
       "strain of held snapshots written when the trigger fires"},
      {"output.event_window_after", &c.event_window_after, "1", ">= 0", "strain of snapshots written after it"},
      {"output.checkpoint_every", &c.checkpoint_every, "steps", ">= 0 (0: stage ends only)", "interval of checkpoints"},
      {"output.checkpoint", &c.checkpoint, "", "path", "checkpoint file (default <file>.ckpt.h5)"},
      {"output.progress_seconds", &c.progress_seconds, "s", ">= 0 (0: quiet)", "wall time between progress lines"},
      {"output.async_writer", &c.async_writer, "", "true | false",
       "write the record on a thread of its own, so that a step only copies a snapshot (the same file either way)"},
      {"trigger.dt_q", &c.trigger_dt_q, "1", "> 0", "event windows: strain of the trigger's n_C increments"},
      {"trigger.threshold", &c.trigger_threshold, "1", "> 0",
       "event windows: jump in noise scales (1.4826 running MAD of dn_C) that fires the trigger"},
      {"trigger.merge_gap", &c.trigger_merge_gap, "1", ">= 0", "event windows: strain within which same-sign jumps are one"},
      {"trigger.history", &c.trigger_history, "1", "10 to 1000000", "event windows: increments of the running median and MAD"},
      {"trigger.warmup", &c.trigger_warmup, "1", "10 to trigger.history",
       "event windows: increments seen before the trigger may fire"},
      {"start.file", &c.start_file, "", "path", "start from this packing instead of generating one"},
      {"start.format", &c.start_format, "", "lammps | extxyz | checkpoint",
       "format of start.file (checkpoint: the state of a shearsim checkpoint, e.g. a shared preparation)"},
      {"start.units", &c.start_units, "", "si | cgs", "unit system of a LAMMPS data file"},
      {"start.bottom_type", &c.bottom_type, "1", "atom type", "atom type of the bottom-wall spheres"},
      {"start.top_type", &c.top_type, "1", "atom type", "atom type of the top-wall spheres"},
      {"run.threads", &c.threads, "1", "1 to 32", "threads of the force passes (records bit-identical for any count)"},
      {"run.spin_us", &c.spin_us, "us", ">= 0 (0: sleep at once)", "how long a waiting thread spins before it sleeps"},
  };
}

}  // namespace

std::vector<OptionSpec> option_table(Config& c) {
  std::vector<OptionSpec> t = physics_options(c);
  const std::vector<OptionSpec> o = output_options(c);
  t.insert(t.end(), o.begin(), o.end());
  return t;
}

}  // namespace sim
