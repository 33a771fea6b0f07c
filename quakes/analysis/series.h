// quakes/analysis/series.h -- what every analysis needs from a plain time series: checks
// (finite, equal lengths, strain sampled at a fixed step), robust location and scale, and
// the lag in samples of the increment interval.
//
// The shear stage samples at fixed time steps with the walls at constant speed, so at fixed
// strain steps dgamma. The increment interval dt_q (SPEC section 4) is a strain step, and
// L = round(dt_q / dgamma) samples (L >= 1).
//
// Robust scale: sigma = 1.4826 MAD, MAD = median |x - median(x)|; the factor makes sigma the
// standard deviation for Gaussian data (Hampel 1974, J. Am. Stat. Assoc. 69, 383).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "quakes/analysis/params.h"

namespace quakes {

// Throws DataError naming the series, the sample and its value if any entry is NaN or
// infinite (allow_pos_inf: +inf is accepted, e.g. the inertia number where P <= 0).
void require_finite(std::span<const double> x, const std::string& name, bool allow_pos_inf = false);
// Throws DataError unless x has n entries.
void require_length(std::span<const double> x, std::size_t n, const std::string& name);

double mean(std::span<const double> x);
double median(std::vector<double> x);  // by value: it reorders
// Sample variance about the mean (divides by n); 0 for fewer than two values.
double variance(std::span<const double> x);
// Pearson correlation; NaN when either series is constant.
double pearson(std::span<const double> x, std::span<const double> y);

struct StrainSampling {
  double step = 0;  // median strain step between samples
};

// Checks that strain rises at a fixed step (each step within 5 % of the median step) and
// returns that step. Throws DataError naming the first offending sample.
StrainSampling strain_sampling(std::span<const double> strain);

// L = round(dt_q / step); throws InputError when dt_q is below half a sample step and
// DataError when the series holds fewer than min_lags * L + 1 samples.
std::size_t lag_for(std::span<const double> strain, double dt_q, std::size_t min_lags);

}  // namespace quakes
