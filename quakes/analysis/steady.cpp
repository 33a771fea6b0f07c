#include "quakes/analysis/steady.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "quakes/analysis/errors.h"

namespace quakes {

void SteadyParams::validate() const {
  if (!(std::isfinite(block) && block > 0)) throw InputError("steady.block must be > 0 (got " + exact_text(block) + ")");
  if (batches < 2) throw InputError("steady.batches must be >= 2 (got " + std::to_string(batches) + ")");
  if (!(std::isfinite(batch) && batch > 0)) throw InputError("steady.batch must be > 0 (got " + exact_text(batch) + ")");
  if (!(std::isfinite(window) && window > 0)) throw InputError("steady.window must be > 0 (got " + exact_text(window) + ")");
  if (!(std::isfinite(inertia_limit) && inertia_limit > 0))
    throw InputError("steady.inertia_limit must be > 0 (got " + exact_text(inertia_limit) + ")");
  if (!(inertia_fraction >= 0 && inertia_fraction < 1))
    throw InputError("steady.inertia_fraction must be in [0, 1) (got " + exact_text(inertia_fraction) + ")");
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

namespace {

// Index of the first sample with strain >= s, where a sample within 1e-9 of a window's
// width below s counts as on the edge (end - k width is not exact in floating point).
std::size_t first_at(std::span<const double> strain, double s, double width) {
  return static_cast<std::size_t>(std::lower_bound(strain.begin(), strain.end(), s - 1e-9 * width) - strain.begin());
}

// The sample edges of count windows of `width` strain aligned on the end of the series.
std::vector<std::size_t> window_edges(std::span<const double> strain, std::size_t count, double width) {
  const std::size_t n = strain.size();
  const double end = strain[n - 1];
  std::vector<std::size_t> edge(count + 1);
  for (std::size_t k = 0; k <= count; ++k)
    edge[k] = k == count ? n : first_at(strain, end - static_cast<double>(count - k) * width, width);
  return edge;
}

// MSER on the batch means of x between the edges (White 1997; Franklin and White 2008): for
// each truncation d, MSER(d) = sum_{i>d} (y_i - ybar_d)^2 / (B - d)^2; returns the d that
// minimises it over the first half.
std::size_t mser_truncation(std::span<const double> x, const std::vector<std::size_t>& bedge) {
  const std::size_t n_batch = bedge.size() - 1;
  std::vector<double> y(n_batch);
  for (std::size_t k = 0; k < n_batch; ++k)
    y[k] = bedge[k + 1] > bedge[k] ? mean(x.subspan(bedge[k], bedge[k + 1] - bedge[k])) : x[bedge[k]];
  double sum = 0, sum2 = 0;  // of y[d..] accumulated from the end
  std::vector<double> v(n_batch, INFINITY);
  for (std::size_t d = n_batch; d-- > 0;) {
    sum += y[d];
    sum2 += y[d] * y[d];
    const double m = static_cast<double>(n_batch - d);
    if (m < 2) continue;
    const double ss = std::max(0.0, sum2 - sum * sum / m);
    v[d] = ss / (m * m);
  }
  // Searched over the first half only: near the end MSER(d) rests on a few batches and
  // falls to 0 by chance (the statistic's known end effect).
  std::size_t best = 0;
  double best_v = INFINITY;
  for (std::size_t d = 0; 2 * d <= n_batch; ++d)
    if (v[d] < best_v) {
      best_v = v[d];
      best = d;
    }
  return best;
}

// The final window's and the blocks' means.
void window_means(std::span<const double> strain, std::span<const double> n_C, std::span<const double> rho_EE,
                  std::span<const double> shear_stress, const SteadyParams& p, SteadyResult& r) {
  const std::size_t n = strain.size();
  const double end = strain[n - 1];
  const double w_from = end - p.window;
  r.final_window_short = w_from < strain[0];
  const std::size_t f0 = r.final_window_short ? 0 : first_at(strain, w_from, p.window);
  r.final_nC = window_mean(strain, n_C, f0, n, p.batches);
  r.final_rhoEE = window_mean(strain, rho_EE, f0, n, p.batches);
  r.final_shear_stress = window_mean(strain, shear_stress, f0, n, p.batches);
  const auto n_blocks = static_cast<std::size_t>(std::floor((end - strain[0]) / p.block + 1e-9));
  const std::vector<std::size_t> edge = window_edges(strain, n_blocks, p.block);
  for (std::size_t k = 0; k < n_blocks; ++k) {
    r.blocks_nC.push_back(window_mean(strain, n_C, edge[k], edge[k + 1], p.batches));
    r.blocks_rhoEE.push_back(window_mean(strain, rho_EE, edge[k], edge[k + 1], p.batches));
  }
}

}  // namespace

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
  window_means(strain, n_C, rho_EE, shear_stress, p, r);
  // The steady part starts after the later of the MSER truncations of n_C and rho_EE.
  const auto n_batch = static_cast<std::size_t>(std::floor((strain[n - 1] - strain[0]) / p.batch + 1e-9));
  if (n_batch < 4) {
    r.reason = "shorter than four batches of " + exact_text(p.batch) + " strain";
    return r;
  }
  const std::vector<std::size_t> bedge = window_edges(strain, n_batch, p.batch);
  const std::size_t d_n = mser_truncation(n_C, bedge), d_r = mser_truncation(rho_EE, bedge);
  const std::size_t d = std::max(d_n, d_r);
  const double from = strain[bedge[d]];
  char text[256];
  std::snprintf(text, sizeof text,
                "MSER truncation after %zu (n_C) and %zu (rho_EE) of %zu batches of %g strain: steady part from strain %.4g",
                d_n, d_r, n_batch, p.batch, from);
  if (2 * d >= n_batch - 1) {
    r.reason = std::string(text) + ", at the end of the search range (half the run): drifting, or too short to tell";
    return r;
  }
  if (r.final_window_short) {
    r.reason = std::string(text) + "; but the series is shorter than the final averaging window (" +
               exact_text(p.window) + " strain)";
    return r;
  }
  if (from > r.final_nC.strain_from + 1e-12) {
    r.reason = std::string(text) + ", after the start of the final averaging window";
    return r;
  }
  r.steady = true;
  r.steady_strain = from;
  r.reason = text;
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
    q.quasi_static = false;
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

namespace quakes {

KineticRatio kinetic_ratio(std::span<const double> rho_K, std::span<const double> rho_EE) {
  if (rho_K.size() != rho_EE.size()) throw DataError("rho_K and rho_EE have different lengths");
  KineticRatio k;
  k.n = rho_K.size();
  if (k.n == 0) return k;
  std::vector<double> r(k.n);
  for (std::size_t i = 0; i < k.n; ++i) {
    r[i] = rho_EE[i] > 0 ? rho_K[i] / rho_EE[i] : std::numeric_limits<double>::infinity();
    if (std::isfinite(r[i])) k.max_finite = std::max(k.max_finite, r[i]);
    else ++k.n_infinite;
  }
  std::sort(r.begin(), r.end());
  k.median = median(r);
  // the 99th percentile as the order statistic at rank ceil(0.99 n) (from 1)
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(k.n)));
  k.p99 = r[std::max<std::size_t>(rank, 1) - 1];
  return k;
}

}  // namespace quakes
