// tests/quakes/test_detect.cpp -- the quake detector on synthetic series with known answers:
// planted up- and down-jumps in a noisy sawtooth (hit rate, timing, size, type, energy), pure
// noise (false-alarm rate, calibration of the noise scale), merging, parameter checks.
// The measured rates are printed ("detector: ...") for the closing notes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "quakes/analysis/detect.h"
#include "quakes/analysis/errors.h"
#include "synthetic.h"

using namespace quakes;

namespace {

struct Score {
  std::size_t planted = 0, hits = 0, exact_time = 0, false_alarms = 0, type_errors = 0;
  double worst_size_error = 0;    // |dn_C - jump| in units of the dn_C noise sigma, over hits
  double worst_energy_error = 0;  // Pa, over hits
};

// A planted jump at j (between samples j-1 and j) is hit by an event of the same sign whose
// interval brackets it: index_minus < j <= index_plus. Each event matches at most one jump.
Score score(const synth::Series& s, const DetectResult& r, double sigma_dn) {
  Score sc;
  sc.planted = s.at.size();
  std::vector<bool> used(r.events.size(), false);
  for (std::size_t k = 0; k < s.at.size(); ++k) {
    const std::size_t j = s.at[k];
    for (std::size_t e = 0; e < r.events.size(); ++e) {
      const Event& ev = r.events[e];
      if (used[e] || !(ev.index_minus < j && j <= ev.index_plus)) continue;
      used[e] = true;
      const int want = s.jump[k] > 0 ? 1 : 2;
      if (ev.type != want) {
        ++sc.type_errors;
        break;
      }
      ++sc.hits;
      if (ev.index_minus == j - 1 && ev.index_plus == j) ++sc.exact_time;
      sc.worst_size_error = std::max(sc.worst_size_error, std::abs(ev.dn_C - s.jump[k]) / sigma_dn);
      sc.worst_energy_error = std::max(sc.worst_energy_error, std::abs(ev.energy_drop - s.energy_drop[k]));
      break;
    }
  }
  for (bool u : used) sc.false_alarms += !u;
  return sc;
}

Score sweep_seeds(const synth::SawtoothSpec& spec, std::uint64_t first_seed, int n_seeds, const DetectParams& det) {
  Score total;
  IncrementParams inc;
  for (int k = 0; k < n_seeds; ++k) {
    const synth::Series s = synth::sawtooth(first_seed + static_cast<std::uint64_t>(k), spec);
    const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, inc, det);
    const Score sc = score(s, r, spec.noise * std::sqrt(2.0));
    total.planted += sc.planted;
    total.hits += sc.hits;
    total.exact_time += sc.exact_time;
    total.false_alarms += sc.false_alarms;
    total.type_errors += sc.type_errors;
    total.worst_size_error = std::max(total.worst_size_error, sc.worst_size_error);
    total.worst_energy_error = std::max(total.worst_energy_error, sc.worst_energy_error);
  }
  return total;
}

double rate(std::size_t a, std::size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }

}  // namespace

TEST(Detect, LagAndNoiseScaleOfTheSyntheticClock) {
  const synth::Series s = synth::pure_noise(1, {});
  const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, DetectParams{});
  EXPECT_EQ(r.lag, 12u);               // 0.006 / 0.0005
  EXPECT_EQ(r.merge_gap_samples, 6u);  // 0.003 / 0.0005
  EXPECT_EQ(r.sigma_source, "mad");
  // dn_C of white noise with sigma 0.01 has sigma 0.01 sqrt(2); the MAD estimate is within
  // a few per cent of it for 20000 increments.
  EXPECT_NEAR(r.sigma, 0.01 * std::sqrt(2.0), 0.03 * 0.01 * std::sqrt(2.0));
}

