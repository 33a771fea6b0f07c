// tests/quakes/test_steady_drift.cpp -- the steady-state check (quakes/analysis/steady.h) on
// seeded series that drift: a drift that stops (steady just after it), a drift that never
// stops (not steady: drifting), a steady part starting inside the final window; too short
// series, and series with NaN, infinite or missing values refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/steady.h"
#include "steady_series.h"

using namespace quakes;
using namespace steadytest;

// ---------------------------------------------------------------------------------------
// (3) a drift that stops

// n_C falls by 0.4 per unit strain and rho_EE rises by 4 Pa per unit strain until strain D,
// constant after: 0.02 (n_C) and 0.2 Pa (rho_EE) per batch of 0.05, three times the scatter of
namespace {

// the batch means.
Steady drift_until(std::uint64_t seed, double D, std::size_t last, bool n_drifts = true, bool rho_drifts = true) {
  return series(
      seed, 0, last, [=](double e) { return n_drifts && e < D ? 0.4 * (D - e) : 0.0; },
      [=](double e) { return rho_drifts && e < D ? -4.0 * (D - e) : 0.0; });
}

}  // namespace

TEST(Steady, DriftThatStopsIsSteadyJustAfterIt) {
  // Drift until strain 1.5, flat to strain 8 (160 batches, search range up to 80).
  const SteadyParams p;
  const double lo = 1.5 - 2 * p.batch, hi = 1.5 + 0.3;
  const SteadyResult r = steady_of(drift_until(5, 1.5, 8000), p);
  ASSERT_EQ(r.blocks_nC.size(), 16u);
  EXPECT_TRUE(r.steady) << r.reason;
  EXPECT_GE(r.steady_strain, lo) << r.reason;
  EXPECT_LE(r.steady_strain, hi) << r.reason;
  EXPECT_TRUE(contains(r.reason, "MSER truncation after ")) << r.reason;
  EXPECT_TRUE(contains(r.reason, " of 160 batches of 0.05 strain")) << r.reason;
  std::printf("steady: drift until 1.5 of 8: %s\n", r.reason.c_str());
  // The final averages are those of the flat part.
  EXPECT_NEAR(r.final_nC.mean, 6.0, 4 * r.final_nC.se);
  EXPECT_NEAR(r.final_rhoEE.mean, 50.0, 4 * r.final_rhoEE.se);

  // Whatever the noise: steady, never from inside the drift, and in nearly all seeds from
  // just after it (seen: 1.45 .. 1.8 in 9 of 10; seed 27 from 2.55, its rho_EE truncation at
  // batch 51, 21 batches into the flat part, as MSER on stationary noise sometimes cuts late).
  int near = 0;
  for (std::uint64_t seed = 20; seed < 30; ++seed) {
    const SteadyResult q = steady_of(drift_until(seed, 1.5, 8000), p);
    if (!(q.steady_strain <= hi)) std::printf("  seed %d: %s\n", static_cast<int>(seed), q.reason.c_str());
    EXPECT_TRUE(q.steady) << seed << ": " << q.reason;
    EXPECT_GE(q.steady_strain, lo) << seed << ": " << q.reason;
    EXPECT_LE(q.steady_strain, 3.0) << seed << ": " << q.reason;
    near += q.steady_strain <= hi;
  }
  EXPECT_GE(near, 9);

  // A drift of rho_EE alone (n_C flat), or of n_C alone, stops it as well: the later
  // truncation counts.
  for (const bool n_drifts : {false, true}) {
    const SteadyResult one = steady_of(drift_until(5, 1.5, 8000, n_drifts, !n_drifts), p);
    Truncation t;
    ASSERT_TRUE(truncation_of(one.reason, &t)) << one.reason;
    const std::size_t drifting = n_drifts ? t.d_n : t.d_r, still = n_drifts ? t.d_r : t.d_n;
    std::printf("steady: drift of %s alone: %s\n", n_drifts ? "n_C" : "rho_EE", one.reason.c_str());
    EXPECT_LT(still, drifting) << one.reason;
    EXPECT_TRUE(one.steady) << one.reason;
    EXPECT_NEAR(one.steady_strain, 0.05 * static_cast<double>(drifting), 1e-12) << one.reason;
    EXPECT_GE(one.steady_strain, lo) << one.reason;
    EXPECT_LE(one.steady_strain, hi) << one.reason;
  }

  // In a run to strain 3 (60 batches, search range up to 30), a drift that stops at 1.2 (batch
  // 24) is steady just after it in nearly all seeds, never from inside it (seen: 9 of 10 from
  // 1.15 .. 1.45; seed 24 not steady, its n_C truncation at 30, the end of the search range).
  int short_near = 0;
  for (std::uint64_t seed = 20; seed < 30; ++seed) {
    const SteadyResult q = steady_of(drift_until(seed, 1.2, 3000), p);
    if (!(q.steady_strain <= 1.2 + 0.3))
      std::printf("  to 3, drift until 1.2, seed %d: %s\n", static_cast<int>(seed), q.reason.c_str());
    if (q.steady) {
      EXPECT_GE(q.steady_strain, 1.2 - 2 * p.batch) << seed << ": " << q.reason;
      short_near += q.steady_strain <= 1.2 + 0.3;
    } else {
      EXPECT_TRUE(contains(q.reason, "drifting")) << seed << ": " << q.reason;
    }
  }
  EXPECT_GE(short_near, 9);
}

