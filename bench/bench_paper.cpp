// bench_paper -- speed of the force loop on the paper's scene (SPEC section 2 defaults),
// against LAMMPS on the same state, in one run.
//
// Prepares the paper scene at phi = 0.671 once (generate, compress, relax; cached as the
// checkpoint --state, by default bench_paper_state.ckpt.h5 in the working directory), then from that same state:
//   1. shears for a fixed number of steps with each contact law and thread count (production
//      kernel), and CH on 1 thread with the reference kernel, and prints microseconds per
//      particle-step, contacts per particle and neighbour-list builds;
//   2. runs LAMMPS (bench/lammps/in.paper_bench) on the same state, dt and step count, on as
//      many MPI ranks as there are thread counts, when `lmp` is on PATH;
//   3. prints each of our rows relative to LAMMPS on as many ranks as threads, and relative
//      to our reference kernel on 1 thread;
//   4. checks that the record does not depend on the thread count: a fixed number of steps
//      from the restored state with each thread count, compared bit for bit.
// Each case runs N steps in R blocks and reports the fastest block (min over repeats);
// LAMMPS likewise runs R times for N/R steps. `bench_paper --help` lists the options.
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "formats/checkpoint.h"
#include "simulator/app/run.h"
#include "simulator/kernel/fast_forces.h"
#include "simulator/protocol/scene.h"
#include "simulator/record/recorder.h"

#ifndef BENCH_COMPILER
#define BENCH_COMPILER "unknown compiler"
#endif
#ifndef BENCH_CXX_FLAGS
#define BENCH_CXX_FLAGS "unknown"
#endif
#ifndef BENCH_BUILD_TYPE
#define BENCH_BUILD_TYPE "unknown"
#endif

using namespace sim;

namespace {

// ---------------------------------------------------------------------------------------------
// Command line

struct Options {
  long steps = 20000;
  long repeats = 5;
  std::string state = "bench_paper_state.ckpt.h5";
  std::vector<int> threads = {1, 2};
  std::string export_path;
  bool lammps = true;
  bool busy = false;
  bool fixed_threads = false;
  long identity_steps = 2000;
};

constexpr const char* kUsage =
    "usage: bench_paper [options]\n"
    "Times the force loop on the paper's scene, ours and LAMMPS's, from one prepared state.\n"
    "  --steps N            timed steps per case, run in R blocks (default 20000)\n"
    "  --repeats R          blocks per case; the fastest block counts (default 5)\n"
    "  --state PATH         the prepared state; made and cached there if missing\n"
    "                       (default bench_paper_state.ckpt.h5, a few minutes to make)\n"
    "  --threads-list L     comma-separated thread counts, also LAMMPS's rank counts (default 1,2)\n"
    "  --export-lammps FILE also write the state as a LAMMPS data file to FILE\n"
    "  --no-lammps          skip the LAMMPS rows (by default they run when lmp is on PATH)\n"
    "  --busy               keep a child process spinning on a core while timing\n"
    "  --fixed-threads      never fall back to one thread (turns the contention probe off)\n"
    "  --isa NAME           pair pass instruction set: portable, v3 (AVX2) or v4 (AVX-512); default the best\n"
    "  --identity-steps N   steps of the thread-count identity check (default 2000, 0 skips)\n"
    "  --help               this text\n"
    "Options take their value as the next argument or after '=' (--steps=2000).\n";

[[noreturn]] void bad_usage(const std::string& what) {
  std::fprintf(stderr, "bench_paper: %s (bench_paper --help lists the options)\n", what.c_str());
  std::exit(2);
}

long parse_whole(const std::string& opt, const std::string& text, long min) {
  long v = 0;
  const char* end = text.data() + text.size();
  const auto [stop, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || stop != end || v < min)
    bad_usage(opt + " needs a whole number >= " + std::to_string(min) + ", got '" + text + "'");
  return v;
}

std::vector<int> parse_thread_list(const std::string& opt, const std::string& text) {
  std::vector<int> out;
  for (std::size_t p = 0;;) {
    const std::size_t q = text.find(',', p);
    out.push_back(static_cast<int>(parse_whole(opt + " (list '" + text + "')", text.substr(p, q - p), 1)));
    if (q == std::string::npos) return out;
    p = q + 1;
  }
}

Options parse_options(int argc, char** argv) {
  Options o;
  for (int a = 1; a < argc; ++a) {
    std::string opt = argv[a];
    std::optional<std::string> inline_value;
    if (const std::size_t eq = opt.find('='); opt.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = opt.substr(eq + 1);
      opt.resize(eq);
    }
    const auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (a + 1 >= argc || std::strncmp(argv[a + 1], "--", 2) == 0) bad_usage("option " + opt + " needs a value");
      return argv[++a];
    };
    const auto flag = [&] {
      if (inline_value) bad_usage("option " + opt + " takes no value");
      return true;
    };
    if (opt == "--help" || opt == "-h") {
      flag();
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (opt == "--steps") {
      o.steps = parse_whole(opt, value(), 1);
    } else if (opt == "--repeats") {
      o.repeats = parse_whole(opt, value(), 1);
    } else if (opt == "--state") {
      o.state = value();
    } else if (opt == "--threads-list") {
      o.threads = parse_thread_list(opt, value());
    } else if (opt == "--export-lammps") {
      o.export_path = value();
    } else if (opt == "--no-lammps") {
      o.lammps = !flag();
    } else if (opt == "--busy") {
      o.busy = flag();
    } else if (opt == "--isa") {
      const std::string v = value();
      if (v == "portable") force_kernel_isa(KernelIsa::portable);
      else if (v == "v3") force_kernel_isa(KernelIsa::v3);
      else if (v == "v4") force_kernel_isa(KernelIsa::v4);
      else bad_usage("--isa must be portable, v3 or v4 (got '" + v + "')");
    } else if (opt == "--fixed-threads") {
      o.fixed_threads = flag();
    } else if (opt == "--identity-steps") {
      o.identity_steps = parse_whole(opt, value(), 0);
    } else {
      bad_usage("unknown option '" + std::string(argv[a]) + "'");
    }
  }
  if (o.steps < o.repeats)
    bad_usage("--steps " + std::to_string(o.steps) + " is fewer than --repeats " + std::to_string(o.repeats));
  return o;
}

// ---------------------------------------------------------------------------------------------
// What a pasted output needs to be read alone

// A word as the shell reads it back.
std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && s.find_first_not_of(
                                       "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                       "0123456789_./=:,+-@%") == std::string::npos;
  if (plain) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int a = 0; a < argc; ++a) {
    if (a > 0) s += ' ';
    s += shell_quote(argv[a]);
  }
  return s;
}