TEST(Detect, PlantedJumpsFoundAtTheRightTimeTypeAndSize) {
  synth::SawtoothSpec spec;  // SNR 8-20, half up, half down
  const Score sc = sweep_seeds(spec, 100, 10, DetectParams{});
  std::printf("detector: sawtooth SNR 8-20, %zu planted jumps (10 seeds x 20000 samples): hit rate %.4f (%zu), "
              "exact t-/t+ %.4f, type errors %zu, false alarms %zu (%.2e per increment), worst size error %.2f sigma, "
              "worst energy error %.4f Pa\n",
              sc.planted, rate(sc.hits, sc.planted), sc.hits, rate(sc.exact_time, sc.hits), sc.type_errors,
              sc.false_alarms, static_cast<double>(sc.false_alarms) / (10.0 * (20000 - 12)), sc.worst_size_error,
              sc.worst_energy_error);
  ASSERT_GT(sc.planted, 1000u);
  EXPECT_GE(rate(sc.hits, sc.planted), 0.99);
  EXPECT_EQ(sc.type_errors, 0u);
  EXPECT_GE(rate(sc.exact_time, sc.hits), 0.95);
  EXPECT_LE(sc.false_alarms, 2u);
  // Size: n_C(t+) - n_C(t-) is the jump plus one sample of drift plus the noise of two
  // samples (sigma_dn); the worst of ~1800 Gaussian deviations is about 3.5 sigma.
  EXPECT_LT(sc.worst_size_error, 4.5);
  // Energy drop: planted drop (a few Pa) within two samples of rho noise (0.01 Pa) and drift.
  EXPECT_LT(sc.worst_energy_error, 0.2);
}

TEST(Detect, NearThresholdJumpsAreFoundMostly) {
  synth::SawtoothSpec spec;
  spec.snr_min = 6;
  spec.snr_max = 8;
  const Score sc = sweep_seeds(spec, 200, 10, DetectParams{});
  std::printf("detector: sawtooth SNR 6-8 (threshold 5), %zu planted: hit rate %.4f, type errors %zu, false alarms "
              "%zu\n",
              sc.planted, rate(sc.hits, sc.planted), sc.type_errors, sc.false_alarms);
  EXPECT_GE(rate(sc.hits, sc.planted), 0.95);
  EXPECT_EQ(sc.type_errors, 0u);
  // Noise can split the flagged increments of a weak jump; they are still one event.
  EXPECT_EQ(sc.false_alarms, 0u);
}

TEST(Detect, OnlyTypeIAndOnlyTypeII) {
  for (double share : {0.0, 1.0}) {
    synth::SawtoothSpec spec;
    spec.down_share = share;
    spec.drift = share == 0.0 ? -2e-4 : 2e-4;  // Type-I: n_C falls between events; Type-II: rises
    const synth::Series s = synth::sawtooth(7, spec);
    const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, DetectParams{});
    EXPECT_EQ(r.events.size(), s.at.size());
    EXPECT_EQ(share == 0.0 ? r.n_type1 : r.n_type2, s.at.size());
    EXPECT_EQ(share == 0.0 ? r.n_type2 : r.n_type1, 0u);
  }
}

TEST(Detect, PureNoiseGivesNoEventsAtTheDefaultThreshold) {
  struct Case {
    const char* name;
    synth::NoiseSpec spec;
  };
  const Case cases[] = {{"white", {20000, 0.01, 0, 0}},
                        {"quantised (step 1/290, sigma 2/290)", {20000, 2.0 / 290, 1.0 / 290, 0}},
                        {"AR(1) 0.9", {20000, 0.01, 0, 0.9}}};
  // over increments.dt_q (12 samples) and over the detection's own default interval (4)
  for (const double dt_q : {IncrementParams{}.dt_q, DetectParams{}.dt_q})
  for (const Case& c : cases) {
    std::size_t events = 0, increments = 0;
    double strain = 0;
    IncrementParams inc;
    inc.dt_q = dt_q;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const synth::Series s = synth::pure_noise(seed, c.spec);
      const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, inc, DetectParams{});
      events += r.events.size();
      increments += s.n_C.size() - r.lag;
      strain += s.strain.back() - s.strain.front();
    }
    std::printf("detector: pure noise %s, dt_q %g, threshold 5: %zu events in %zu increments (%.1f strain): "
                "false-alarm rate %.2e per increment, %.3f per unit strain\n",
                c.name, dt_q, events, increments, strain, static_cast<double>(events) / static_cast<double>(increments),
                static_cast<double>(events) / strain);
    EXPECT_EQ(events, 0u) << c.name << ", dt_q " << dt_q;
  }
}

