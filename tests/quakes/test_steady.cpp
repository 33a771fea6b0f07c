// tests/quakes/test_steady.cpp -- the steady-state check (quakes/analysis/steady.h) on hand
// series and seeded synthetic series with known answers: the batch-means window mean against
// the hand formula, windows and MSER batches aligned on the series end, the MSER truncation
// against a hand implementation (batch means, MSER(d) over d <= B/2, the later of n_C and
// rho_EE), batch edges on sample strains, stationary series steady from near their start.
// Drifts and short series: test_steady_drift.cpp; quasi-static fraction, parameters and the
// CLI: test_steady_params.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "quakes/analysis/steady.h"
#include "steady_series.h"

using namespace quakes;
using namespace steadytest;

namespace {

// The hand formula: mean of all samples; se = sd(batch means, n - 1) / sqrt(batches) with
// batches of equal length (written out with plain loops, independently of the library).
void hand_window(const std::vector<double>& x, std::size_t from, std::size_t to, int batches, double* m, double* se) {
  double sum = 0;
  for (std::size_t i = from; i < to; ++i) sum += x[i];
  *m = sum / static_cast<double>(to - from);
  const std::size_t len = (to - from) / static_cast<std::size_t>(batches);
  std::vector<double> bm;
  for (int b = 0; b < batches; ++b) {
    double t = 0;
    for (std::size_t i = 0; i < len; ++i) t += x[from + static_cast<std::size_t>(b) * len + i];
    bm.push_back(t / static_cast<double>(len));
  }
  double bsum = 0;
  for (double v : bm) bsum += v;
  const double bmean = bsum / batches;
  double ss = 0;
  for (double v : bm) ss += (v - bmean) * (v - bmean);
  *se = std::sqrt(ss / (batches - 1)) / std::sqrt(static_cast<double>(batches));
}

}  // namespace

// ---------------------------------------------------------------------------------------
// (1) window_mean

