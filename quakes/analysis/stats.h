// quakes/analysis/stats.h -- size statistics of quake events: complementary CDFs, power-law
// fits, model comparison, the Gutenberg-Richter b-value and the threshold sweep.
//
// Power law (Clauset, Shalizi & Newman 2009, SIAM Review 51, 661; "CSN"): for x >= x_min,
//   p(x) = ((alpha - 1) / x_min) (x / x_min)^-alpha,
//   alpha_hat = 1 + n_tail / sum_i ln(x_i / x_min)                      (CSN eq. 3.1),
//   sigma_alpha = (alpha_hat - 1) / sqrt(n_tail)                        (CSN eq. 3.2),
// which ignores the uncertainty of x_min; so also the standard deviation of alpha over
// nonparametric bootstrap resamples of the data, each refitted with its own x_min
// (CSN section 3.4), the honest error when x_min is searched.
// with x_min the candidate that minimises the Kolmogorov-Smirnov distance D between the
// tail's empirical CDF and the fit (CSN section 3.3), and the goodness-of-fit p-value the
// fraction of semi-parametric bootstrap replicates, each refitted with its own x_min, whose D
// exceeds the data's (CSN section 4.1; 0.25 / eps^2 replicates for precision eps). The fit,
// x_min and p-value are computed by libplfit (Debian libplfit-dev; T. Nepusz's C
// implementation of CSN), continuous variant, seeded from stats.seed so that results repeat.
//
// Alternatives on the same tail (CSN section 5): a shifted exponential,
//   p(x) = lambda exp(-lambda (x - x_min)), lambda = 1 / (mean(x) - x_min),
// and a lognormal truncated at x_min,
//   p(x) = exp(-(ln x - mu)^2 / (2 s^2)) / (x s sqrt(2 pi) Q),  Q = erfc((ln x_min - mu) / (s sqrt 2)) / 2,
// fitted by maximum likelihood (Nelder-Mead on mu, ln s). The log-likelihood ratio
// R = sum_i l_i, l_i = ln p_pl(x_i) - ln p_alt(x_i), with Vuong's p = erfc(|R| / (sigma_l sqrt(2 n)))
// (CSN eq. 5.7; Vuong 1989): R > 0 favours the power law, R < 0 the alternative; the sign
// means something only when p < llr_significance (CSN use 0.1).
//
// b-value (Aki 1965, Bull. Earthq. Res. Inst. 43, 237): with magnitudes M = (2/3) log10 E
// (the Gutenberg-Richter energy-magnitude slope) of the energy drops E >= E_c,
//   b = log10(e) / (mean(M) - M_c),  sigma_b = b / sqrt(n),  M_c = (2/3) log10 E_c.
// For E following the power law above, b = (3/2)(alpha - 1).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "quakes/analysis/detect.h"
#include "quakes/analysis/series.h"

namespace quakes {

struct StatsParams {
  double p_precision = 0.05;        // eps of the bootstrap p-value (0.25/eps^2 replicates); 0 skips it
  int error_resamples = 50;         // bootstrap resamples for the error of alpha; 0 skips it
  std::uint64_t seed = 20090204;    // seed of the bootstrap random generator
  int min_samples = 20;             // fewer positive values: no fit
  std::string xmin_method = "linear";  // "linear" (every candidate, exact CSN) | "stratified" (plfit's faster search)
  double xmin = 0;                  // > 0: fixed x_min instead of the KS search (same for every quantity)
  bool finite_size_correction = false;  // plfit's small-sample correction of alpha
  double llr_significance = 0.1;    // Vuong p below which R's sign is reported as a preference
  double mc_energy = 0;             // energy of completeness of the b-value (J or Pa); 0 = the fitted x_min
  std::vector<double> sweep = {3, 4, 5, 6, 8, 10};  // detection thresholds of the exponent sweep

  void validate() const;  // throws InputError
  static constexpr const char* kSection = "stats";
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f("p_precision", s.p_precision, "1", "precision of the bootstrap p-value (0.25/eps^2 replicates); 0 skips it");
    f("error_resamples", s.error_resamples, "1", "bootstrap resamples for the error of alpha; 0 skips them");
    f("seed", s.seed, "1", "seed of the bootstrap random generators");
    f("min_samples", s.min_samples, "1", "fewest positive values for a fit");
    f("xmin_method", s.xmin_method, "", "search for x_min: linear (every candidate) or stratified");
    f("xmin", s.xmin, "1", "fixed x_min of the fits; 0 = chosen by the KS distance");
    f("finite_size_correction", s.finite_size_correction, "", "plfit's finite-size correction");
    f("llr_significance", s.llr_significance, "1", "Vuong p below which a preference is reported");
    f("mc_energy", s.mc_energy, "J",
      "energy of completeness of the b-value (J, or Pa without volume); 0 = fitted x_min");
    f("sweep", s.sweep, "1", "detection thresholds of the exponent sweep");
  }
  std::vector<ParamEntry> entries() const { return param_entries(*this); }

};

struct Ccdf {
  std::vector<double> x;  // distinct values, ascending
  std::vector<double> p;  // P(X >= x)
};
Ccdf ccdf(std::span<const double> values);

struct LlrTest {
  double R = 0;            // log-likelihood ratio power law - alternative, over the tail
  double p = 1;            // Vuong's two-sided p-value
  std::string favours;     // "power_law", the alternative's name, or "neither" (p >= significance)
};

struct PowerLawFit {
  bool fitted = false;
  std::string reason;         // why not fitted
  std::size_t n = 0;          // positive values offered
  std::size_t n_tail = 0;     // values >= x_min
  double xmin = 0, alpha = 0, alpha_err = 0;  // alpha_err: CSN eq. 3.2
  double alpha_err_bootstrap = 0;   // std of alpha over resamples (x_min refitted); NaN when skipped
  double xmin_err_bootstrap = 0;    // std of x_min over the same resamples
  double D = 0;               // KS distance of the fit
  double p_value = 0;         // bootstrap goodness of fit; NaN when skipped
  double log_likelihood = 0;  // of the tail under the fit
  LlrTest vs_exponential, vs_lognormal;
  double exp_lambda = 0;                // fitted exponential rate
  double lognormal_mu = 0, lognormal_sigma = 0;
};

// Values that are not finite or not > 0 are dropped before fitting (counted out of n).
// full = false gives alpha, x_min and D only: no p-value, no bootstrap error, no
// alternatives (for the threshold sweep and the bootstrap resamples).
PowerLawFit fit_power_law(std::span<const double> values, const StatsParams& p, bool full = true);

struct BValue {
  bool fitted = false;
  std::string reason;
  std::size_t n = 0;  // energies >= E_c
  double energy_c = 0, m_c = 0, b = 0, b_err = 0;
};
BValue b_value(std::span<const double> energies, double energy_c);

// The four event samples that stats works on. Energy drops that are not positive (energy
// gained across the event) are left out; waiting times are t-(k+1) - t-(k).
struct EventSamples {
  std::vector<double> abs_dn_C, energy_drop, duration, waiting_time;
};
EventSamples event_samples(const std::vector<Event>& events, double energy_scale);

struct SweepPoint {
  double threshold = 0;
  std::size_t n_events = 0;
  PowerLawFit fit;  // of |dn_C|, without bootstrap
};
std::vector<SweepPoint> threshold_sweep(std::span<const double> time, std::span<const double> strain,
                                        std::span<const double> n_C, std::span<const double> rho_EE,
                                        const IncrementParams& inc, const DetectParams& det, const StatsParams& p);

}  // namespace quakes