// First "key : value" of a /proc file, or "" if none.
std::string proc_field(const char* path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
  }
  return "";
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string a, b, c;
  in >> a >> b >> c;
  return in ? a + " " + b + " " + c : "unknown";
}

void print_context(int argc, char** argv, const Options& o) {
  const std::string cpu = proc_field("/proc/cpuinfo", "model name");
  std::printf("# command: %s\n", command_line(argc, argv).c_str());
  std::printf("# cpu: %s, %ld logical CPUs online, load average %s\n", cpu.empty() ? "unknown" : cpu.c_str(),
              sysconf(_SC_NPROCESSORS_ONLN), load_average().c_str());
  std::printf("# build: %s, %s, flags '%s'\n", BENCH_COMPILER, BENCH_BUILD_TYPE, BENCH_CXX_FLAGS);
#ifdef SHEARSIM_CH_ONLY
  std::printf("# build has SHEARSIM_CH_ONLY: CH alone\n");
#endif
  std::printf("# production kernel's pair pass: %s (best on this CPU: %s)\n", kernel_isa_name(kernel_isa()),
              kernel_isa_name(best_kernel_isa()));
  std::printf("# busy process: %s\n", o.busy ? "yes, one child spinning while timing (--busy)" : "none");
}

// ---------------------------------------------------------------------------------------------
// --busy: a child process that spins on a core while the timings run

class BusyProcess {
 public:
  BusyProcess() {
    std::fflush(nullptr);
    const pid_t parent = getpid();
    m_pid = fork();
    if (m_pid < 0) throw std::runtime_error(std::string("--busy: fork failed: ") + std::strerror(errno));
    if (m_pid == 0) {
      // Die with the parent however it ends (a kill -9 included).
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(0);
      volatile unsigned long n = 0;
      for (;;) {
        n = n + 1;
      }
    }
  }
  BusyProcess(const BusyProcess&) = delete;
  BusyProcess& operator=(const BusyProcess&) = delete;
  ~BusyProcess() { stop(); }
  void stop() {
    if (m_pid <= 0) return;
    kill(m_pid, SIGKILL);
    waitpid(m_pid, nullptr, 0);
    m_pid = -1;
  }
  pid_t pid() const { return m_pid; }

 private:
  pid_t m_pid = -1;
};

