// bench_paper -- speed of the force loop on the paper's scene (SPEC section 2 defaults),
// against LAMMPS on the same state, in one run.
//
// Prepares the paper scene at phi = 0.671 once (generate, compress, relax; cached as the
// checkpoint --state, by default bench_paper_sheared.ckpt.h5 in the working directory), then
// from that same state:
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
// This file: the options and main; the other parts are listed in bench_paper.h.
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/bench_paper.h"
#include "formats/checkpoint.h"
#include "simulator/config/config.h"
#include "simulator/kernel/fast_forces.h"

using namespace bench;
using namespace sim;

namespace {

// ---------------------------------------------------------------------------------------------
// Command line (Options: bench_paper.h)

constexpr const char* kUsage =
    "usage: bench_paper [options]\n"
    "Times the force loop on the paper's scene, ours and LAMMPS's, from one prepared state.\n"
    "  --steps N            timed steps per case, run in R blocks (default 20000)\n"
    "  --repeats R          blocks per case; the fastest block counts (default 5)\n"
    "  --state PATH         the prepared state; made and cached there if missing\n"
    "                       (default bench_paper_sheared.ckpt.h5, a few minutes to make)\n"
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
