#include "quakes/analysis/steady.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "quakes/analysis/errors.h"

namespace quakes {

void SteadyParams::validate() const {
  if (!(std::isfinite(block) && block > 0)) throw InputError("steady.block must be > 0 (got " + exact_text(block) + ")");
  if (batches < 2) throw InputError("steady.batches must be >= 2 (got " + std::to_string(batches) + ")");
  if (!(confidence > 0 && confidence < 1))
    throw InputError("steady.confidence must be in (0, 1) (got " + exact_text(confidence) + ")");
  if (!(std::isfinite(window) && window > 0)) throw InputError("steady.window must be > 0 (got " + exact_text(window) + ")");
  if (!(std::isfinite(inertia_limit) && inertia_limit > 0))
    throw InputError("steady.inertia_limit must be > 0 (got " + exact_text(inertia_limit) + ")");
  if (!(inertia_fraction >= 0 && inertia_fraction < 1))
    throw InputError("steady.inertia_fraction must be in [0, 1) (got " + exact_text(inertia_fraction) + ")");
}

std::vector<ParamEntry> SteadyParams::entries() const {
  return {
      {"steady", "block", exact_text(block), "1", "strain width of the consecutive windows compared for drift"},
      {"steady", "batches", std::to_string(batches), "1", "batches per window for its batch-means error"},
      {"steady", "confidence", exact_text(confidence), "1",
       "two-sided level of the t-test of the trend of the window means (no trend: steady)"},
      {"steady", "window", exact_text(window), "1", "strain of the final averaging window"},
      {"steady", "inertia_limit", exact_text(inertia_limit), "1", "quasi-static bound on the inertia number"},
      {"steady", "inertia_fraction", exact_text(inertia_fraction), "1",
       "largest fraction of shear samples above inertia_limit for a quasi-static run"},
  };
}

double student_t_cdf(double t, int nu) {
  // Abramowitz and Stegun 26.7.3-4: A(t|nu) = P(|T| <= t) as a finite series in theta.
  const double th = std::atan(std::abs(t) / std::sqrt(static_cast<double>(nu)));
  const double c2 = std::cos(th) * std::cos(th), sn = std::sin(th);
  double a;
  if (nu % 2 == 1) {
    double sum = 0, term = 1;
    if (nu > 1) {
      sum = 1;
      for (int k = 1; 2 * k + 1 <= nu - 2; ++k) {
        term *= c2 * (2.0 * k) / (2.0 * k + 1);
        sum += term;
      }
    }
    a = 2.0 / 3.14159265358979323846 * (th + (nu > 1 ? sn * std::cos(th) * sum : 0.0));
  } else {
    double sum = 1, term = 1;
    for (int k = 1; 2 * k <= nu - 2; ++k) {
      term *= c2 * (2.0 * k - 1) / (2.0 * k);
      sum += term;
    }
    a = sn * sum;
  }
  return t >= 0 ? 0.5 + 0.5 * a : 0.5 - 0.5 * a;
}

double student_t_quantile(double q, int nu) {
  double lo = -1e4, hi = 1e4;  // t_0.9995(1) = 636.6: far inside
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    if (student_t_cdf(mid, nu) < q) lo = mid; else hi = mid;
  }
  return 0.5 * (lo + hi);
}

WindowMean window_mean(std::span<const double> strain, std::span<const double> x, std::size_t from, std::size_t to,
                       int batches) {
  WindowMean w;
  w.n = to - from;
  if (w.n == 0) return w;
  w.strain_from = strain[from];
  w.strain_to = strain[to - 1];
  w.mean = mean(x.subspan(from, w.n));
  const std::size_t b = static_cast<std::size_t>(batches);
  const std::size_t len = w.n / b;
  if (len == 0) {
    w.se = std::nan("");
    return w;
  }
  std::vector<double> bm(b);
  for (std::size_t k = 0; k < b; ++k) bm[k] = mean(x.subspan(from + k * len, len));
  // variance() divides by n; the sample variance of the batch means divides by b - 1
  w.se = std::sqrt(variance(bm) * static_cast<double>(b) / static_cast<double>(b - 1) / static_cast<double>(b));
  return w;
}

