// tests/simulator/kernel_helpers.h -- what the force kernel tests (test_kernel*.cpp) share: a
// scratch folder per test, a tiny packing prepared and sheared with a given contact law, engines
// on it with either kernel and a thread count, and a step's tally as a list of numbers.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include <gtest/gtest.h>

#include "formats/checkpoint.h"
#include "formats/record.h"
#include "simulator/app/run.h"
#include "simulator/engine/engine.h"
#include "simulator/record/recorder.h"
#include "tests/simulator/run_helpers.h"
#include "tests/simulator/same_state.h"

namespace kerneltest {

namespace fs = std::filesystem;
using namespace sim;

// Own folder per process (CTest runs the tests of this binary in parallel) and per test.
inline fs::path scratch_dir(const std::string& test) {
  const fs::path d = testrun::scratch_in("shearsim_kernel_", test);
  fs::create_directories(d);
  return d;
}

// Removes a test's folder, and the process's folder once it is empty.
inline void clean_up(const fs::path& dir) {
  fs::remove_all(dir);
  std::error_code ec;
  fs::remove(dir.parent_path(), ec);  // fails (and keeps it) while another test's folder is in it
}

inline Cli tiny_cli(const fs::path& dir, const std::string& name, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> args = {"shearsim", "--config", testrun::kTinyScene,
                                   "--output.file=" + (dir / (name + ".h5")).string(),
                                   "--output.checkpoint=" + (dir / (name + ".ckpt.h5")).string()};
  for (const auto& e : extra) args.push_back("--" + e);
  return testrun::command_line(args);
}

// A compressed tiny packing sheared to a small strain with the options in extra (the contact
// law), read back from its checkpoint, as test_lammps_parity.cpp prepares its state. The
// shorter preparation of test_run.cpp's thread test (phi_init 0.35, faster compression) keeps
// the file's run time down.
struct Prepared {
  Config config;
  formats::CheckpointData ck;
};

inline Prepared prepare(const fs::path& dir, std::vector<std::string> extra) {
  std::vector<std::string> opts = {"protocol.strain_target=0.005", "protocol.phi_init=0.35",
                                   "protocol.compress_speed=0.1",  "output.sample_every=0",
                                   "output.snapshot_every=0"};
  opts.insert(opts.end(), extra.begin(), extra.end());
  const Cli cli = tiny_cli(dir, "prepared", opts);
  run_simulation(cli);
  return {cli.config, formats::read_checkpoint((dir / "prepared.ckpt.h5").string())};
}

// An engine on the prepared state, walls shearing at -U/2 and +U/2 as in the shear stage.
inline std::unique_ptr<Engine> engine_from(const Prepared& s, const ContactParams& cp, Engine::Kernel kernel,
                                           int n_threads, bool adaptive = true) {
  return engine_from_checkpoint(s.ck, s.config.dt, s.config.skin, s.config.max_overlap_ratio, cp, [&](Engine& e) {
    set_shearing(e.walls, s.config.wall_speed);
    e.kernel = kernel;
    e.n_threads = n_threads;
    e.adaptive_threads = adaptive;
  });
}

// Every field of a tally, as doubles (the integer fields are small: exact).
inline std::vector<double> tally_fields(const StepTally& t) {
  return {t.e_damping,        t.e_friction,       t.e_tangential,  t.max_sqrt_dr,
          t.max_overlap_ratio, double(t.worst_i),  double(t.worst_j), double(t.n_clamped),
          double(t.n_contacts), double(t.n_wall_contacts), double(t.n_sliding), t.sum_e_n,
          t.sum_e_t,          t.sum_mu};
}

}  // namespace kerneltest
