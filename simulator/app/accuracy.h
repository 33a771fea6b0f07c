// simulator/app/accuracy.h -- error against run time: one state, several time steps.
//
// From one checkpoint, shears the scene by the same strain at each dt of a list and
// tabulates, per dt, the means of n_C, rho_EE and the wall shear stress over the run with
// their statistical errors (batch means: the run cut into B blocks, se = sd(block means) /
// sqrt(B)), their deviation from the smallest dt, the energy residuals, the largest
// stability margin and the wall time (SPEC section 6). A dt past the stability limit is
// listed as refused. The recommended dt is the largest whose deviations all stay within
// 2 sqrt(se_dt^2 + se_ref^2). With --auto, runs under integration.dt = auto (one sample interval
// per sample) follow, each listed with its mean dt and compared with the same reference.
#pragma once

#include <string>
#include <vector>

namespace sim {

struct AccuracyOptions {
  std::string from;                 // checkpoint to start every run from
  double strain = 0.02;             // strain sheared per run
  std::vector<double> dts;          // s; sorted ascending, the first is the reference
  std::vector<double> safeties;     // integration.dt = auto runs, one per dt_safety (after the fixed ones)
  int samples = 200;                // samples per run
  int batches = 10;                 // blocks for the batch-means error
  int threads = 1;
  std::string csv;                  // "" = none
  std::string plot;                 // PNG path, "" = none (needs Debian python3-matplotlib)
  std::vector<std::string> overrides;  // section.key=value applied to the checkpoint's config
};

// argv after the word "accuracy". Throws std::invalid_argument.
AccuracyOptions parse_accuracy_options(int argc, const char* const* argv, bool* help, std::string* help_text);
// Runs the study, prints the table on stdout; returns 0.
int run_accuracy(const AccuracyOptions& o);

}  // namespace sim
