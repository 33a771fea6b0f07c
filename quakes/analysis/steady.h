// quakes/analysis/steady.h -- has a run stopped drifting, what are its time averages, and did
// it stay quasi-static.
//
// Steady state. The start of the steady part is the MSER truncation point (marginal standard
// error rule: White 1997, Simulation 69, 323; Franklin and White 2008, Proc. Winter
// Simulation Conf.): the series is cut, from its end backwards, into batches of `batch` strain
// (a leading remainder is dropped), y_1 .. y_B their means, and the truncation d minimises
//     MSER(d) = sum_{i > d} (y_i - mean(y_{d+1..B}))^2 / (B - d)^2,
// the squared standard error of the mean of what is kept, over the first half, d <= B/2
// (nearer the end MSER rests on a few batches and falls to 0 by chance). It is found for
// n_C and rho_EE; the later one counts. A minimum at the end of that range (d >= (B-1)/2)
// means the run is still drifting or too short to tell (not steady); so does a steady part
// that starts after the final averaging window. Time averages are taken over the last `window` strain
// (Tsai et al., Appendix A: "a shear strain ~O(1) at the end"), with a batch-means error (the
// window split into `batches` equal batches, se = sd(batch means) / sqrt(batches); the
// samples left over by the division count in the mean but not in the error). For a view of
// the run, windows of `block` strain carry the same mean and error. A caution measured on
// quaking runs: window means scatter about twice their batch-means errors (quake cycles and
// slow rearrangements outlast a batch), so those errors are lower bounds.
//
// Quasi-static. Tsai et al. keep every run at an inertia number I << 1e-2. The fraction of
// shear samples with I > inertia_limit (samples with P <= 0, I = +inf, count as above) is
// reported; the run is quasi-static when that fraction is at most inertia_fraction.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "quakes/analysis/series.h"

namespace quakes {

struct SteadyParams {
  double batch = 0.05;            // strain width of the batch means of the MSER truncation
  double block = 0.5;             // strain width of the reported windows
  int batches = 10;               // batches per window for its standard error
  double window = 1.0;            // strain of the final averaging window
  double inertia_limit = 1e-2;    // quasi-static bound on I
  double inertia_fraction = 0.01; // largest fraction of samples above it for a quasi-static run

  void validate() const;  // throws InputError
  static constexpr const char* kSection = "steady";
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f("block", s.block, "1", "strain width of the reported windows (means and errors along the run)");
    f("batches", s.batches, "1", "batches per window for its batch-means error");
    f("batch", s.batch, "1", "strain width of the batch means the MSER truncation works on");
    f("window", s.window, "1", "strain of the final averaging window");
    f("inertia_limit", s.inertia_limit, "1", "quasi-static bound on the inertia number");
    f("inertia_fraction", s.inertia_fraction, "1",
      "largest fraction of shear samples above inertia_limit for a quasi-static run");
  }
  std::vector<ParamEntry> entries() const { return param_entries(*this); }

};

struct WindowMean {
  double strain_from = 0, strain_to = 0;
  std::size_t n = 0;  // samples
  double mean = 0, se = 0;
};

struct SteadyResult {
  std::vector<WindowMean> blocks_nC, blocks_rhoEE;  // in strain order
  bool steady = false;
  double steady_strain = 0;   // NaN when not steady
  std::string reason;         // the truncation found, or why not steady
  WindowMean final_nC, final_rhoEE, final_shear_stress;  // over the last `window` strain
  bool final_window_short = false;  // the series is shorter than `window`: whole series used
};

// Batch-means mean and standard error of x[from, to).
WindowMean window_mean(std::span<const double> strain, std::span<const double> x, std::size_t from, std::size_t to,
                       int batches);

// Throws InputError for bad parameters, DataError for non-finite or unequal series.
SteadyResult steady_state(std::span<const double> strain, std::span<const double> n_C,
                          std::span<const double> rho_EE, std::span<const double> shear_stress,
                          const SteadyParams& p);

struct QuasiStatic {
  std::size_t n = 0, n_above = 0, n_infinite = 0;
  double frac_above = 0;
  double median = 0, max_finite = 0;
  bool quasi_static = true;
  std::string reason;
};

QuasiStatic quasi_static(std::span<const double> inertia_number, const SteadyParams& p);

// The kinetic to elastic energy ratio rho_K / rho_EE over the shear samples: a measure of how
// far a run is from the quasi-static limit that does not need the normal stress (reported
// beside the inertia number; the verdict is still the inertia number's). A sample with
// rho_EE <= 0 counts as infinite.
struct KineticRatio {
  std::size_t n = 0, n_infinite = 0;
  double median = 0, p99 = 0, max_finite = 0;
};
KineticRatio kinetic_ratio(std::span<const double> rho_K, std::span<const double> rho_EE);

}  // namespace quakes
