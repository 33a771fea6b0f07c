// bench/bench_scene.cpp -- bench_paper's prepared state (the paper scene, made once and cached
// as a checkpoint) and our timings on engines restored from it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_paper.h"
#include "simulator/app/run.h"
#include "simulator/record/recorder.h"

using namespace sim;

namespace bench {

// The paper scene generated, compressed and relaxed, then sheared to strain 0.2 at U = 1 cm/s
// and dt = 8e-5 s (the regime campaign's settings at phi 0.671, a few seconds), its checkpoint
// written to state. Timing a state that has been sheared matters: from rest few contacts slide,
// so a kernel that branches on the Coulomb cap predicts its branches there and looks faster than
// it is in a run (the scalar pair pass took 0.1 us per particle-step from rest, 0.19 in a run).
void prepare_state(const std::string& state) {
  const std::string ini = std::string(SOURCE_DIR) + "/simulator/scenes/paper.ini";
  std::fprintf(stderr, "bench_paper: preparing the paper scene once (cached in %s)\n", state.c_str());
  std::vector<std::string> args = {"shearsim",
                                   "--config",
                                   ini,
                                   "--protocol.strain_target=0.2",
                                   "--protocol.wall_speed=0.01",
                                   "--integration.dt=8e-5",
                                   "--integration.dt_prepare=5e-5",
                                   "--output.sample_every=0",
                                   "--output.snapshot_every=0",
                                   "--output.checkpoint=" + state,
                                   "--output.progress_seconds=30",
                                   "--protocol.compress_speed=0.05"};
  std::vector<const char*> av;
  for (auto& s : args) av.push_back(s.c_str());
  run_simulation(parse_command_line(static_cast<int>(av.size()), av.data()));
}

bool g_fixed_threads = false;

// The prepared state as an engine shearing at the scene's wall speed.
std::unique_ptr<Engine> sheared_engine(const formats::CheckpointData& ck, const Config& c, const std::string& model,
                                       int n_threads, Engine::Kernel kernel) {
  ContactParams cp = c.contact;
  cp.model = model;
  auto e = engine_from_checkpoint(ck, c.dt, c.skin, c.max_overlap_ratio, cp, [&](Engine& m) {
    m.n_threads = n_threads;
    m.kernel = kernel;
    m.adaptive_threads = !g_fixed_threads;
  });
  set_shearing(e->walls, c.wall_speed);
  return e;
}

namespace {

const char* kernel_name(Engine::Kernel k) { return k == Engine::Kernel::fast ? "fast" : "reference"; }

}  // namespace

// The laws timed (and checked for identity), "ch+tally" being CH with the per-sample
// statistics every step, i.e. what samples and snapshots cost on the steps that have them
// (on all other steps a run pays nothing for them).
std::vector<std::string> timed_cases() {
#ifdef SHEARSIM_CH_ONLY
  return {"ch"};
#else
  return {"ch", "sh", "frictionless", "ch+tally"};
#endif
}

Row time_ours(const formats::CheckpointData& ck, const Config& c, const std::string& name, int nt,
              Engine::Kernel kernel, long block, long repeats) {
  std::fprintf(stderr, "bench_paper: timing %s, %s kernel, %d thread(s)\n", name.c_str(), kernel_name(kernel), nt);
  const bool tally_every_step = name == "ch+tally";
  auto e = sheared_engine(ck, c, tally_every_step ? "ch" : name, nt, kernel);
  const std::int64_t b0 = e->list.n_builds();
  // The same steps in `repeats` timed blocks; the fastest block is the figure (the others
  // carry the noise of a shared machine).
  double sec = 1e300;
  for (long rep = 0; rep < repeats; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long s = 0; s < block; ++s) e->step(tally_every_step, nullptr);
    sec = std::min(sec, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  Row r("ours", name, kernel_name(kernel), nt);
  r.builds = e->list.n_builds() - b0;
  if (nt > 1 && kernel == Engine::Kernel::fast) {
    const double all = static_cast<double>(e->steps_parallel() + e->steps_serial());
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.0f%% of steps on 1 thread", 100.0 * static_cast<double>(e->steps_serial()) / all);
    r.note = buf;
  }
  e->step(true, nullptr);  // for the contact count, untimed
  r.us = 1e6 * sec / (static_cast<double>(block) * static_cast<double>(e->p.n_mobile));
  r.contacts =
      static_cast<double>(2 * e->tally.n_contacts - e->tally.n_wall_contacts) / static_cast<double>(e->p.n_mobile);
  return r;
}

}  // namespace bench