TEST(Detect, FalseAlarmRateFallsWithTheThreshold) {
  // The same white noise at lower thresholds: events appear at 3 and fewer at 4 (so the zero
  // at the default 5 is not a detector that never fires).
  std::size_t events[3] = {0, 0, 0}, increments = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const synth::Series s = synth::pure_noise(seed, {});
    for (int k = 0; k < 3; ++k) {
      DetectParams det;
      det.threshold = 3.0 + k;
      events[k] += detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, det).events.size();
    }
    increments += s.n_C.size() - 12;
  }
  for (int k = 0; k < 3; ++k)
    std::printf("detector: pure white noise, threshold %d: %zu events in %zu increments, %.2e per increment\n", 3 + k,
                events[k], increments, static_cast<double>(events[k]) / static_cast<double>(increments));
  EXPECT_GT(events[0], 10 * std::max<std::size_t>(events[1], 1) / 2);
  EXPECT_GT(events[1], events[2]);
  EXPECT_EQ(events[2], 0u);
}

TEST(Detect, NoiseScaleIsCalibrated) {
  // At threshold k the fraction of flagged increments of Gaussian noise is erfc(k / sqrt 2):
  // the MAD-based scale must reproduce it (checked where the count is large enough).
  for (double k : {2.0, 3.0}) {
    std::size_t flagged = 0, increments = 0;
    DetectParams det;
    det.threshold = k;
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      const synth::Series s = synth::pure_noise(seed, {});
      const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, det);
      flagged += r.n_flagged;
      increments += s.n_C.size() - r.lag;
    }
    // Whatever the noise makes of it, an event's size has its type's sign.
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      const synth::Series q = synth::pure_noise(seed, {20000, 2.0 / 290, 1.0 / 290, 0});
      for (const Event& e : detect_events(q.time, q.strain, q.n_C, q.rho_EE, IncrementParams{}, det).events)
        ASSERT_TRUE(e.type == 1 ? e.dn_C > 0 : e.dn_C < 0) << "event at " << e.index_minus << " dn " << e.dn_C;
    }
    const double measured = static_cast<double>(flagged) / static_cast<double>(increments);
    const double expected = std::erfc(k / std::sqrt(2.0));
    std::printf("detector: pure noise, threshold %.0f: flagged fraction %.5f, Gaussian %.5f\n", k, measured, expected);
    EXPECT_NEAR(measured / expected, 1.0, 0.15) << "threshold " << k;
  }
}

TEST(Detect, CloseJumpsMergeFarOnesDoNot) {
  synth::Series s = synth::pure_noise(3, {2000, 0.002, 0, 0});
  auto step_at = [&](std::size_t j, double size) {
    for (std::size_t i = j; i < s.n_C.size(); ++i) s.n_C[i] += size;
  };
  step_at(500, 0.1);
  step_at(503, 0.1);   // 3 samples later: one event of 0.2
  step_at(1000, 0.1);
  step_at(1040, 0.1);  // 40 samples later (> L + merge gap = 18): two events
  const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, DetectParams{});
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[0].index_minus, 499u);
  EXPECT_EQ(r.events[0].index_plus, 503u);
  EXPECT_NEAR(r.events[0].dn_C, 0.2, 0.01);
  EXPECT_EQ(r.events[1].index_plus, 1000u);
  EXPECT_EQ(r.events[2].index_plus, 1040u);
  EXPECT_NEAR(r.events[0].duration, 4 * synth::kDt, 1e-9);
  EXPECT_NEAR(r.events[0].duration_strain, 4 * synth::kStrainStep, 1e-12);

  // With a merge gap of zero strain only touching runs merge; with a wide one (0.03 strain =
  // 60 samples) the two far jumps become one event too.
  DetectParams wide;
  wide.merge_gap = 0.03;
  EXPECT_EQ(detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, wide).events.size(), 2u);
}

TEST(Detect, SlowRampIsOneEventSpanningIt) {
  synth::Series s = synth::pure_noise(4, {3000, 0.001, 0, 0});
  // n_C rises by 0.3 over 40 samples (longer than the 12-sample interval).
  for (std::size_t i = 1000; i < s.n_C.size(); ++i) s.n_C[i] += 0.3 * std::min(1.0, static_cast<double>(i - 999) / 40.0);
  const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, DetectParams{});
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].type, 1);
  EXPECT_NEAR(static_cast<double>(r.events[0].index_minus), 999.0, 2.0);
  EXPECT_NEAR(static_cast<double>(r.events[0].index_plus), 1039.0, 2.0);
  EXPECT_NEAR(r.events[0].dn_C, 0.3, 0.01);
}