SteadyResult steady_state(std::span<const double> strain, std::span<const double> n_C,
                          std::span<const double> rho_EE, std::span<const double> shear_stress,
                          const SteadyParams& p) {
  p.validate();
  const std::size_t n = strain.size();
  require_length(n_C, n, "n_C");
  require_length(rho_EE, n, "rho_EE");
  require_length(shear_stress, n, "shear_stress");
  require_finite(strain, "strain");
  require_finite(n_C, "n_C");
  require_finite(rho_EE, "rho_EE");
  require_finite(shear_stress, "shear_stress");
  SteadyResult r;
  r.steady_strain = std::nan("");
  if (n < 2) {
    r.reason = "fewer than two samples";
    return r;
  }
  const double end = strain[n - 1];
  // Index of the first sample with strain >= s.
  auto first_at = [&](double s) {
    return static_cast<std::size_t>(std::lower_bound(strain.begin(), strain.end(), s) - strain.begin());
  };
  // Final window.
  const double w_from = end - p.window;
  r.final_window_short = w_from < strain[0];
  const std::size_t f0 = r.final_window_short ? 0 : first_at(w_from);
  r.final_nC = window_mean(strain, n_C, f0, n, p.batches);
  r.final_rhoEE = window_mean(strain, rho_EE, f0, n, p.batches);
  r.final_shear_stress = window_mean(strain, shear_stress, f0, n, p.batches);
  // Windows of `block` strain, aligned on the end of the series.
  const auto n_blocks = static_cast<std::size_t>(std::floor((end - strain[0]) / p.block + 1e-9));
  std::vector<std::size_t> edge(n_blocks + 1);
  for (std::size_t k = 0; k <= n_blocks; ++k)
    edge[k] = k == n_blocks ? n : first_at(end - static_cast<double>(n_blocks - k) * p.block);
  for (std::size_t k = 0; k < n_blocks; ++k) {
    r.blocks_nC.push_back(window_mean(strain, n_C, edge[k], edge[k + 1], p.batches));
    r.blocks_rhoEE.push_back(window_mean(strain, rho_EE, edge[k], edge[k + 1], p.batches));
  }
  if (n_blocks < 3) {
    r.reason = "shorter than three windows of " + exact_text(p.block) + " strain";
    return r;
  }
  // Trend of the window means over windows k0 .. K-1: least-squares slope b against the
  // window's middle strain, its standard error from the residuals (K - k0 - 2 degrees of
  // freedom). The scatter of the means themselves measures the noise, so fluctuations slower
  // than a batch (which make the within-window errors too small) do not pass for drift.
  auto trend = [&](const std::vector<WindowMean>& b, std::size_t k0, double* t_ratio, double* t_limit) {
    const std::size_t m = b.size() - k0;
    double sx = 0, sy = 0;
    for (std::size_t k = k0; k < b.size(); ++k) {
      sx += 0.5 * (b[k].strain_from + b[k].strain_to);
      sy += b[k].mean;
    }
    const double mx = sx / static_cast<double>(m), my = sy / static_cast<double>(m);
    double sxx = 0, sxy = 0;
    for (std::size_t k = k0; k < b.size(); ++k) {
      const double x = 0.5 * (b[k].strain_from + b[k].strain_to) - mx;
      sxx += x * x;
      sxy += x * (b[k].mean - my);
    }
    const double slope = sxy / sxx;
    double rss = 0;
    for (std::size_t k = k0; k < b.size(); ++k) {
      const double x = 0.5 * (b[k].strain_from + b[k].strain_to) - mx;
      const double e = b[k].mean - my - slope * x;
      rss += e * e;
    }
    const double se = std::sqrt(rss / static_cast<double>(m - 2) / sxx);
    *t_ratio = se > 0 ? std::abs(slope) / se : (slope == 0 ? 0.0 : INFINITY);
    *t_limit = student_t_quantile(0.5 + 0.5 * p.confidence, static_cast<int>(m - 2));
    return *t_ratio <= *t_limit;
  };
  std::string last_fail;
  for (std::size_t k0 = 0; k0 + 3 <= n_blocks; ++k0) {
    double tn = 0, tr = 0, lim = 0;
    const bool ok_n = trend(r.blocks_nC, k0, &tn, &lim), ok_r = trend(r.blocks_rhoEE, k0, &tr, &lim);
    char t_text[160];
    std::snprintf(t_text, sizeof t_text, ": |trend| / its error = %.3g (n_C), %.3g (rho_EE), t limit %.3g (%zu dof)",
                  tn, tr, lim, n_blocks - k0 - 2);
    const std::string what = "windows from strain " + exact_text(r.blocks_nC[k0].strain_from) + t_text;
    if (ok_n && ok_r) {
      const double from = r.blocks_nC[k0].strain_from;
      if (r.final_window_short || from > r.final_nC.strain_from + 1e-12) {
        r.reason = "no significant trend only " + what + ", after the start of the final averaging window";
        return r;
      }
      r.steady = true;
      r.steady_strain = from;
      r.reason = "no significant trend in the " + std::to_string(n_blocks - k0) + " " + what +
                 (last_fail.empty() ? "" : "; a trend from the window before: " + last_fail);
      return r;
    }
    last_fail = what;
  }
  r.reason = "a significant trend in every run of three or more windows up to the end; the last: " + last_fail;
  return r;
}

QuasiStatic quasi_static(std::span<const double> inertia, const SteadyParams& p) {
  p.validate();
  QuasiStatic q;
  q.n = inertia.size();
  std::vector<double> finite;
  for (double v : inertia) {
    if (std::isnan(v)) throw DataError("inertia_number holds NaN");
    if (!(v <= p.inertia_limit)) ++q.n_above;
    if (std::isfinite(v)) {
      finite.push_back(v);
      q.max_finite = std::max(q.max_finite, v);
    } else {
      ++q.n_infinite;
    }
  }
  if (q.n == 0) {
    q.reason = "no samples";
    return q;
  }
  q.frac_above = static_cast<double>(q.n_above) / static_cast<double>(q.n);
  // +inf samples sort above every finite one
  std::vector<double> all(inertia.begin(), inertia.end());
  q.median = median(all);
  q.quasi_static = q.frac_above <= p.inertia_fraction;
  q.reason = exact_text(100 * q.frac_above) + " % of " + std::to_string(q.n) + " shear samples have I > " +
             exact_text(p.inertia_limit) + " (" + std::to_string(q.n_infinite) + " with P <= 0); " +
             (q.quasi_static ? "quasi-static (at most " : "OUTSIDE the quasi-static limit (more than ") +
             exact_text(100 * p.inertia_fraction) + " %)";
  return q;
}

}  // namespace quakes