TEST(Steady, WindowMeanIsTheBatchMeansFormulaOnAHandSeries) {
  // 1 .. 20 in 4 batches: batch means 3, 8, 13, 18, mean 10.5,
  // sd = sqrt((7.5^2 + 2.5^2 + 2.5^2 + 7.5^2) / 3) = sqrt(125 / 3), se = sd / 2.
  std::vector<double> strain, x;
  for (int i = 0; i < 20; ++i) {
    strain.push_back(0.1 * i);
    x.push_back(i + 1.0);
  }
  const WindowMean w = window_mean(strain, x, 0, 20, 4);
  EXPECT_EQ(w.n, 20u);
  EXPECT_DOUBLE_EQ(w.mean, 10.5);
  EXPECT_NEAR(w.se, std::sqrt(125.0 / 3.0) / 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(w.strain_from, 0.0);
  EXPECT_DOUBLE_EQ(w.strain_to, strain[19]);

  // An irregular series, whole and as a sub-range, against the hand formula.
  const std::vector<double> y = {3.1, -0.4, 2.7, 5.5, 1.0, 0.2, 4.4, -2.3, 3.3, 0.9,
                                 1.8, 2.2, -1.1, 6.0, 0.5, 2.9, 3.7, -0.8, 1.4, 2.6};
  double m = 0, se = 0;
  hand_window(y, 0, 20, 4, &m, &se);
  const WindowMean a = window_mean(strain, y, 0, 20, 4);
  EXPECT_NEAR(a.mean, m, 1e-12);
  EXPECT_NEAR(a.se, se, 1e-12);
  hand_window(y, 4, 16, 3, &m, &se);
  const WindowMean b = window_mean(strain, y, 4, 16, 3);
  EXPECT_EQ(b.n, 12u);
  EXPECT_NEAR(b.mean, m, 1e-12);
  EXPECT_NEAR(b.se, se, 1e-12);
  EXPECT_DOUBLE_EQ(b.strain_from, strain[4]);
  EXPECT_DOUBLE_EQ(b.strain_to, strain[15]);

  // A constant series has no error; fewer samples than batches: the error is NaN; an empty
  // window has no samples.
  const std::vector<double> c(20, 7.25);
  EXPECT_EQ(window_mean(strain, c, 0, 20, 5).se, 0.0);
  EXPECT_DOUBLE_EQ(window_mean(strain, c, 0, 20, 5).mean, 7.25);
  EXPECT_TRUE(std::isnan(window_mean(strain, y, 0, 3, 4).se));
  EXPECT_EQ(window_mean(strain, y, 5, 5, 4).n, 0u);
}

// ---------------------------------------------------------------------------------------
// (2) windows, the MSER truncation by hand, stationary series

TEST(Steady, WindowsAreAlignedOnTheSeriesEnd) {
  // Strain 0.2 .. 3: five windows of 0.5 ending at 3; the leading 0.2 .. 0.5 is dropped.
  const Steady s = flat(11, 200, 3000);
  const SteadyResult r = steady_of(s);
  ASSERT_EQ(r.blocks_nC.size(), 5u);
  ASSERT_EQ(r.blocks_rhoEE.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) {
    EXPECT_DOUBLE_EQ(r.blocks_nC[k].strain_from, 0.5 + 0.5 * static_cast<double>(k)) << k;
    EXPECT_DOUBLE_EQ(r.blocks_rhoEE[k].strain_from, r.blocks_nC[k].strain_from) << k;
    EXPECT_EQ(r.blocks_nC[k].n, k == 4 ? 501u : 500u) << k;  // the last window holds the end sample
    // each window's mean and error are window_mean over its samples
    const std::size_t from = 300 + 500 * k, to = k == 4 ? s.strain.size() : from + 500;
    const WindowMean w = window_mean(s.strain, s.n_C, from, to, 10);
    EXPECT_DOUBLE_EQ(r.blocks_nC[k].mean, w.mean) << k;
    EXPECT_DOUBLE_EQ(r.blocks_nC[k].se, w.se) << k;
    EXPECT_DOUBLE_EQ(r.blocks_rhoEE[k].mean, window_mean(s.strain, s.rho_EE, from, to, 10).mean) << k;
  }
  EXPECT_DOUBLE_EQ(r.blocks_nC.back().strain_to, 3.0);
  // the final window: the last strain 1 (samples from strain 2)
  EXPECT_DOUBLE_EQ(r.final_nC.strain_from, 2.0);
  EXPECT_DOUBLE_EQ(r.final_nC.strain_to, 3.0);
  EXPECT_EQ(r.final_nC.n, 1001u);
  EXPECT_FALSE(r.final_window_short);
  // steady.block sets only the reported windows: the MSER truncation is the same with windows
  // of 0.25.
  SteadyParams quarter;
  quarter.block = 0.25;
  const SteadyResult q = steady_of(s, quarter);
  EXPECT_EQ(q.blocks_nC.size(), 11u);
  EXPECT_EQ(q.reason, r.reason);
  EXPECT_EQ(q.steady, r.steady);
}

TEST(Steady, MserTruncationIsTheHandOnesOnBatchesAlignedOnTheSeriesEnd) {
  // Strain 0.02 .. 1.9: 37 batches of 0.05 ending at 1.9 (the leading 0.02 .. 0.05 is
  // dropped), so a truncation d starts the steady part at strain 0.05 + 0.05 d.
  const Steady s = flat(11, 20, 1900);
  const SteadyResult r = steady_of(s);
  Truncation t;
  ASSERT_TRUE(truncation_of(r.reason, &t)) << r.reason;
  EXPECT_EQ(t.B, 37u);
  EXPECT_TRUE(contains(r.reason, "of 37 batches of 0.05 strain: steady part from strain ")) << r.reason;
  ASSERT_TRUE(r.steady) << r.reason;
  EXPECT_NEAR(r.steady_strain, 0.05 + 0.05 * static_cast<double>(std::max(t.d_n, t.d_r)), 1e-12) << r.reason;
  expect_hand_rule(s, r, 50, "flat 0.02 .. 1.9");

  // A noise-free step of n_C at strain 0.9 of 0 .. 3 (rho_EE constant): MSER(d) is exactly 0
  // from batch 18 on and positive before it, so the truncation is 18 (n_C) and 0 (rho_EE),
  // steady from 0.9 exactly.
  Steady step = flat(1);
  for (std::size_t i = 0; i < step.strain.size(); ++i) {
    step.n_C[i] = i < 900 ? 1.0 : 0.0;
    step.rho_EE[i] = 50.0;
  }
  const SteadyResult st = steady_of(step);
  EXPECT_TRUE(contains(st.reason, "MSER truncation after 18 (n_C) and 0 (rho_EE) of 60 batches")) << st.reason;
  EXPECT_TRUE(st.steady) << st.reason;
  EXPECT_DOUBLE_EQ(st.steady_strain, 0.9) << st.reason;

  // The hand rule on stationary, drifting and drift-then-flat series of several lengths and
  // batch widths (batches of 0.05 = 50 samples and 0.1 = 100 samples); edges that fall off
  // their samples in floating point: BatchEdgesOnSampleStrainsAreExact.
  SteadyParams wide;
  wide.batch = 0.1;
  int n_steady = 0, n_drifting = 0;
  for (std::uint64_t seed = 30; seed < 36; ++seed)
    for (std::size_t last : {1000u, 1500u, 1900u, 8000u}) {
      auto stop = [](double e) { return e < 1.2 ? 0.4 * (1.2 - e) : 0.0; };
      auto none = [](double) { return 0.0; };
      auto ramp = [](double e) { return 2.0 * e; };
      const Steady cases[] = {flat(seed, 0, last), series(seed, 0, last, stop, none), series(seed, 0, last, none, ramp)};
      for (const Steady& c : cases) {
        const std::string what = "seed " + std::to_string(seed) + " to " + std::to_string(last);
        const SteadyResult a = steady_of(c);
        expect_hand_rule(c, a, 50, what);
        expect_hand_rule(c, steady_of(c, wide), 100, what + ", batch 0.1");
        n_steady += a.steady;
        n_drifting += contains(a.reason, "drifting");
      }
    }
  // both outcomes occur among them (the hand rule is not checked on one side only)
  std::printf("steady: hand MSER rule on 72 series: %d steady, %d drifting\n", n_steady, n_drifting);
  EXPECT_GT(n_steady, 10);
  EXPECT_GT(n_drifting, 10);
}

// A sample exactly on a batch edge belongs to the later batch ([from, to)). An edge computed
// as end - k * batch in floating point can land just past its sample (end 3, batch 0.05:
// 3 - 43 * 0.05 = 0.8500000000000001); the library places edges with a tolerance, so a
// noise-free step at 0.85 is steady from 0.85 (not 0.851), and a series of strain 0 .. 2.37,
// where 14 of the 47 edges of batches of 0.05 (6 of 23 of 0.1) would otherwise be one sample
// late, follows the hand rule.
TEST(Steady, BatchEdgesOnSampleStrainsAreExact) {
  Steady step = flat(1);
  for (std::size_t i = 0; i < step.strain.size(); ++i) {
    step.n_C[i] = i < 850 ? 1.0 : 0.0;
    step.rho_EE[i] = 50.0;
  }
  const SteadyResult r = steady_of(step);
  EXPECT_TRUE(r.steady) << r.reason;
  EXPECT_DOUBLE_EQ(r.steady_strain, 0.85) << r.reason;
  const Steady s = flat(33, 0, 2370);
  SteadyParams wide;
  wide.batch = 0.1;
  expect_hand_rule(s, steady_of(s), 50, "flat 0 .. 2.37");
  expect_hand_rule(s, steady_of(s, wide), 100, "flat 0 .. 2.37, batch 0.1");
}

TEST(Steady, StationaryNoiseIsSteadyFromNearItsStartAndAveragesToTheTrueValue) {
  const Steady s = flat(4);
  const SteadyResult r = steady_of(s);
  ASSERT_EQ(r.blocks_nC.size(), 6u);
  EXPECT_TRUE(r.steady) << r.reason;
  EXPECT_LE(r.steady_strain, 0.5) << r.reason;
  EXPECT_TRUE(contains(r.reason, "MSER truncation after ")) << r.reason;
  EXPECT_TRUE(contains(r.reason, " of 60 batches of 0.05 strain: steady part from strain ")) << r.reason;
  EXPECT_FALSE(contains(r.reason, "drifting")) << r.reason;
  // Final window (strain 2 .. 3, 1001 samples): se of white noise ~ sigma / sqrt(1001) (the
  // batch estimate scatters by ~25 % with 10 batches); mean within 4 se of the truth.
  const double want_se_nC = 0.05 / std::sqrt(1001.0), want_se_rho = 0.5 / std::sqrt(1001.0);
  EXPECT_GT(r.final_nC.se, 0.5 * want_se_nC);
  EXPECT_LT(r.final_nC.se, 1.6 * want_se_nC);
  EXPECT_GT(r.final_rhoEE.se, 0.5 * want_se_rho);
  EXPECT_LT(r.final_rhoEE.se, 1.6 * want_se_rho);
  EXPECT_NEAR(r.final_nC.mean, 6.0, 4 * r.final_nC.se);
  EXPECT_NEAR(r.final_rhoEE.mean, 50.0, 4 * r.final_rhoEE.se);
  EXPECT_NEAR(r.final_shear_stress.mean, 100.0, 4 * r.final_shear_stress.se);
  EXPECT_GT(r.final_shear_stress.se, 0.0);

  // Over 40 seeds: a stationary series (60 batches) is steady from strain <= 0.5 (a
  // truncation of at most 10 batches) in nearly all; when steady, from a strain at or before
  // the final averaging window.
  int steady = 0, early = 0;
  double latest = 0;
  for (std::uint64_t seed = 100; seed < 140; ++seed) {
    const SteadyResult q = steady_of(flat(seed));
    EXPECT_EQ(std::isnan(q.steady_strain), !q.steady) << seed;
    steady += q.steady;
    early += q.steady_strain <= 0.5;  // false for NaN
    if (q.steady) {
      EXPECT_LE(q.steady_strain, q.final_nC.strain_from) << seed;
      latest = std::max(latest, q.steady_strain);
    }
    if (!(q.steady_strain <= 0.5)) std::printf("  seed %d: %s\n", static_cast<int>(seed), q.reason.c_str());
  }
  std::printf("steady: stationary white noise, 40 seeds: %d steady, %d of them from strain <= 0.5, latest %g\n",
              steady, early, latest);
  EXPECT_GE(steady, 36);  // 40 seen
  EXPECT_GE(early, 36);   // 38 seen (the others from 0.7 and 1.35)
}

// rho_K / rho_EE by hand: ratios 0.01 ... 1.00 (100 samples) and one with rho_EE = 0.
TEST(KineticRatio, MedianPercentileAndInfiniteByHand) {
  std::vector<double> k, e;
  for (int i = 1; i <= 100; ++i) {
    k.push_back(0.01 * i);
    e.push_back(1.0);
  }
  k.push_back(1.0);
  e.push_back(0.0);  // no elastic energy: infinite
  const KineticRatio r = kinetic_ratio(k, e);
  EXPECT_EQ(r.n, 101u);
  EXPECT_EQ(r.n_infinite, 1u);
  EXPECT_DOUBLE_EQ(r.median, 0.51);      // the 51st of 101 sorted values
  EXPECT_DOUBLE_EQ(r.p99, 1.0);          // rank ceil(99.99) = 100: the largest finite, 1.00
  EXPECT_DOUBLE_EQ(r.max_finite, 1.0);
  EXPECT_THROW(kinetic_ratio(k, std::vector<double>(3, 1.0)), DataError);
}
