// tests/quakes/test_stats.cpp -- power-law fits give back a known exponent within the stated
// error, x_min is found above a non-power-law body, the model comparison prefers the true
// model, the b-value follows from the exponent, CCDFs by hand, and the fit agrees with the
// plfit command on the same samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/stats.h"
#include "test_util.h"

using namespace quakes;

namespace {

// Inverse CDF: x = x_min (1 - u)^(-1 / (alpha - 1)).
std::vector<double> power_law(std::size_t n, double alpha, double xmin, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> x(n);
  for (double& v : x) v = xmin * std::pow(1 - u(rng), -1 / (alpha - 1));
  return x;
}

// One fit per seed first_seed, first_seed + 1, ... (seeds of them), each of n samples from a
// power law of exponent alpha above x_min = 1.
std::vector<PowerLawFit> fits_over_seeds(std::size_t n, double alpha, std::uint64_t first_seed, int seeds,
                                         const StatsParams& p) {
  std::vector<PowerLawFit> fits;
  for (int s = 0; s < seeds; ++s) fits.push_back(fit_power_law(power_law(n, alpha, 1.0, first_seed + s), p));
  return fits;
}

// The fitted exponent within k times err of the true alpha.
bool within(const PowerLawFit& f, double alpha, double k, double err) { return std::abs(f.alpha - alpha) <= k * err; }

StatsParams no_bootstrap() {
  StatsParams p;
  p.p_precision = 0;
  p.error_resamples = 0;
  return p;
}

}  // namespace

TEST(Stats, PowerLawExponentWithinItsStatedErrorAtAKnownXmin) {
  // x_min fixed at the true start: alpha_err = (alpha-1)/sqrt(n) is the whole error, so about
  // 68 % of the fits lie within one alpha_err and all within three.
  const double alpha = 2.5;
  const int seeds = 60;
  StatsParams p = no_bootstrap();
  p.xmin = 1.0;
  int within1 = 0, within3 = 0;
  for (const PowerLawFit& f : fits_over_seeds(1000, alpha, 1000, seeds, p)) {
    ASSERT_TRUE(f.fitted) << f.reason;
    EXPECT_EQ(f.n_tail, 1000u);
    EXPECT_NEAR(f.alpha_err, (f.alpha - 1) / std::sqrt(1000.0), 1e-12);
    within1 += within(f, alpha, 1, f.alpha_err);
    within3 += within(f, alpha, 3, f.alpha_err);
  }
  std::printf("stats: alpha = 2.5, n = 1000, x_min known, %d seeds: %d within 1 alpha_err, %d within 3\n", seeds,
              within1, within3);
  EXPECT_GE(within1, 33);  // 68 % of 60 is 41; binomial 3 sigma below is 31
  EXPECT_LE(within1, 50);
  EXPECT_EQ(within3, seeds);
}

TEST(Stats, PowerLawExponentWithinItsBootstrapErrorWhenXminIsSearched) {
  // With x_min chosen by the KS distance, alpha also varies through x_min: the bootstrap
  // error covers that, CSN eq. 3.2 alone does not.
  const double alpha = 2.5;
  const int seeds = 12;
  StatsParams p = no_bootstrap();
  p.error_resamples = 40;
  int within1_boot = 0, within1_csn = 0, within3_boot = 0;
  for (const PowerLawFit& f : fits_over_seeds(400, alpha, 2000, seeds, p)) {
    ASSERT_TRUE(f.fitted) << f.reason;
    EXPECT_GE(f.xmin, 1.0);
    EXPECT_GT(f.alpha_err_bootstrap, 0.5 * f.alpha_err);
    within1_boot += within(f, alpha, 1, f.alpha_err_bootstrap);
    within3_boot += within(f, alpha, 3, f.alpha_err_bootstrap);
    within1_csn += within(f, alpha, 1, f.alpha_err);
  }
  std::printf("stats: alpha = 2.5, n = 400, x_min searched, %d seeds: %d within 1 bootstrap error (%d within 1 CSN "
              "error), %d within 3 bootstrap errors\n",
              seeds, within1_boot, within1_csn, within3_boot);
  EXPECT_GE(within1_boot, 5);
  EXPECT_EQ(within3_boot, seeds);
}

