#include "quakes/analysis/series.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "common/text.h"
#include "quakes/analysis/errors.h"

namespace quakes {

std::string exact_text(double v) { return common::exact_text(v); }

void require_finite(std::span<const double> x, const std::string& name, bool allow_pos_inf) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = x[i];
    if (std::isfinite(v) || (allow_pos_inf && v > 0 && std::isinf(v))) continue;
    throw DataError(name + " is " + (std::isnan(v) ? "NaN" : exact_text(v)) + " at shear sample " + std::to_string(i) +
                    " (of " + std::to_string(x.size()) + "): the series must be finite");
  }
}

void require_length(std::span<const double> x, std::size_t n, const std::string& name) {
  if (x.size() != n)
    throw DataError(name + " has " + std::to_string(x.size()) + " samples, expected " + std::to_string(n) +
                    " (the length of strain)");
}

double mean(std::span<const double> x) {
  if (x.empty()) return 0.0;
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double median(std::vector<double> x) {
  if (x.empty()) return 0.0;
  const std::size_t n = x.size(), h = n / 2;
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(h), x.end());
  const double hi = x[h];
  if (n % 2 == 1) return hi;
  const double lo = *std::max_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(h));
  return 0.5 * (lo + hi);
}

double variance(std::span<const double> x) {
  if (x.size() < 2) return 0.0;
  const double m = mean(x);
  double s = 0;
  for (double v : x) s += (v - m) * (v - m);
  return s / static_cast<double>(x.size());
}

double pearson(std::span<const double> x, std::span<const double> y) {
  const double mx = mean(x), my = mean(y);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (sxx == 0 || syy == 0) return std::nan("");
  return sxy / std::sqrt(sxx * syy);
}

StrainSampling strain_sampling(std::span<const double> strain) {
  if (strain.size() < 2)
    throw DataError("strain has " + std::to_string(strain.size()) + " shear samples; at least 2 are needed");
  std::vector<double> steps(strain.size() - 1);
  for (std::size_t i = 0; i + 1 < strain.size(); ++i) {
    steps[i] = strain[i + 1] - strain[i];
    if (!(steps[i] > 0))
      throw DataError("strain does not increase between shear samples " + std::to_string(i) + " and " +
                      std::to_string(i + 1) + " (" + exact_text(strain[i]) + " -> " + exact_text(strain[i + 1]) +
                      "): the series must be sampled at increasing strain");
  }
  StrainSampling s;
  s.step = median(steps);
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const double dev = std::abs(steps[i] - s.step) / s.step;
    // A lag in samples means a strain step only if the sampling is regular.
    if (dev > 0.05)
      throw DataError("strain step between shear samples " + std::to_string(i) + " and " + std::to_string(i + 1) +
                      " is " + exact_text(steps[i]) + ", more than 5% away from the median step " +
                      exact_text(s.step) + ": the series must be sampled at a fixed strain step");
  }
  return s;
}

std::size_t lag_for(std::span<const double> strain, double dt_q, std::size_t min_lags) {
  const StrainSampling s = strain_sampling(strain);
  const double ratio = dt_q / s.step;
  if (!(ratio >= 0.5))
    throw InputError("increments.dt_q (" + exact_text(dt_q) + ") is shorter than half the sample strain step (" +
                     exact_text(s.step) + "): no lag of at least one sample");
  const auto lag = static_cast<std::size_t>(std::llround(ratio));
  if (strain.size() < min_lags * lag + 1)
    throw DataError("the shear stage has " + std::to_string(strain.size()) + " samples (strain " +
                    exact_text(strain.back() - strain.front()) + "), too short for increments.dt_q = " +
                    exact_text(dt_q) + " (" + std::to_string(lag) + " samples): at least " +
                    std::to_string(min_lags * lag + 1) + " samples (increments.min_lags = " +
                    std::to_string(min_lags) + " intervals) are needed");
  return lag;
}

}  // namespace quakes
