// bench/bench_lammps.cpp -- LAMMPS (bench/lammps/in.paper_bench) on bench_paper's prepared
// state: the state as a LAMMPS data file, runs on 1 or more MPI ranks, their loop times as rows.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_paper.h"
#include "common/text.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"
#include "simulator/start/start_file.h"

using namespace sim;

namespace bench {

namespace {

bool on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string f = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (access(f.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last n lines of text.
std::string last_lines(const std::string& text, int n) {
  std::size_t start = text.size();
  if (start > 0 && text[start - 1] == '\n') --start;  // the end of the last line
  for (int k = 0; k < n; ++k) {
    const std::size_t nl = start == 0 ? std::string::npos : text.rfind('\n', start - 1);
    if (nl == std::string::npos) return text;
    start = nl;
  }
  return text.substr(start + 1);
}

// text with each line prefixed.
std::string indented(const std::string& text, const std::string& prefix) {
  std::string out;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) out += prefix + line + "\n";
  return out;
}

}  // namespace

// The prepared state as a LAMMPS data file, walls moving as in the shear.
void write_lammps_state(const formats::CheckpointData& ck, const Config& c, const std::string& path) {
  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  set_shearing(w, c.wall_speed);
  write_lammps_data(path, to_start_config(p, box, w, c.d), UnitSystem::si, "bench_paper state");
}

namespace {

struct LammpsLoop {
  double seconds = 0;
  int procs = 0;
  long steps = 0;
  long atoms = 0;
  long builds = -1;
};

// LAMMPS's "Loop time of T on P procs for S steps with A atoms" and "Neighbor list builds = B".
std::optional<LammpsLoop> parse_lammps_screen(const std::string& text) {
  LammpsLoop l;
  const std::size_t at = text.find("Loop time of ");
  if (at == std::string::npos ||
      std::sscanf(text.c_str() + at, "Loop time of %lf on %d procs for %ld steps with %ld atoms", &l.seconds, &l.procs,
                  &l.steps, &l.atoms) != 4)
    return std::nullopt;
  if (const std::size_t nb = text.find("Neighbor list builds = "); nb != std::string::npos)
    std::sscanf(text.c_str() + nb, "Neighbor list builds = %ld", &l.builds);
  return l;
}

struct LammpsSetup {
  std::string script;    // bench/lammps/in.paper_bench
  std::string datafile;  // the state
  std::string workdir;   // screen and output files
  long block = 0;        // steps per run
  double dt = 0;
  long n_atoms = 0;
};

// The command of one LAMMPS run on `ranks` ranks (1: lmp alone, no mpirun).
std::string lammps_command(const LammpsSetup& s, int ranks, bool oversubscribe, const std::string& screen) {
  std::string cmd;
  if (ranks > 1) {
    cmd = "mpirun ";
    if (geteuid() == 0) cmd += "--allow-run-as-root ";
    if (oversubscribe) cmd += "--oversubscribe ";
    cmd += "-np " + std::to_string(ranks) + " ";
  }
  return cmd + "lmp -in " + shell_quote(s.script) + " -var datafile " + shell_quote(s.datafile) + " -var nsteps " +
         std::to_string(s.block) + " -var dt " + common::exact_text(s.dt) + " -var thermo_every " + std::to_string(s.block) +
         " -log none -screen " + shell_quote(screen);
}

// One LAMMPS run; the loop it reports, or the reason it has none.
std::optional<LammpsLoop> run_lammps_once(const LammpsSetup& s, int ranks, bool oversubscribe, std::string& why) {
  const std::string screen = s.workdir + "/screen." + std::to_string(ranks) + ".txt";
  const std::string out = s.workdir + "/out." + std::to_string(ranks) + ".txt";
  const std::string cmd = lammps_command(s, ranks, oversubscribe, screen) + " >" + shell_quote(out) + " 2>&1";
  std::filesystem::remove(screen);
  const int status = std::system(cmd.c_str());
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    why = "'" + cmd + "' failed (status " + std::to_string(status) + "), its last output lines:\n" +
          indented(last_lines(read_text(out), 6) + last_lines(read_text(screen), 6), "#   ");
    return std::nullopt;
  }
  auto loop = parse_lammps_screen(read_text(screen));
  if (!loop) {
    why = "no 'Loop time of' line in " + screen;
  } else if (loop->procs != ranks || loop->steps != s.block || loop->atoms != s.n_atoms) {
    why = "LAMMPS ran " + std::to_string(loop->steps) + " steps with " + std::to_string(loop->atoms) + " atoms on " +
          std::to_string(loop->procs) + " procs, expected " + std::to_string(s.block) + ", " +
          std::to_string(s.n_atoms) + ", " + std::to_string(ranks);
    loop.reset();
  }
  return loop;
}

// LAMMPS on `ranks` ranks, `repeats` runs of s.block steps, the fastest counting.
std::optional<Row> time_lammps(const LammpsSetup& s, int ranks, long repeats, std::size_t n_mobile) {
  std::fprintf(stderr, "bench_paper: timing LAMMPS on %d rank(s)\n", ranks);
  bool oversubscribe = false;
  double best = 1e300;
  long long builds = 0;
  for (long rep = 0; rep < repeats; ++rep) {
    std::string why;
    auto loop = run_lammps_once(s, ranks, oversubscribe, why);
    if (!loop && rep == 0 && ranks > 1) {
      // Open MPI refuses more ranks than it counts slots (cores) unless told otherwise.
      std::string why2;
      loop = run_lammps_once(s, ranks, true, why2);
      if (loop) oversubscribe = true;
    }
    if (!loop) {
      if (!why.empty() && why.back() == '\n') why.pop_back();
      std::printf("# LAMMPS on %d rank(s) skipped: %s\n", ranks, why.c_str());
      return std::nullopt;
    }
    best = std::min(best, loop->seconds);
    builds = loop->builds < 0 || builds < 0 ? -1 : builds + loop->builds;
  }
  Row r("LAMMPS", "ch", "gran/hertz/history", ranks);
  r.us = 1e6 * best / (static_cast<double>(s.block) * static_cast<double>(n_mobile));
  r.builds = builds;
  if (oversubscribe) r.note = "mpirun --oversubscribe";
  return r;
}

// A fresh temporary directory.
std::string make_temp_dir() {
  std::string tmpl = (std::filesystem::temp_directory_path() / "bench_paper.XXXXXX").string();
  if (!mkdtemp(tmpl.data())) throw std::runtime_error(std::string("mkdtemp failed: ") + std::strerror(errno));
  return tmpl;
}

}  // namespace

// LAMMPS's rows, one per rank count, in a fresh temporary directory (dir); keep is set when a
// run failed, so that its files stay for a look.
std::vector<Row> time_lammps_all(const formats::CheckpointData& ck, const Config& c, const std::vector<int>& ranks,
                                 long block, long repeats, std::string& dir, bool& keep) {
  if (!on_path("lmp")) {
    std::printf("# LAMMPS rows skipped: no lmp on PATH (Debian: apt-get install lammps)\n");
    return {};
  }
  dir = make_temp_dir();
  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  LammpsSetup s;
  s.script = std::string(SOURCE_DIR) + "/bench/lammps/in.paper_bench";
  s.datafile = dir + "/state.data";
  s.workdir = dir;
  s.block = block;
  s.dt = c.dt;
  s.n_atoms = static_cast<long>(p.size());
  write_lammps_state(ck, c, s.datafile);
  std::printf("# LAMMPS: %s\n#   (skin 0.2 d from the script; its Loop time, set-up excluded)\n",
              lammps_command(s, 1, false, "SCREEN").c_str());
  std::vector<Row> rows;
  for (int n : ranks) {
    if (n > 1 && !on_path("mpirun")) {
      std::printf("# LAMMPS on %d ranks skipped: no mpirun on PATH\n", n);
      continue;
    }
    const std::optional<Row> r = time_lammps(s, n, repeats, p.n_mobile);
    if (r) rows.push_back(*r);
    keep = keep || !r;
  }
  return rows;
}

}  // namespace bench
