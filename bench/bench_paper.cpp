// bench_paper -- speed of the force loop on the paper's scene (SPEC section 2 defaults).
//
// Prepares the paper scene at phi = 0.671 once (generate, compress, relax; cached as a
// checkpoint next to the binary), then from that same state shears for a fixed number of
// steps with each contact law and prints microseconds per particle-step, contacts per
// particle and neighbour-list builds, with each law's ratio to the CH figure of the same run.
// Usage: bench_paper [--steps N] [--repeats R] [--state PATH] [--threads-list 1,2] [--export-lammps FILE]
// Each case runs N steps in R blocks and reports the fastest block (min over repeats).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "formats/checkpoint.h"
#include "simulator/app/run.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"

using namespace sim;

int main(int argc, char** argv) {
  long steps = 20000;
  std::string state = "bench_paper_state.ckpt.h5";
  std::vector<int> threads = {1, 2};
  int repeats = 5;
  std::string export_path;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--steps")) steps = std::stol(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--repeats")) repeats = std::max(1, std::stoi(argv[a + 1]));
    else if (!std::strcmp(argv[a], "--state")) state = argv[a + 1];
    else if (!std::strcmp(argv[a], "--export-lammps")) export_path = argv[a + 1];
    else if (!std::strcmp(argv[a], "--threads-list")) {
      threads.clear();
      std::string s = argv[a + 1];
      for (std::size_t p = 0; p < s.size();) {
        const std::size_t q = s.find(',', p);
        threads.push_back(std::stoi(s.substr(p, q - p)));
        p = q == std::string::npos ? s.size() : q + 1;
      }
    }
  }
  try {
    const std::string ini = std::string(SOURCE_DIR) + "/simulator/scenes/paper.ini";
    if (!std::filesystem::exists(state)) {
      std::fprintf(stderr, "bench_paper: preparing the paper scene once (cached in %s)\n", state.c_str());
      std::vector<std::string> args = {"shearsim", "--config", ini, "--protocol.strain_target=0",
                                       "--output.sample_every=0", "--output.snapshot_every=0",
                                       "--output.checkpoint=" + state, "--output.progress_seconds=30",
                                       "--protocol.compress_speed=0.05"};
      std::vector<const char*> av;
      for (auto& s : args) av.push_back(s.c_str());
      run_simulation(parse_command_line(static_cast<int>(av.size()), av.data()));
    }
    const formats::CheckpointData ck = formats::read_checkpoint(state);
    Config c = parse_ini_text(ck.config_text, {}, nullptr);
    if (!export_path.empty()) {
      // The same state for LAMMPS (bench/lammps/in.paper_bench), walls moving as in the shear.
      Particles p;
      Box box;
      Walls w;
      from_checkpoint(ck, p, box, w);
      w.bottom_vx = -0.5 * c.wall_speed;
      w.top_vx = 0.5 * c.wall_speed;
      write_lammps_data(export_path, to_start_config(p, box, w, c.d), UnitSystem::si, "bench_paper state");
      std::printf("wrote %s\n", export_path.c_str());
    }
    std::printf("paper scene phi = %.3f, %lld mobile spheres, dt = %g s, %ld steps per case\n", c.phi,
                static_cast<long long>(ck.n_mobile), c.dt, steps);
    std::printf("%-14s %8s %16s %13s %10s %10s\n", "law", "threads", "us/particle-step", "contacts/ptcl",
                "nbr builds", "ratio");
    double baseline = 0;
    for (int nt : threads) {
#ifndef _OPENMP
      if (nt != 1) continue;
#endif
#ifdef SHEARSIM_CH_ONLY
      const std::vector<std::string> cases = {"ch"};
#else
      // "ch+tally": the per-sample statistics every step, i.e. what samples and snapshots
      // cost on the steps that have them; on all other steps a run pays nothing for them.
      const std::vector<std::string> cases = {"ch", "sh", "frictionless", "ch+tally"};
#endif
      for (const std::string& name : cases) {
        const bool tally_every_step = name == "ch+tally";
        const std::string model = tally_every_step ? "ch" : name;
        Particles p;
        Box box;
        Walls w;
        from_checkpoint(ck, p, box, w);
        ContactParams cp = c.contact;
        cp.model = model;
        auto e = make_engine(std::move(p), box, w, c.dt, c.skin, c.max_overlap_ratio, cp);
        e->n_threads = nt;
        restore_engine(*e, ck);
        e->walls.bottom_vx = -0.5 * c.wall_speed;
        e->walls.top_vx = 0.5 * c.wall_speed;
        const std::int64_t b0 = e->list.n_builds();
        // The same steps in `repeats` timed blocks; the fastest block is the figure (the
        // others carry the noise of a shared machine).
        double sec = 1e300;
        for (int rep = 0; rep < repeats; ++rep) {
          const auto t0 = std::chrono::steady_clock::now();
          for (long s = 0; s < steps / repeats; ++s) e->step(tally_every_step, nullptr);
          sec = std::min(sec, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        }
        sec *= static_cast<double>(repeats);
        e->step(true, nullptr);
        const double us = 1e6 * sec / (static_cast<double>(steps) * static_cast<double>(e->p.n_mobile));
        if (baseline == 0) baseline = us;
        const double cpp = static_cast<double>(2 * e->tally.n_contacts - e->tally.n_wall_contacts) /
                           static_cast<double>(e->p.n_mobile);
        std::printf("%-14s %8d %16.4f %13.3f %10lld %10.3f\n", name.c_str(), nt, us, cpp,
                    static_cast<long long>(e->list.n_builds() - b0), us / baseline);
      }
    }
    std::printf("ratio: time per particle-step relative to CH on the first thread count in this run\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_paper: %s\n", e.what());
    return 1;
  }
}
