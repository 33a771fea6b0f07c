// quakes/analysis/increments.h -- increments of n_C and rho_EE over the interval dt_q and
// the statistics SPEC section 4 asks for.
//
// With L = round(dt_q / dgamma) samples (series.h):
//   dn_C(i)    = n_C(i + L) - n_C(i),     drho_EE(i) = rho_EE(i + L) - rho_EE(i),
//   i = 0 .. N - L - 1 (every sample starts an increment, so increments overlap).
//   C(drho_EE, dn_C) = Pearson correlation of the two increment series.
//   x(i) = drho_EE(i) / mean(rho_EE); F(x) = fraction of increments with x(i) <= x.
//   F(0) with its interval, and the fraction of increments with x < drop_level (-0.1),
//   the "fraction of time at very steep descent" of Tsai et al., Fig. 7 and section IV.
//
// Interval of F(0): the indicator u(i) = [x(i) <= 0] is correlated in time (overlapping
// increments share L-1 samples, and quakes cluster), so its effective sample size is
// n_eff = n / g with the statistical inefficiency g = 1 + 2 sum_k rho_u(k) summed up to the
// automatic window W, the smallest W with W >= 5 g(W) (Sokal 1997, "Monte Carlo methods in
// statistical mechanics", section 3). The interval is the Wilson score interval (Wilson 1927,
// J. Am. Stat. Assoc. 22, 209) for n_eff trials at the asked confidence. Where increments are
// exactly 0 (rho_EE flat at zero), F jumps at 0: the interval then runs from the lower bound
// of F(0-) = P(x < 0) to the upper bound of F(0) = P(x <= 0).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "quakes/analysis/series.h"

namespace quakes {

struct IncrementParams {
  double dt_q = 0.006;         // increment interval, strain (SPEC section 4)
  int min_lags = 4;            // refuse series shorter than min_lags intervals
  double drop_level = -0.1;    // level of x = drho_EE/mean(rho_EE) for frac_below
  double confidence = 0.95;    // of the interval of F(0)

  void validate() const;  // throws InputError
  static constexpr const char* kSection = "increments";
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f("dt_q", s.dt_q, "1", "increment interval as a strain step");
    f("min_lags", s.min_lags, "1", "shortest series accepted, in increment intervals");
    f("drop_level", s.drop_level, "1", "level of drho_EE/mean(rho_EE) for frac_below");
    f("confidence", s.confidence, "1", "confidence of the interval of the CDF at 0");
  }
  std::vector<ParamEntry> entries() const { return param_entries(*this); }

};

struct IncrementResult {
  std::size_t lag = 0;               // L, samples
  double strain_step = 0;            // dgamma between samples
  std::vector<double> dn_C, drho_EE; // N - L increments
  std::vector<double> x;             // drho_EE / mean(rho_EE)
  double mean_nC = 0, mean_rhoEE = 0;
  double corr = 0;                   // C(drho_EE, dn_C); NaN if either is constant
  double cdf_below_zero = 0;         // F(0-) = P(x < 0)
  double cdf_at_zero = 0;            // F(0) = P(x <= 0)
  double ci_low = 0, ci_high = 0;    // interval of F(0) (see above)
  double inefficiency = 1;           // g of the indicator series
  double n_eff = 0;                  // n / g
  double frac_below = 0;             // P(x < drop_level)
  std::vector<double> cdf_x;         // x sorted ascending; F(cdf_x[k]) = (k+1)/n at the last of ties
};

// Throws InputError for bad parameters, DataError for non-finite, too short or irregularly
// sampled series, or mean(rho_EE) <= 0.
IncrementResult compute_increments(std::span<const double> strain, std::span<const double> n_C,
                                   std::span<const double> rho_EE, const IncrementParams& p);

// Statistical inefficiency g >= 1 of a series (Sokal's automatic window, c = 5).
double statistical_inefficiency(std::span<const double> u);
// Wilson score interval of a proportion p seen in n_eff trials at confidence c.
void wilson_interval(double p, double n_eff, double c, double& low, double& high);
// Standard normal quantile.
double normal_quantile(double q);

}  // namespace quakes
