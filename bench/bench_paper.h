// bench/bench_paper.h -- the parts of bench_paper (main and options: bench_paper.cpp): the
// prepared state and our timings (bench_scene.cpp), LAMMPS on the same state
// (bench_lammps.cpp), record identity across thread counts (bench_identity.cpp), and what is
// printed about the run and its table (bench_report.cpp).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "formats/checkpoint.h"
#include "simulator/config/config.h"
#include "simulator/engine/engine.h"

namespace bench {

struct Options {
  long steps = 20000;
  long repeats = 5;
  std::string state = "bench_paper_sheared.ckpt.h5";
  std::vector<int> threads = {1, 2};
  std::string export_path;
  bool lammps = true;
  bool busy = false;
  bool fixed_threads = false;
  long identity_steps = 2000;
};

// One row of the table: a timed case, ours or LAMMPS's.
struct Row {
  Row(std::string code_, std::string law_, std::string kernel_, int par_)
      : code(std::move(code_)), law(std::move(law_)), kernel(std::move(kernel_)), par(par_) {}
  std::string code;    // "ours" or "LAMMPS"
  std::string law;     // "ch", "sh", "frictionless", "ch+tally"
  std::string kernel;  // ours: fast or reference; LAMMPS: its pair style
  int par = 1;         // threads (ours) or MPI ranks (LAMMPS)
  double us = 0;       // microseconds per mobile-particle-step
  // Contacts per mobile sphere (NaN: not known), neighbour-list builds (-1: not known).
  double contacts = std::numeric_limits<double>::quiet_NaN();
  long long builds = -1;
  std::string note;
};

// bench_scene.cpp
extern bool g_fixed_threads;  // --fixed-threads
void prepare_state(const std::string& state);
std::unique_ptr<sim::Engine> sheared_engine(const formats::CheckpointData& ck, const sim::Config& c,
                                            const std::string& model, int n_threads, sim::Engine::Kernel kernel);
std::vector<std::string> timed_cases();
Row time_ours(const formats::CheckpointData& ck, const sim::Config& c, const std::string& name, int nt,
              sim::Engine::Kernel kernel, long block, long repeats);

// bench_lammps.cpp
void write_lammps_state(const formats::CheckpointData& ck, const sim::Config& c, const std::string& path);
std::vector<Row> time_lammps_all(const formats::CheckpointData& ck, const sim::Config& c, const std::vector<int>& ranks,
                                 long block, long repeats, std::string& dir, bool& keep);

// bench_identity.cpp
void check_identity(const formats::CheckpointData& ck, const sim::Config& c, std::vector<int> threads, long steps);

// bench_report.cpp
std::string shell_quote(const std::string& s);
void print_context(int argc, char** argv, const Options& o);
void print_table(const std::vector<Row>& rows);

}  // namespace bench
