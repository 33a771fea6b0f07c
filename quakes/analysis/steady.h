// quakes/analysis/steady.h -- has a run stopped drifting, what are its time averages, and did
// it stay quasi-static.
//
// Steady state. The shear series is cut, from its end backwards, into consecutive windows of
// `block` strain (a leading remainder shorter than a window is dropped); each window has a
// mean and a batch-means standard error (the window split into `batches` equal batches,
// se = sd(batch means) / sqrt(batches); Flyvbjerg and Petersen 1989, J. Chem. Phys. 91, 461).
// Drift is judged from the window means themselves: over windows k0 .. K-1 (at least three),
// the least-squares slope of the means against strain must not differ from 0 at the given
// confidence: |slope| / se <= t quantile with K - k0 - 2 degrees of freedom, se from the
// residuals of the fit, for n_C and rho_EE alike. The run is steady from the start
// of the earliest such k0, and is called steady when that start lies at or before the final
// averaging window. Using the scatter of the window means rather than their within-window
// errors keeps fluctuations slower than a batch (quake cycles, slow rearrangements; measured:
// window means scatter about twice their batch-means errors in quaking runs) from passing for
// drift. Time averages are taken over the last `window` strain (Tsai et al., Appendix A: "a
// shear strain ~O(1) at the end"), with the batch-means error.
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
  double block = 0.5;             // strain width of the windows compared for drift
  int batches = 10;               // batches per window for its standard error
  double confidence = 0.95;       // two-sided level of the t-test of the trend (no trend: steady)
  double window = 1.0;            // strain of the final averaging window
  double inertia_limit = 1e-2;    // quasi-static bound on I
  double inertia_fraction = 0.01; // largest fraction of samples above it for a quasi-static run

  void validate() const;  // throws InputError
  std::vector<ParamEntry> entries() const;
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
  std::string reason;         // the trend test that decided, or why too short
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

// Student's t distribution for integer nu >= 1 (CDF, and its quantile by bisection).
double student_t_cdf(double t, int nu);
double student_t_quantile(double q, int nu);

QuasiStatic quasi_static(std::span<const double> inertia_number, const SteadyParams& p);

}  // namespace quakes
