// bench/bench_report.cpp -- what bench_paper prints around its figures: the command, CPU,
// build and kernel in use (so that a pasted output can be read alone), and the table of rows.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bench/bench_paper.h"
#include "simulator/kernel/fast_forces.h"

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

namespace bench {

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

namespace {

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

}  // namespace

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

namespace {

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

}  // namespace

void print_table(const std::vector<Row>& rows) {
  const Row* ref = find_row(rows, "ours", "ch", "reference", 1);
  std::printf("\n%-6s %-12s %-18s %4s %16s %13s %10s %8s %8s %7s  %s\n", "code", "law", "kernel", "par",
              "us/particle-step", "contacts/ptcl", "nbr builds", "/LAMMPS", "/ref-1t", "/1-par", "note");
  for (const Row& r : rows) {
    const std::string contacts = std::isnan(r.contacts) ? "-" : fixed3(r.contacts);
    const std::string builds = r.builds < 0 ? "-" : std::to_string(r.builds);
    const std::string vs_lammps = r.code == "ours" ? ratio_text(r.us, lammps_row(rows, r.par)) : "-";
    // the same code, law and kernel on one thread or rank
    const Row* one = r.code == "ours" ? find_row(rows, "ours", r.law, r.kernel, 1) : lammps_row(rows, 1);
    const std::string vs_one = r.par > 1 ? ratio_text(r.us, one) : "-";
    std::printf("%-6s %-12s %-18s %4d %16.4f %13s %10s %8s %8s %7s  %s\n", r.code.c_str(), r.law.c_str(),
                r.kernel.c_str(), r.par, r.us, contacts.c_str(), builds.c_str(), vs_lammps.c_str(),
                ratio_text(r.us, ref).c_str(), vs_one.c_str(), r.note.c_str());
  }
  std::printf(
      "par: threads (ours) or MPI ranks (LAMMPS). us/particle-step: time / (steps x MOBILE spheres), for us and\n"
      "LAMMPS alike (LAMMPS's own count includes the wall spheres); fastest of the blocks.\n"
      "/LAMMPS: our time over LAMMPS's on as many ranks as our threads (< 1: we are faster).\n"
      "/ref-1t: time over our reference kernel's, CH on 1 thread.\n"
      "/1-par: time over the same row's on 1 thread (ours) or 1 rank (LAMMPS); 0.5 would be perfect scaling\n"
      "on 2. On a VM whose two CPUs the host sometimes places on shared resources, ours read either about\n"
      "0.5 or 0.7 to 0.8 (README, Speed): compare two-thread rows of runs with similar /1-par only.\n");
}

}  // namespace bench