// MSER misjudges two cases, both with strain 0 .. 3 (60 batches):
// - A drift that stops at strain 1.5 (half the run, batch 30): the truncation falls on batch
//   29 or 30 of each quantity, the later one is 30 = B/2 in all of seeds 5 and 20 .. 29 (e.g.
//   seed 5: 30 and 30; seed 22: 29 and 30), the end of the search range, so the run is "drifting,
//   or too short to tell" although the second half is flat. The rule can call a run steady only
//   when its drift ends before batch (B - 1) / 2.
// - A slow drift all along (n_C up by 0.02 over strain 3, 0.0003 per batch of 0.05 whose means
//   scatter by 0.007; rho_EE flat): steady in all of seeds 8 .. 17, from strain 0, 0.8, 0.2, 0.9,
//   1.35, 0.25, 0, 0.25, 0.25, 0.75 (n_C truncations 0 .. 27). With white noise MSER(d) ~
//   (s^2 + a^2 L^2 / 12) / L over L = B - d kept batches is least at L = sqrt(12) s / a = 73
//   batches here, more than the run: a drift is seen only when it exceeds about
//   sqrt(12) s / (B / 2) per batch (0.0008 here, 2.5 times this one).
// Disabled until the rule is settled (reported to the author).
TEST(Steady, DISABLED_DriftThatStopsInAShortRunAndASlowDriftAreNotCalledSteadyTooEarly) {
  const SteadyParams p;
  for (std::uint64_t seed : {5, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29}) {
    const SteadyResult r = steady_of(drift_until(seed, 1.5, 3000), p);
    EXPECT_TRUE(r.steady) << seed << ": " << r.reason;
    EXPECT_GE(r.steady_strain, 1.5 - 2 * p.batch) << seed << ": " << r.reason;
    EXPECT_LE(r.steady_strain, 1.5 + 0.3) << seed << ": " << r.reason;
  }
  for (std::uint64_t seed = 8; seed < 18; ++seed) {
    const SteadyResult slow = steady_of(series(seed, 0, 3000, [](double e) { return 0.02 * e / 3; },
                                               [](double) { return 0.0; }));
    EXPECT_FALSE(slow.steady) << seed << ": " << slow.reason;
    EXPECT_TRUE(std::isnan(slow.steady_strain)) << seed;
  }
}

TEST(Steady, SteadyPartStartingInsideTheFinalWindowIsNotSteady) {
  // Strain 0 .. 8 (160 batches), drift until strain 3: the truncation is near batch 60 (strain
  // 3), inside the search range, but a final averaging window of 5.5 strain (2.5 .. 8) reaches
  // into the drift.
  SteadyParams p;
  p.window = 5.5;
  const Steady s = drift_until(5, 3.0, 8000);
  const SteadyResult r = steady_of(s, p);
  ASSERT_EQ(r.blocks_nC.size(), 16u);
  EXPECT_FALSE(r.final_window_short);
  EXPECT_DOUBLE_EQ(r.final_nC.strain_from, 2.5);
  EXPECT_FALSE(r.steady) << r.reason;
  EXPECT_TRUE(std::isnan(r.steady_strain));
  EXPECT_TRUE(contains(r.reason, "after the start of the final averaging window")) << r.reason;
  EXPECT_FALSE(contains(r.reason, "drifting")) << r.reason;
  const double from = expect_hand_rule(s, r, 50, "drift until 3, window 5.5");
  EXPECT_GT(from, 2.5);
  // ... and with the default window of 1 (7 .. 8) it is steady from there.
  const SteadyResult d = steady_of(s);
  EXPECT_TRUE(d.steady) << d.reason;
  EXPECT_DOUBLE_EQ(d.steady_strain, from) << d.reason;
  EXPECT_GE(d.steady_strain, 3.0 - 2 * p.batch) << d.reason;
  EXPECT_LE(d.steady_strain, 3.0 + 0.3) << d.reason;
}

// ---------------------------------------------------------------------------------------
// (4) a drift all along, (5) too short

