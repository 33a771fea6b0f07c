#include "quakes/analysis/increments.h"

#include <algorithm>
#include <cmath>

#include "quakes/analysis/errors.h"

namespace quakes {

void IncrementParams::validate() const {
  if (!(std::isfinite(dt_q) && dt_q > 0)) throw InputError("increments.dt_q must be > 0 (got " + exact_text(dt_q) + ")");
  if (min_lags < 2) throw InputError("increments.min_lags must be >= 2 (got " + std::to_string(min_lags) + ")");
  if (!(std::isfinite(drop_level) && drop_level < 0))
    throw InputError("increments.drop_level must be < 0 (got " + exact_text(drop_level) + ")");
  if (!(confidence > 0 && confidence < 1))
    throw InputError("increments.confidence must be in (0, 1) (got " + exact_text(confidence) + ")");
}

double normal_quantile(double q) {
  // Bisection on the normal CDF: 200 halvings of [-40, 40] reach double precision, and the
  // quantile is needed once per run.
  double lo = -40, hi = 40;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (0.5 * std::erfc(-mid / std::sqrt(2.0)) < q) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

void wilson_interval(double p, double n_eff, double c, double& low, double& high) {
  if (!(n_eff > 0)) {
    low = 0;
    high = 1;
    return;
  }
  const double z = normal_quantile(0.5 + 0.5 * c), z2 = z * z;
  const double centre = (p + z2 / (2 * n_eff)) / (1 + z2 / n_eff);
  const double half = z / (1 + z2 / n_eff) * std::sqrt(p * (1 - p) / n_eff + z2 / (4 * n_eff * n_eff));
  low = std::max(0.0, centre - half);
  high = std::min(1.0, centre + half);
}

double statistical_inefficiency(std::span<const double> u) {
  const std::size_t n = u.size();
  if (n < 3) return 1.0;
  const double m = mean(u);
  double c0 = 0;
  for (double v : u) c0 += (v - m) * (v - m);
  if (c0 == 0) return 1.0;
  // The window is capped so that a pathological series costs O(n * 5000), not O(n^2); a
  // window that reaches the cap gives a lower bound of g.
  const std::size_t k_max = std::min<std::size_t>(n / 2, 5000);
  double g = 1.0;
  for (std::size_t k = 1; k < k_max; ++k) {
    double ck = 0;
    for (std::size_t i = 0; i + k < n; ++i) ck += (u[i] - m) * (u[i + k] - m);
    g += 2.0 * ck / c0;
    if (static_cast<double>(k) >= 5.0 * g) break;
  }
  return std::max(1.0, g);
}

IncrementResult compute_increments(std::span<const double> strain, std::span<const double> n_C,
                                   std::span<const double> rho_EE, const IncrementParams& p) {
  p.validate();
  require_finite(strain, "strain");
  require_length(n_C, strain.size(), "n_C");
  require_length(rho_EE, strain.size(), "rho_EE");
  require_finite(n_C, "n_C");
  require_finite(rho_EE, "rho_EE");
  IncrementResult r;
  r.strain_step = strain_sampling(strain).step;
  r.lag = lag_for(strain, p.dt_q, p.min_lags);
  const std::size_t n = strain.size(), L = r.lag, m = n - L;
  r.mean_nC = mean(n_C);
  r.mean_rhoEE = mean(rho_EE);
  if (!(r.mean_rhoEE > 0))
    throw DataError("mean rho_EE over the shear stage is " + exact_text(r.mean_rhoEE) +
                    ": drho_EE / mean(rho_EE) is undefined");
  r.dn_C.resize(m);
  r.drho_EE.resize(m);
  r.x.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    r.dn_C[i] = n_C[i + L] - n_C[i];
    r.drho_EE[i] = rho_EE[i + L] - rho_EE[i];
    r.x[i] = r.drho_EE[i] / r.mean_rhoEE;
  }
  r.corr = pearson(r.drho_EE, r.dn_C);

  std::vector<double> below(m), at(m);
  std::size_t n_below = 0, n_at = 0, n_drop = 0;
  for (std::size_t i = 0; i < m; ++i) {
    below[i] = r.x[i] < 0 ? 1.0 : 0.0;
    at[i] = r.x[i] <= 0 ? 1.0 : 0.0;
    n_below += r.x[i] < 0;
    n_at += r.x[i] <= 0;
    n_drop += r.x[i] < p.drop_level;
  }
  const double dm = static_cast<double>(m);
  r.cdf_below_zero = static_cast<double>(n_below) / dm;
  r.cdf_at_zero = static_cast<double>(n_at) / dm;
  r.frac_below = static_cast<double>(n_drop) / dm;
  r.inefficiency = std::max(statistical_inefficiency(below), statistical_inefficiency(at));
  r.n_eff = dm / r.inefficiency;
  double lo = 0, hi = 0, dummy = 0;
  wilson_interval(r.cdf_below_zero, r.n_eff, p.confidence, lo, dummy);
  wilson_interval(r.cdf_at_zero, r.n_eff, p.confidence, dummy, hi);
  r.ci_low = lo;
  r.ci_high = hi;
  r.cdf_x = r.x;
  std::sort(r.cdf_x.begin(), r.cdf_x.end());
  return r;
}

}  // namespace quakes