TEST(Stats, XminFoundAboveANonPowerLawBody) {
  // 1000 values uniform in [0.1, 1) below 1500 power-law values from x_min = 1.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.1, 1.0);
  std::vector<double> x = power_law(1500, 2.2, 1.0, 10);
  for (int k = 0; k < 1000; ++k) x.push_back(u(rng));
  const PowerLawFit f = fit_power_law(x, no_bootstrap());
  ASSERT_TRUE(f.fitted);
  EXPECT_NEAR(f.xmin, 1.0, 0.15);
  EXPECT_NEAR(f.alpha, 2.2, 3 * f.alpha_err);
  EXPECT_LT(f.n_tail, 1600u);
}

TEST(Stats, BootstrapPValueIsHighForAPowerLawAndLowForAnExponential) {
  StatsParams p = no_bootstrap();
  p.p_precision = 0.1;  // 25 replicates: enough to tell the two apart, cheap
  const PowerLawFit good = fit_power_law(power_law(300, 2.5, 1.0, 21), p);
  ASSERT_TRUE(good.fitted);
  EXPECT_GT(good.p_value, 0.1);
  std::mt19937_64 rng(22);
  std::exponential_distribution<double> ex(1.0);
  std::vector<double> e(300);
  for (double& v : e) v = 1.0 + ex(rng);
  p.xmin_method = "stratified";
  const PowerLawFit bad = fit_power_law(e, p);
  ASSERT_TRUE(bad.fitted);
  // Clauset, Shalizi & Newman's rule: p <= 0.1 rules the power law out (0.04 here).
  EXPECT_LE(bad.p_value, 0.1);
  // Same seed, same p-value.
  StatsParams again = no_bootstrap();
  again.p_precision = p.p_precision;
  EXPECT_EQ(fit_power_law(power_law(300, 2.5, 1.0, 21), again).p_value, good.p_value);
}

TEST(Stats, LikelihoodRatioPrefersTheTrueModel) {
  const PowerLawFit pl = fit_power_law(power_law(2000, 2.0, 1.0, 31), no_bootstrap());
  EXPECT_GT(pl.vs_exponential.R, 0);
  EXPECT_EQ(pl.vs_exponential.favours, "power_law");

  // On exponential or lognormal data the KS search pushes x_min far into the tail, where
  // few values are left and no model can be told apart (CSN section 5); the comparison is
  // made here on the whole sample, x_min fixed at its start.
  std::mt19937_64 rng(32);
  std::exponential_distribution<double> ex(2.0);
  std::vector<double> e(2000);
  for (double& v : e) v = 1.0 + ex(rng);
  StatsParams fixed = no_bootstrap();
  fixed.xmin = 1.0;
  const PowerLawFit fe = fit_power_law(e, fixed);
  ASSERT_TRUE(fe.fitted) << fe.reason;
  EXPECT_EQ(fe.xmin, 1.0);
  EXPECT_EQ(fe.n_tail, 2000u);
  EXPECT_LT(fe.vs_exponential.R, 0);
  EXPECT_EQ(fe.vs_exponential.favours, "exponential");
  EXPECT_NEAR(fe.exp_lambda, 2.0, 0.2);

  std::lognormal_distribution<double> ln(0.0, 0.3);
  std::vector<double> l(2000);
  for (double& v : l) v = ln(rng);
  fixed.xmin = 0.8;
  const PowerLawFit fl = fit_power_law(l, fixed);
  ASSERT_TRUE(fl.fitted) << fl.reason;
  EXPECT_LT(fl.vs_lognormal.R, 0);
  EXPECT_EQ(fl.vs_lognormal.favours, "lognormal");
  // The truncated lognormal fit gives back the parameters it was drawn with.
  EXPECT_NEAR(fl.lognormal_mu, 0.0, 0.1);
  EXPECT_NEAR(fl.lognormal_sigma, 0.3, 0.05);
}