// ---------------------------------------------------------------------------------------------
// Our timings

bool g_fixed_threads = false;  // --fixed-threads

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

const char* kernel_name(Engine::Kernel k) { return k == Engine::Kernel::fast ? "fast" : "reference"; }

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

// ---------------------------------------------------------------------------------------------
// LAMMPS on the same state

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

// The prepared state as a LAMMPS data file, walls moving as in the shear.
void write_lammps_state(const formats::CheckpointData& ck, const Config& c, const std::string& path) {
  Particles p;
  Box box;
  Walls w;
  from_checkpoint(ck, p, box, w);
  set_shearing(w, c.wall_speed);
  write_lammps_data(path, to_start_config(p, box, w, c.d), UnitSystem::si, "bench_paper state");
}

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
  char dt[32];
  *std::to_chars(dt, dt + sizeof dt - 1, s.dt).ptr = '\0';  // shortest text that reads back as s.dt
  return cmd + "lmp -in " + shell_quote(s.script) + " -var datafile " + shell_quote(s.datafile) + " -var nsteps " +
         std::to_string(s.block) + " -var dt " + dt + " -var thermo_every " + std::to_string(s.block) +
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

// ---------------------------------------------------------------------------------------------
// The table

const Row* find_row(const std::vector<Row>& rows, const std::string& code, const std::string& law,
                    const std::string& kernel, int par) {
  for (const Row& r : rows)
    if (r.code == code && r.law == law && r.kernel == kernel && r.par == par) return &r;
  return nullptr;
}

const Row* lammps_row(const std::vector<Row>& rows, int ranks) {
  for (const Row& r : rows)
    if (r.code == "LAMMPS" && r.par == ranks) return &r;
  return nullptr;
}

std::string fixed3(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3f", v);
  return s;
}

std::string ratio_text(double us, const Row* base) { return base ? fixed3(us / base->us) : "-"; }

void print_table(const std::vector<Row>& rows) {
  const Row* ref = find_row(rows, "ours", "ch", "reference", 1);
  std::printf("\n%-6s %-12s %-18s %4s %16s %13s %10s %8s %8s  %s\n", "code", "law", "kernel", "par", "us/particle-step",
              "contacts/ptcl", "nbr builds", "/LAMMPS", "/ref-1t", "note");
  for (const Row& r : rows) {
    const std::string contacts = std::isnan(r.contacts) ? "-" : fixed3(r.contacts);
    const std::string builds = r.builds < 0 ? "-" : std::to_string(r.builds);
    const std::string vs_lammps = r.code == "ours" ? ratio_text(r.us, lammps_row(rows, r.par)) : "-";
    std::printf("%-6s %-12s %-18s %4d %16.4f %13s %10s %8s %8s  %s\n", r.code.c_str(), r.law.c_str(), r.kernel.c_str(),
                r.par, r.us, contacts.c_str(), builds.c_str(), vs_lammps.c_str(), ratio_text(r.us, ref).c_str(),
                r.note.c_str());
  }
  std::printf(
      "par: threads (ours) or MPI ranks (LAMMPS). us/particle-step: time / (steps x MOBILE spheres), for us and\n"
      "LAMMPS alike (LAMMPS's own count includes the wall spheres); fastest of the blocks.\n"
      "/LAMMPS: our time over LAMMPS's on as many ranks as our threads (< 1: we are faster).\n"
      "/ref-1t: time over our reference kernel's, CH on 1 thread.\n");
}

// ---------------------------------------------------------------------------------------------
// Record identity across thread counts

// One named array of a run's record, as doubles (integers are exact in a double).
struct Series {
  std::string name;
  int stride = 1;     // 3 for 3-vectors
  std::string index;  // what an element is: "sphere", "pair", "step"
  std::vector<double> values;
};
using Record = std::vector<Series>;

Series vec3_series(const std::string& name, const std::string& index, const std::vector<Vec3>& v) {
  Series s{name, 3, index, {}};
  if (!v.empty()) s.values.assign(v.front().data(), v.front().data() + 3 * v.size());
  return s;
}

template <class T>
Series plain_series(const std::string& name, const std::string& index, const std::vector<T>& v) {
  return Series{name, 1, index, std::vector<double>(v.begin(), v.end())};
}

