// shearsim -- command-line entry: parse, run, report. Exit codes: 0 done, 2 bad input (or an
// output that another run is writing),
// 3 file error, 4 numerical trouble (the message names the checkpoint to inspect), 1 other.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "formats/file_lock.h"
#include "formats/record.h"
#include "simulator/app/accuracy.h"
#include "simulator/app/run.h"
#include "simulator/start/start_file.h"

int main(int argc, char** argv) {
  // A file past the size limit (ulimit -f) must fail its write (EFBIG, a file error with a
  // message), not kill the process with SIGXFSZ.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    if (argc > 1 && std::string(argv[1]) == "accuracy") {
      bool help = false;
      std::string text;
      const sim::AccuracyOptions o = sim::parse_accuracy_options(argc - 1, argv + 1, &help, &text);
      if (help) {
        std::printf("%s\n", text.c_str());
        return 0;
      }
      return sim::run_accuracy(o);
    }
    const sim::Cli cli = sim::parse_command_line(argc, argv);
    if (cli.help) {
      std::printf("%s\n", cli.help_text.c_str());
      return 0;
    }
    if (cli.dry_run) {
      std::printf("%s", sim::dry_run_text(cli).c_str());
      return 0;
    }
    const sim::RunSummary s = sim::run_simulation(cli);
    const double per_strain = s.shear_strain > 0 ? s.shear_seconds / s.shear_strain : 0.0;
    std::fprintf(stderr,
                 "shearsim: %lld steps, strain %.4f, wall time %.1f s (shear stage: %.1f s per unit strain), "
                 "%lld neighbour builds; energy audit: residual %.3e (SPEC), %.3e (closed, integration error), "
                 "tangential stiffness/projection term %.4g J; record %s, checkpoint %s\n",
                 static_cast<long long>(s.steps), s.strain, s.wall_seconds, per_strain,
                 static_cast<long long>(s.neighbour_builds), s.energy_residual, s.integration_residual,
                 s.tangential_other, s.config.output.c_str(),
                 s.config.checkpoint.c_str());
    if (s.config.threads > 1 && s.steps_all_threads + s.steps_one_thread > 0)
      std::fprintf(stderr, "shearsim: %d threads; %.1f %% of the last stage's steps ran on one thread (one thread "
                   "was faster then: a small scene, or another process holding a core)\n", s.config.threads,
                   100.0 * static_cast<double>(s.steps_one_thread) /
                       static_cast<double>(s.steps_all_threads + s.steps_one_thread));
    if (s.shear_samples > 0) {
      // The quasi-static check (Tsai et al.: I << 1e-2); the same bound and 1 % as quakes' defaults.
      const double frac = s.shear_samples_fast / s.shear_samples;
      std::fprintf(stderr, "shearsim: quasi-static check: %.2f %% of %.0f shear samples have inertia number I > %g%s\n",
                   100 * frac, s.shear_samples, sim::kQuasiStaticInertia,
                   frac > 0.01 ? " -- OUTSIDE the quasi-static limit: lower protocol.wall_speed" : " (quasi-static)");
    }
    return 0;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "shearsim: %s\n", e.what());
    return 2;
  } catch (const formats::LockHeld& e) {
    std::fprintf(stderr, "shearsim: %s\n", e.what());
    return 2;
  } catch (const formats::FormatError& e) {
    std::fprintf(stderr, "shearsim: file error: %s\n", e.what());
    return 3;
  } catch (const sim::StartFileError& e) {
    std::fprintf(stderr, "shearsim: file error: %s\n", e.what());
    return 3;
  } catch (const sim::NumericalError& e) {
    std::fprintf(stderr, "shearsim: numerical trouble: %s\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shearsim: %s\n", e.what());
    return 1;
  }
}