TEST(Stats, BValueFollowsFromTheExponent) {
  // N(>E) ~ E^-(alpha-1) and M = (2/3) log10 E give b = 1.5 (alpha - 1).
  const double alpha = 1.8;
  const std::vector<double> e = power_law(3000, alpha, 1e-3, 41);
  const BValue b = b_value(e, 1e-3);
  ASSERT_TRUE(b.fitted) << b.reason;
  EXPECT_EQ(b.n, 3000u);
  EXPECT_NEAR(b.b, 1.5 * (alpha - 1), 3 * b.b_err);
  EXPECT_NEAR(b.b_err, b.b / std::sqrt(3000.0), 1e-12);
  EXPECT_FALSE(b_value(e, 1e9).fitted);
  EXPECT_FALSE(b_value(e, 0).fitted);
}

TEST(Stats, CcdfByHand) {
  const Ccdf c = ccdf(std::vector<double>{3, 1, 2, 2});
  EXPECT_EQ(c.x, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(c.p, (std::vector<double>{1, 0.75, 0.25}));
  EXPECT_TRUE(ccdf(std::vector<double>{}).x.empty());
}

TEST(Stats, TooFewOrDegenerateSamplesAreNotFitted) {
  const PowerLawFit few = fit_power_law(power_law(10, 2.5, 1, 1), StatsParams{});
  EXPECT_FALSE(few.fitted);
  EXPECT_NE(few.reason.find("fewer than stats.min_samples = 20"), std::string::npos);
  const PowerLawFit same = fit_power_law(std::vector<double>(50, 2.0), StatsParams{});
  EXPECT_FALSE(same.fitted);
  std::vector<double> with_bad = power_law(100, 2.5, 1, 2);
  with_bad.push_back(-1);
  with_bad.push_back(std::nan(""));
  EXPECT_EQ(fit_power_law(with_bad, no_bootstrap()).n, 100u);
  StatsParams bad;
  bad.xmin_method = "golden";
  EXPECT_THROW(fit_power_law(with_bad, bad), InputError);
}

TEST(Stats, AgreesWithThePlfitCommand) {
  if (std::system("command -v plfit >/dev/null 2>&1") != 0) GTEST_SKIP() << "plfit command not installed (Debian: plfit)";
  testutil::TempDir dir;
  const std::vector<double> x = power_law(800, 2.3, 0.5, 51);
  {
    std::ofstream out(dir.file("x.txt"));
    out.precision(17);
    for (double v : x) out << v << "\n";
  }
  // plfit's own defaults: stratified x_min search, no finite-size correction.
  const auto r = testutil::run("plfit -c -b -p skip " + dir.file("x.txt"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  // Brief format: "<file>: C alpha xmin L D p"
  const std::string line = r.out.substr(r.out.find(": C ") + 4);
  double alpha = 0, xmin = 0, L = 0, D = 0;
  ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %lf", &alpha, &xmin, &L, &D), 4) << r.out;
  StatsParams p = no_bootstrap();
  p.xmin_method = "stratified";
  const PowerLawFit f = fit_power_law(x, p);
  EXPECT_NEAR(f.alpha, alpha, 1e-5 * alpha);
  EXPECT_NEAR(f.xmin, xmin, 1e-5 * xmin);
  EXPECT_NEAR(f.D, D, 1e-5);
  EXPECT_NEAR(f.log_likelihood, L, 1e-5 * std::abs(L));
  // The exhaustive search can only find an equal or smaller KS distance.
  EXPECT_LE(fit_power_law(x, no_bootstrap()).D, f.D + 1e-15);
}