// Every field of the step's tally (and the per-sphere stability margin it sets).
std::vector<std::pair<const char*, double>> tally_fields(const Engine& e) {
  const StepTally& t = e.tally;
  return {{"e_damping", t.e_damping},
          {"e_friction", t.e_friction},
          {"e_tangential", t.e_tangential},
          {"max_sqrt_dr", t.max_sqrt_dr},
          {"max_overlap_ratio", t.max_overlap_ratio},
          {"worst_i", static_cast<double>(t.worst_i)},
          {"worst_j", static_cast<double>(t.worst_j)},
          {"n_clamped", static_cast<double>(t.n_clamped)},
          {"n_contacts", static_cast<double>(t.n_contacts)},
          {"n_wall_contacts", static_cast<double>(t.n_wall_contacts)},
          {"n_sliding", static_cast<double>(t.n_sliding)},
          {"sum_e_n", t.sum_e_n},
          {"sum_e_t", t.sum_e_t},
          {"sum_mu", t.sum_mu},
          {"last_particle_margin", e.last_particle_margin}};
}

constexpr long kTallyEvery = 100;

// `steps` steps of `law` from the prepared state on nt threads, tallied every kTallyEvery-th:
// the final state, then every step's tally.
Record record_run(const formats::CheckpointData& ck, const Config& c, const std::string& law, int nt, long steps) {
  auto e = sheared_engine(ck, c, law, nt, Engine::Kernel::fast);
  Record tallies;
  for (long s = 0; s < steps; ++s) {
    e->step((s + 1) % kTallyEvery == 0, nullptr);
    const auto fields = tally_fields(*e);
    if (tallies.empty())
      for (const auto& [name, v] : fields) tallies.push_back(Series{std::string("tally.") + name, 1, "step", {}});
    for (std::size_t k = 0; k < fields.size(); ++k) tallies[k].values.push_back(fields[k].second);
  }
  const Particles& p = e->p;
  Record r = {vec3_series("x", "sphere", p.x),
              vec3_series("v", "sphere", p.v),
              vec3_series("w", "sphere", p.w),
              vec3_series("f", "sphere", p.f),
              vec3_series("t", "sphere", p.t),
              vec3_series("f_damp", "sphere", p.f_damp),
              vec3_series("f_tang", "sphere", p.f_tang),
              plain_series("list.m_begin", "sphere", e->list.m_begin),
              plain_series("list.m_j", "pair", e->list.m_j),
              vec3_series("list.m_xi", "pair", e->list.m_xi)};
  r.insert(r.end(), tallies.begin(), tallies.end());
  return r;
}

// Where series x of b first differs from a, by how much, and how many values differ; "" if nowhere.
std::string first_difference(const Series& x, const Series& y) {
  if (x.values.size() != y.values.size())
    return x.name + " has " + std::to_string(y.values.size()) + " values, not " + std::to_string(x.values.size());
  const std::size_t bytes = x.values.size() * sizeof(double);
  if (bytes == 0 || std::memcmp(x.values.data(), y.values.data(), bytes) == 0) return "";
  std::size_t first = x.values.size(), n_diff = 0;
  for (std::size_t i = 0; i < x.values.size(); ++i)
    if (std::memcmp(&x.values[i], &y.values[i], sizeof(double)) != 0) {
      first = std::min(first, i);
      ++n_diff;
    }
  const double u = x.values[first], w = y.values[first];
  const double diff = std::abs(u - w);
  const double scale = std::max(std::abs(u), std::abs(w));
  std::string where = x.name + ", " + x.index + " " + std::to_string(first / x.stride);
  if (x.stride == 3) where += std::string(" ") + "xyz"[first % 3];
  char s[256];
  std::snprintf(s, sizeof s, ": %.17g vs %.17g (difference %.3g, relative %.3g); %zu of %zu values differ", u, w, diff,
                scale > 0 ? diff / scale : 0.0, n_diff, x.values.size());
  return where + s;
}

// "identical", or the first difference of b from a and the names of the series that differ.
std::string compare_records(const Record& a, const Record& b) {
  std::string first, differ, same;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const std::string d = first_difference(a[k], b[k]);
    std::string& names = d.empty() ? same : differ;
    names += (names.empty() ? "" : ", ") + a[k].name;
    if (first.empty()) first = d;
  }
  if (first.empty()) return "identical";
  return "DIFFERENT at " + first + "\n      differ: " + differ + "\n      identical: " + (same.empty() ? "none" : same);
}