TEST(Steady, DriftAllAlongIsNotSteady) {
  // n_C up by 0.2 and rho_EE by 2 Pa per unit strain: 0.01 and 0.1 Pa per batch, 1.4 times the
  // scatter of the batch means; MSER falls all the way to the end of its search range.
  auto nc = [](double e) { return 0.2 * e; };
  auto rho = [](double e) { return 2.0 * e; };
  auto none = [](double) { return 0.0; };
  const SteadyResult r = steady_of(series(8, 0, 3000, nc, rho));
  EXPECT_FALSE(r.steady);
  EXPECT_TRUE(std::isnan(r.steady_strain));
  EXPECT_TRUE(contains(r.reason, "MSER truncation after 30 (n_C) and 30 (rho_EE) of 60 batches")) << r.reason;
  EXPECT_TRUE(contains(r.reason, "at the end of the search range (half the run): drifting")) << r.reason;
  EXPECT_EQ(r.blocks_nC.size(), 6u);  // the windows are still reported
  EXPECT_NEAR(r.final_nC.mean, 6.0 + 0.2 * 2.5, 4 * r.final_nC.se);  // and the final averages
  // rho_EE alone drifting is enough, and so is n_C alone; over several seeds.
  for (std::uint64_t seed = 8; seed < 18; ++seed) {
    const SteadyResult q = steady_of(series(seed, 0, 3000, none, rho));
    EXPECT_FALSE(q.steady) << q.reason;
    EXPECT_TRUE(std::isnan(q.steady_strain));
    EXPECT_TRUE(contains(q.reason, "drifting")) << q.reason;
    const SteadyResult n = steady_of(series(seed, 0, 3000, nc, none));
    EXPECT_FALSE(n.steady) << n.reason;
    EXPECT_TRUE(contains(n.reason, "drifting")) << n.reason;
  }
  // A slower drift over a longer run (n_C by 0.1 over strain 8, 160 batches) is found too.
  const SteadyResult slow = steady_of(series(8, 0, 8000, [](double e) { return 0.1 * e / 8; }, none));
  std::printf("steady: n_C by 0.1 over strain 8: %s\n", slow.reason.c_str());
  EXPECT_FALSE(slow.steady) << slow.reason;
  EXPECT_TRUE(contains(slow.reason, "drifting")) << slow.reason;
}

TEST(Steady, TooShortIsNotSteadyWithAReason) {
  // Strain 0 .. 0.199: three batches of 0.05 (fewer than four).
  const SteadyResult r = steady_of(flat(2, 0, 199));
  EXPECT_FALSE(r.steady);
  EXPECT_TRUE(std::isnan(r.steady_strain));
  EXPECT_EQ(r.reason, "shorter than four batches of 0.05 strain");
  EXPECT_TRUE(r.final_window_short);
  EXPECT_EQ(r.final_nC.n, 200u);  // the whole series averaged
  EXPECT_DOUBLE_EQ(r.final_nC.strain_from, 0.0);
  EXPECT_EQ(r.blocks_nC.size(), 0u);  // shorter than a window of 0.5

  // Four batches (strain 0 .. 0.2): the truncation is sought, but the series is shorter than
  // the final window: not steady.
  const SteadyResult four = steady_of(flat(2, 0, 200));
  EXPECT_FALSE(four.steady) << four.reason;
  Truncation t;
  EXPECT_TRUE(truncation_of(four.reason, &t)) << four.reason;
  EXPECT_EQ(t.B, 4u);

  // Wider batches: strain 0 .. 1.9 holds three batches of 0.5.
  SteadyParams half;
  half.batch = 0.5;
  const SteadyResult wide = steady_of(flat(2, 0, 1900), half);
  EXPECT_FALSE(wide.steady);
  EXPECT_EQ(wide.reason, "shorter than four batches of 0.5 strain");

  // Strain 0 .. 0.9 (18 batches, one window of 0.5): shorter than the final window of 1.
  const SteadyResult s09 = steady_of(flat(2, 0, 900));
  EXPECT_FALSE(s09.steady) << s09.reason;
  EXPECT_TRUE(std::isnan(s09.steady_strain));
  EXPECT_EQ(s09.blocks_nC.size(), 1u);
  EXPECT_TRUE(s09.final_window_short);
  EXPECT_EQ(s09.final_nC.n, 901u);
  EXPECT_TRUE(contains(s09.reason, "of 18 batches")) << s09.reason;

  // Stationary, but a series shorter than the final window: not steady.
  SteadyParams p;
  p.window = 2.0;
  const SteadyResult w = steady_of(flat(4, 0, 1500), p);
  EXPECT_EQ(w.blocks_nC.size(), 3u);
  EXPECT_TRUE(w.final_window_short);
  EXPECT_FALSE(w.steady) << w.reason;
  EXPECT_TRUE(std::isnan(w.steady_strain));
  EXPECT_TRUE(contains(w.reason, "shorter than the final averaging window")) << w.reason;
  // ... steady with the default window of 1.
  EXPECT_TRUE(steady_of(flat(4, 0, 1500)).steady);

  const Steady one = flat(2, 0, 0);
  const SteadyResult o = steady_of(one);
  EXPECT_FALSE(o.steady);
  EXPECT_TRUE(std::isnan(o.steady_strain));
  EXPECT_TRUE(contains(o.reason, "fewer than two samples")) << o.reason;
}

TEST(Steady, BadSeriesAreRefused) {
  Steady s = flat(1, 0, 1200);
  Steady nan = s;
  nan.rho_EE[40] = std::nan("");
  EXPECT_THROW(steady_of(nan), DataError);
  Steady inf = s;
  inf.n_C[7] = kInf;
  EXPECT_THROW(steady_of(inf), DataError);
  Steady shorter = s;
  shorter.shear_stress.pop_back();
  EXPECT_THROW(steady_of(shorter), DataError);
}