TEST(Detect, QuietQuantisedSeriesFallsBackToTheStandardDeviation) {
  // n_C mostly constant (more than half of dn is 0): MAD = 0, the scale is the standard
  // deviation, and an isolated big jump is still found while single-contact flickers are not.
  synth::Series s = synth::pure_noise(5, {4000, 0.0, 0, 0});
  for (std::size_t i = 0; i < s.n_C.size(); i += 97) s.n_C[i] += 1.0 / 290;  // one-sample flickers
  for (std::size_t i = 2000; i < s.n_C.size(); ++i) s.n_C[i] += 0.5;
  const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, DetectParams{});
  EXPECT_EQ(r.sigma_source, "std");
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].index_plus, 2000u);

  std::fill(s.n_C.begin(), s.n_C.end(), 6.0);
  const DetectResult flat = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, DetectParams{});
  EXPECT_EQ(flat.sigma_source, "none");
  EXPECT_TRUE(flat.events.empty());
}

TEST(Detect, ParametersAreValidatedWithNameValueAndRange) {
  const synth::Series s = synth::pure_noise(1, {200, 0.01, 0, 0});
  DetectParams bad;
  bad.threshold = -1;
  try {
    detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, bad);
    FAIL() << "threshold -1 accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "detect.threshold must be > 0 (got -1)");
  }
  bad = DetectParams{};
  bad.merge_gap = -0.1;
  EXPECT_THROW(detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, bad), InputError);
  bad = DetectParams{};
  bad.min_jump = std::nan("");
  EXPECT_THROW(detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, bad), InputError);
}

TEST(Detect, BadSeriesAreRefused) {
  synth::Series s = synth::pure_noise(1, {200, 0.01, 0, 0});
  synth::Series nan = s;
  nan.n_C[17] = std::nan("");
  try {
    detect_events(nan.time, nan.strain, nan.n_C, nan.rho_EE, IncrementParams{}, DetectParams{});
    FAIL() << "NaN accepted";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("n_C is NaN at shear sample 17"), std::string::npos) << e.what();
  }
  synth::Series shortened = s;
  for (auto* v : {&shortened.time, &shortened.strain, &shortened.n_C, &shortened.rho_EE}) v->resize(40);
  EXPECT_THROW(detect_events(shortened.time, shortened.strain, shortened.n_C, shortened.rho_EE, IncrementParams{},
                             DetectParams{}),
               DataError);
  synth::Series backwards = s;
  backwards.strain[50] = backwards.strain[48];
  EXPECT_THROW(detect_events(backwards.time, backwards.strain, backwards.n_C, backwards.rho_EE, IncrementParams{},
                             DetectParams{}),
               DataError);
  std::vector<double> empty;
  EXPECT_THROW(detect_events(empty, empty, empty, empty, IncrementParams{}, DetectParams{}), DataError);
}

