// tests/quakes/test_increments.cpp -- increments, correlation and the drho_EE CDF against
// hand computation; the interval of F(0); the lag; refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/increments.h"

using namespace quakes;

namespace {
std::vector<double> strain_clock(std::size_t n, double step) {
  std::vector<double> s;
  for (std::size_t i = 0; i < n; ++i) s.push_back(0.01 + step * static_cast<double>(i));
  return s;
}
}  // namespace

TEST(Increments, HandComputedExample) {
  // L = 1 (dt_q equals the strain step). By hand:
  //   n_C  = 0 1 3 2 2 5    -> dn   =  1  2 -1  0  3
  //   rho  = 4 3 1 2 2 0    -> drho = -1 -2  1  0 -2, mean(rho) = 2
  //   x = drho/2 = -0.5 -1 0.5 0 -1
  //   C: deviations dn - 1 = 0 1 -2 -1 2, drho + 0.8 = -0.2 -1.2 1.8 0.8 -1.2,
  //      sum of products -8, sums of squares 10 and 6.8 -> C = -8 / sqrt(68)
  //   F(0) = P(x <= 0) = 4/5, F(0-) = 3/5, P(x < -0.1) = 3/5.
  const std::vector<double> strain = strain_clock(6, 0.002), n_C = {0, 1, 3, 2, 2, 5}, rho = {4, 3, 1, 2, 2, 0};
  IncrementParams p;
  p.dt_q = 0.002;
  p.min_lags = 2;
  const IncrementResult r = compute_increments(strain, n_C, rho, p);
  EXPECT_EQ(r.lag, 1u);
  EXPECT_EQ(r.dn_C, (std::vector<double>{1, 2, -1, 0, 3}));
  EXPECT_EQ(r.drho_EE, (std::vector<double>{-1, -2, 1, 0, -2}));
  EXPECT_DOUBLE_EQ(r.mean_rhoEE, 2.0);
  EXPECT_DOUBLE_EQ(r.mean_nC, 13.0 / 6.0);
  EXPECT_NEAR(r.corr, -8.0 / std::sqrt(68.0), 1e-15);
  EXPECT_DOUBLE_EQ(r.cdf_at_zero, 0.8);
  EXPECT_DOUBLE_EQ(r.cdf_below_zero, 0.6);
  EXPECT_DOUBLE_EQ(r.frac_below, 0.6);
  EXPECT_EQ(r.cdf_x, (std::vector<double>{-1, -1, -0.5, 0, 0.5}));
  EXPECT_LE(r.ci_low, 0.6);
  EXPECT_GE(r.ci_high, 0.8);
}

TEST(Increments, LagIsTheStrainStepRounded) {
  const std::vector<double> strain = strain_clock(200, 0.00047), n(200, 1.0), rho(200, 1.0);
  IncrementParams p;
  EXPECT_EQ(compute_increments(strain, n, rho, p).lag, 13u);  // 0.006 / 0.00047 = 12.77
  p.dt_q = 0.0002;  // below half a step
  EXPECT_THROW(compute_increments(strain, n, rho, p), InputError);
}

TEST(Increments, LagOverlapsAreCountedInTheIntervalOfF0) {
  // Random-walk rho: increments over L samples overlap, so the indicator of x <= 0 is
  // correlated over ~L increments; g must be of that order and the interval wider than the
  // naive binomial one.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0, 1);
  const std::size_t n = 20000;
  std::vector<double> strain = strain_clock(n, 0.0005), nc(n), rho(n);
  double r = 100;
  for (std::size_t i = 0; i < n; ++i) {
    r += 0.1 * g(rng);
    rho[i] = r;
    nc[i] = 6 + 0.01 * g(rng);
  }
  const IncrementResult res = compute_increments(strain, nc, rho, IncrementParams{});
  EXPECT_GT(res.inefficiency, 0.5 * static_cast<double>(res.lag));
  EXPECT_LT(res.inefficiency, 4.0 * static_cast<double>(res.lag));
  const double naive = 1.96 * std::sqrt(0.25 / static_cast<double>(res.dn_C.size()));
  EXPECT_GT(res.ci_high - res.ci_low, 2 * naive * std::sqrt(0.5 * static_cast<double>(res.lag)));
  // A symmetric random walk: F(0) near 0.5 and inside its interval.
  EXPECT_LE(res.ci_low, 0.5);
  EXPECT_GE(res.ci_high, 0.5);
}

TEST(Increments, WilsonIntervalAndNormalQuantile) {
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_quantile(0.5), 0.0, 1e-12);
  double lo = 0, hi = 0;
  wilson_interval(0.5, 100, 0.95, lo, hi);  // 50 of 100: [0.4038, 0.5962]
  EXPECT_NEAR(lo, 0.40383, 1e-4);
  EXPECT_NEAR(hi, 0.59617, 1e-4);
  wilson_interval(0.0, 50, 0.95, lo, hi);  // 0 of 50: [0, z^2/(n+z^2)]
  EXPECT_NEAR(lo, 0.0, 1e-15);
  EXPECT_NEAR(hi, 3.8415 / (50 + 3.8415), 1e-4);
}

TEST(Increments, StatisticalInefficiencyOfKnownSeries) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> white(50000), ar(50000);
  double e = 0;
  for (std::size_t i = 0; i < white.size(); ++i) {
    white[i] = g(rng);
    e = 0.8 * e + g(rng);
    ar[i] = e;
  }
  EXPECT_NEAR(statistical_inefficiency(white), 1.0, 0.1);
  EXPECT_NEAR(statistical_inefficiency(ar), (1 + 0.8) / (1 - 0.8), 1.5);  // AR(1): (1+phi)/(1-phi) = 9
}

TEST(Increments, RefusesBadInput) {
  std::vector<double> strain = strain_clock(100, 0.0005), n(100, 6.0), rho(100, 10.0);
  auto expect_data_error = [&](const std::vector<double>& s, const std::vector<double>& nc, const std::vector<double>& r,
                               const std::string& part) {
    try {
      compute_increments(s, nc, r, IncrementParams{});
      FAIL() << "accepted: " << part;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  auto nan = n;
  nan[3] = std::nan("");
  expect_data_error(strain, nan, rho, "n_C is NaN at shear sample 3");
  auto inf = rho;
  inf[7] = INFINITY;
  expect_data_error(strain, n, inf, "rho_EE is inf at shear sample 7");
  const std::vector<double> s40(strain.begin(), strain.begin() + 40), n40(40, 6.0), r40(40, 10.0);
  expect_data_error(s40, n40, r40, "too short for increments.dt_q");
  auto back = strain;
  back[10] = back[9];
  expect_data_error(back, n, rho, "strain does not increase between shear samples 9 and 10");
  auto irregular = strain;
  for (std::size_t i = 50; i < irregular.size(); ++i) irregular[i] += 0.0002;
  expect_data_error(irregular, n, rho, "fixed strain step");
  expect_data_error(strain, n, std::vector<double>(100, 0.0), "mean rho_EE");
  expect_data_error(strain, std::vector<double>(99, 6.0), rho, "n_C has 99 samples");
  IncrementParams bad;
  bad.dt_q = -1;
  try {
    compute_increments(strain, n, rho, bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "increments.dt_q must be > 0 (got -1)");
  }
  bad = IncrementParams{};
  bad.confidence = 1.5;
  EXPECT_THROW(compute_increments(strain, n, rho, bad), InputError);
}