void check_identity(const formats::CheckpointData& ck, const Config& c, std::vector<int> threads, long steps) {
  threads.push_back(3);
  std::sort(threads.begin(), threads.end());
  threads.erase(std::unique(threads.begin(), threads.end()), threads.end());
  std::printf(
      "\nrecord identity: %ld steps from the prepared state (tallied every %ldth), fast kernel, bit for bit\n"
      "(memcmp) against %d thread(s): x, v, w, f, t, f_damp, f_tang, neighbour list, tangential histories\n"
      "(list.m_xi) at the end, and every step's tally (e_damping, e_tangential, e_friction, sum_e_n, ...)\n",
      steps, kTallyEvery, threads.front());
  if (threads.size() < 2) {
    std::printf("  only %d thread(s) available: nothing to compare\n", threads.front());
    return;
  }
  for (const std::string& law : timed_cases()) {
    if (law == "ch+tally") continue;  // the tallied steps are in every run
    std::fprintf(stderr, "bench_paper: identity check, %s\n", law.c_str());
    const Record base = record_run(ck, c, law, threads.front(), steps);
    for (std::size_t k = 1; k < threads.size(); ++k)
      std::printf("  %-12s %d threads: %s\n", law.c_str(), threads[k],
                  compare_records(base, record_run(ck, c, law, threads[k], steps)).c_str());
  }
}

// ---------------------------------------------------------------------------------------------

void prepare_state(const std::string& state) {
  const std::string ini = std::string(SOURCE_DIR) + "/simulator/scenes/paper.ini";
  std::fprintf(stderr, "bench_paper: preparing the paper scene once (cached in %s)\n", state.c_str());
  std::vector<std::string> args = {"shearsim",
                                   "--config",
                                   ini,
                                   "--protocol.strain_target=0",
                                   "--output.sample_every=0",
                                   "--output.snapshot_every=0",
                                   "--output.checkpoint=" + state,
                                   "--output.progress_seconds=30",
                                   "--protocol.compress_speed=0.05"};
  std::vector<const char*> av;
  for (auto& s : args) av.push_back(s.c_str());
  run_simulation(parse_command_line(static_cast<int>(av.size()), av.data()));
}


}  // namespace

int main(int argc, char** argv) {
  const Options o = parse_options(argc, argv);
  g_fixed_threads = o.fixed_threads;
  std::string lammps_dir;  // kept when a LAMMPS run fails, for its files
  bool keep_lammps_dir = false;
  try {
    print_context(argc, argv, o);
    if (!std::filesystem::exists(o.state)) prepare_state(o.state);
    const formats::CheckpointData ck = formats::read_checkpoint(o.state);
    const Config c = parse_ini_text(ck.config_text, {}, nullptr);
    if (!o.export_path.empty()) {
      write_lammps_state(ck, c, o.export_path);
      std::printf("# wrote %s\n", o.export_path.c_str());
    }
    const std::size_t n_mobile = static_cast<std::size_t>(ck.n_mobile);
    const long block = o.steps / o.repeats;
    const std::vector<int>& threads = o.threads;
    std::printf(
        "# paper scene (%s) phi = %.3f, %zu mobile spheres, dt = %g s, skin = %g m;\n"
        "# %ld steps per case in %ld block(s) of %ld, the fastest block counts\n",
        o.state.c_str(), c.phi, n_mobile, c.dt, c.skin, block * o.repeats, o.repeats, block);

    std::optional<BusyProcess> busy;
    if (o.busy) {
      busy.emplace();
      std::printf("# busy process %d started\n", static_cast<int>(busy->pid()));
    }

    std::vector<Row> rows;
    for (int nt : threads)
      for (const std::string& name : timed_cases())
        rows.push_back(time_ours(ck, c, name, nt, Engine::Kernel::fast, block, o.repeats));
    rows.push_back(time_ours(ck, c, "ch", 1, Engine::Kernel::reference, block, o.repeats));

    if (o.lammps) {
      for (const Row& r : time_lammps_all(ck, c, threads, block, o.repeats, lammps_dir, keep_lammps_dir))
        rows.push_back(r);
    } else {
      std::printf("# LAMMPS rows skipped (--no-lammps)\n");
    }
    if (busy) {
      busy->stop();
      std::printf("# busy process stopped\n");
    }

    print_table(rows);
    if (o.identity_steps > 0) check_identity(ck, c, threads, o.identity_steps);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_paper: %s\n", e.what());
    if (!lammps_dir.empty()) std::fprintf(stderr, "bench_paper: LAMMPS files kept in %s\n", lammps_dir.c_str());
    return 1;
  }
  if (!lammps_dir.empty()) {
    if (keep_lammps_dir)
      std::printf("# LAMMPS files kept in %s\n", lammps_dir.c_str());
    else
      std::filesystem::remove_all(lammps_dir);
  }
  return 0;
}