// Energy releases typed by the n_C change across them (detect_releases).
TEST(Releases, SteepDropsAreFoundAndTypedByTheNcChange) {
  // 40 samples per unit of 0.006 strain at lag 10: a sawtooth of rho_EE with drops at known
  // samples, n_C up by 0.5 at the first drop, down by 0.5 at the second, flat at the third.
  const std::size_t n = 3000;
  std::vector<double> t(n), g(n), nc(n, 6.0), rho(n);
  const double step = 0.0006;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = static_cast<double>(i);
    g[i] = step * static_cast<double>(i);
    rho[i] = 100.0 + 0.02 * static_cast<double>(i % 1000);   // slow rise, drop of 20 every 1000
    nc[i] += 1e-3 * std::sin(0.7 * static_cast<double>(i));  // noise scale of dn_C
  }
  for (std::size_t i = 1000; i < n; ++i) nc[i] += 0.5;
  for (std::size_t i = 2000; i < n; ++i) nc[i] -= 0.5 + 0.5;  // n_C drops at 2000 ...
  for (std::size_t i = 2000; i < n; ++i) nc[i] += 0.5;        // ... back to 6 in net: -0.5
  IncrementParams inc;
  DetectParams dp;
  const DetectResult det = detect_events(t, g, nc, rho, inc, dp);
  ASSERT_EQ(det.lag, 10u);
  const ReleaseResult r = detect_releases(g, nc, rho, inc, dp, det, 2.0);
  ASSERT_EQ(r.releases.size(), 2u);  // drops at 1000 and 2000 (the series ends before 3000)
  EXPECT_EQ(r.releases[0].index_minus, 999u);
  EXPECT_EQ(r.releases[0].index_plus, 1000u);
  EXPECT_NEAR(r.releases[0].drho_EE, -19.98, 1e-9);
  EXPECT_EQ(r.releases[0].type, 1);
  EXPECT_EQ(r.releases[1].type, 2);
  EXPECT_TRUE(r.releases[0].overlaps_event);  // both n_C steps are also n_C-jump events
  EXPECT_EQ(r.n_without_event, 0u);
  // the same drops with n_C flat: untyped
  std::vector<double> flat(n);
  for (std::size_t i = 0; i < n; ++i) flat[i] = 6.0 + 1e-3 * std::sin(0.7 * static_cast<double>(i));
  const DetectResult det0 = detect_events(t, g, flat, rho, inc, dp);
  const ReleaseResult r0 = detect_releases(g, flat, rho, inc, dp, det0, 2.0);
  ASSERT_EQ(r0.releases.size(), 2u);
  EXPECT_EQ(r0.n_untyped, 2u);
  EXPECT_EQ(r0.n_without_event, 2u);
  EXPECT_THROW(detect_releases(g, flat, rho, inc, dp, det0, -1.0), InputError);
}

// The sawtooth of a Type-I quaking state as the paper's box shows it at U = 0.1 cm/s
// (phi 0.622, Sl 0.01): n_C falls steadily between quakes, then jumps back up within one
// sample (strain step 5e-4) by 0.1 to 0.35; quakes 0.006 to 0.02 strain apart (12 to 40
// samples); sample noise 0.005; rho_EE the mirror image. Every jump is a quake by
// construction. Read over increments.dt_q = 0.006 (12 samples) the falls of different rates
// fill the increments and widen the noise scale, and 5 noise scales lie above most jumps (in
// the real run 9 of 33 seen); over detect.dt_q = 0.002 (4 samples) every jump stands out.
TEST(Detect, SawtoothOfSteadyFallsAndJumpsIsFoundOverTheDetectionInterval) {
  const std::size_t n = 10000;
  const double step = 5e-4;
  std::vector<double> time(n), strain(n), n_C(n), rho(n);
  std::uint64_t state = 12345;
  auto uniform = [&] {  // in [0, 1): a fixed generator, no library dependence
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) / static_cast<double>(1ull << 53);
  };
  std::size_t jumps = 0, next = 12 + static_cast<std::size_t>(uniform() * 29);
  double jump = 0.1 + 0.25 * uniform(), level = 5.3, rate = jump / static_cast<double>(next);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == next) {  // a quake: back up by this cycle's fall
      level += jump;
      ++jumps;
      const std::size_t len = 12 + static_cast<std::size_t>(uniform() * 29);
      next = i + len;
      jump = 0.1 + 0.25 * uniform();
      rate = jump / static_cast<double>(len);
    }
    level -= rate;
    strain[i] = step * static_cast<double>(i + 1);
    time[i] = strain[i] * 100;
    n_C[i] = level + 0.005 * (2 * uniform() - 1);
    rho[i] = 5.0 + 16.0 * (5.3 - level);
  }
  IncrementParams inc;  // dt_q = 0.006: 12 samples
  IncrementParams at_detection = inc;
  at_detection.dt_q = DetectParams{}.dt_q;
  const DetectResult wide = detect_events(time, strain, n_C, rho, inc, DetectParams{});
  const DetectResult sharp = detect_events(time, strain, n_C, rho, at_detection, DetectParams{});
  std::printf("detector on a steady-fall sawtooth: %zu jumps, %zu found over dt_q 0.006, %zu over 0.002\n", jumps,
              wide.events.size(), sharp.events.size());
  EXPECT_EQ(sharp.n_type1, sharp.events.size());
  // events come only from jumps (the falls are all below threshold): every jump found once
  EXPECT_EQ(sharp.events.size(), jumps);
  EXPECT_LT(wide.events.size(), jumps / 2) << "the wide interval was expected to miss most jumps (why this option exists)";
}
