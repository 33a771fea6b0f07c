// tests/quakes/test_steady_params.cpp -- the quasi-static fraction (quakes/analysis/steady.h:
// +inf counts as above, the flag flips at inertia_fraction, NaN refused, no samples: not
// quasi-static), steady.* parameter checks naming the option, and the detect.pair_*
// parameters of the t-/t+ bracket. The CLI: summary --json and regime carry the findings,
// bad steady.* options (steady.batch among them) are refused, the old steady.confidence is no
// longer an option.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "quakes/analysis/detect.h"
#include "quakes/analysis/errors.h"
#include "quakes/analysis/steady.h"
#include "steady_series.h"
#include "synthetic.h"
#include "test_util.h"

using namespace quakes;
using namespace steadytest;
using namespace testutil;

namespace {

template <class F>
void expect_input_error(F f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no InputError (expected one naming " << part << ")";
  } catch (const InputError& e) {
    EXPECT_TRUE(contains(e.what(), part)) << e.what();
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// (6) quasi_static

TEST(Steady, QuasiStaticFractionCountsInfiniteAsAboveAndFlipsAtTheLimit) {
  // 200 samples: 196 well below the limit, one exactly at it (not above), two above, one +inf.
  std::vector<double> I(196, 1e-4);
  I.push_back(1e-2);
  I.push_back(0.02);
  I.push_back(0.5);
  I.push_back(kInf);
  SteadyParams p;  // limit 1e-2, fraction 0.01
  const QuasiStatic q = quasi_static(I, p);
  EXPECT_EQ(q.n, 200u);
  EXPECT_EQ(q.n_above, 3u);
  EXPECT_EQ(q.n_infinite, 1u);
  EXPECT_DOUBLE_EQ(q.frac_above, 0.015);
  EXPECT_DOUBLE_EQ(q.max_finite, 0.5);
  EXPECT_DOUBLE_EQ(q.median, 1e-4);
  EXPECT_FALSE(q.quasi_static);  // 1.5 % > 1 %
  EXPECT_TRUE(contains(q.reason, "OUTSIDE")) << q.reason;
  EXPECT_TRUE(contains(q.reason, "(1 with P <= 0)")) << q.reason;

  // The flag flips at inertia_fraction: at most the fraction is quasi-static.
  p.inertia_fraction = 0.015;
  EXPECT_TRUE(quasi_static(I, p).quasi_static);
  p.inertia_fraction = 0.0149;
  EXPECT_FALSE(quasi_static(I, p).quasi_static);

  // Without the +inf sample: 2 of 199 above.
  std::vector<double> finite(I.begin(), I.end() - 1);
  p.inertia_fraction = 0.01;
  const QuasiStatic f = quasi_static(finite, p);
  EXPECT_EQ(f.n_above, 2u);
  EXPECT_EQ(f.n_infinite, 0u);
  EXPECT_DOUBLE_EQ(f.frac_above, 2.0 / 199.0);
  EXPECT_FALSE(f.quasi_static);  // 1.005 % > 1 %
  // Two samples above in 201: 0.995 %, quasi-static.
  finite.push_back(1e-4);
  finite.push_back(1e-4);
  EXPECT_TRUE(quasi_static(finite, p).quasi_static);

  // A raised limit: only the +inf sample is above.
  p.inertia_limit = 1.0;
  const QuasiStatic h = quasi_static(I, p);
  EXPECT_EQ(h.n_above, 1u);
  EXPECT_TRUE(h.quasi_static);
  EXPECT_TRUE(contains(h.reason, "quasi-static (at most")) << h.reason;

  // A median among +inf samples: they sort above every finite one.
  const std::vector<double> mostly_inf = {kInf, kInf, kInf, 1e-3, 2e-3};
  const QuasiStatic m = quasi_static(mostly_inf, SteadyParams{});
  EXPECT_EQ(m.n_above, 3u);
  EXPECT_TRUE(std::isinf(m.median));
  EXPECT_DOUBLE_EQ(m.max_finite, 2e-3);
}

TEST(Steady, QuasiStaticRefusesNaNAndIsFalseWithoutSamples) {
  std::vector<double> I(50, 1e-4);
  I[17] = std::nan("");
  EXPECT_THROW(quasi_static(I, SteadyParams{}), DataError);
  // No samples: nothing shows the run quasi-static.
  const QuasiStatic e = quasi_static(std::vector<double>{}, SteadyParams{});
  EXPECT_FALSE(e.quasi_static);
  EXPECT_EQ(e.n, 0u);
  EXPECT_EQ(e.n_above, 0u);
  EXPECT_EQ(e.frac_above, 0.0);
  EXPECT_EQ(e.reason, "no samples");
  // ... and one sample below the limit is.
  EXPECT_TRUE(quasi_static(std::vector<double>{1e-4}, SteadyParams{}).quasi_static);
}

// ---------------------------------------------------------------------------------------
// (7) parameters

TEST(Steady, ParametersAreValidatedNamingTheOption) {
  auto bad = [](auto set, const std::string& name) {
    SteadyParams p;
    set(p);
    expect_input_error([&] { p.validate(); }, name);
    // ... and both analyses check them.
    const Steady s = flat(1, 0, 1200);
    expect_input_error([&] { steady_of(s, p); }, name);
    expect_input_error([&] { quasi_static(std::vector<double>(10, 1e-4), p); }, name);
  };
  bad([](SteadyParams& p) { p.block = 0; }, "steady.block must be > 0 (got 0)");
  bad([](SteadyParams& p) { p.block = -0.5; }, "steady.block");
  bad([](SteadyParams& p) { p.block = std::nan(""); }, "steady.block");
  bad([](SteadyParams& p) { p.batches = 1; }, "steady.batches must be >= 2 (got 1)");
  bad([](SteadyParams& p) { p.batches = 0; }, "steady.batches");
  bad([](SteadyParams& p) { p.batch = 0; }, "steady.batch must be > 0 (got 0)");
  bad([](SteadyParams& p) { p.batch = -0.05; }, "steady.batch must be > 0 (got -0.05)");
  bad([](SteadyParams& p) { p.batch = std::nan(""); }, "steady.batch must be > 0");
  bad([](SteadyParams& p) { p.batch = kInf; }, "steady.batch must be > 0");
  bad([](SteadyParams& p) { p.window = -1; }, "steady.window");
  bad([](SteadyParams& p) { p.inertia_limit = 0; }, "steady.inertia_limit");
  bad([](SteadyParams& p) { p.inertia_fraction = 1; }, "steady.inertia_fraction must be in [0, 1) (got 1)");
  bad([](SteadyParams& p) { p.inertia_fraction = -0.1; }, "steady.inertia_fraction");
  bad([](SteadyParams& p) { p.inertia_fraction = std::nan(""); }, "steady.inertia_fraction");
  // the edges of the ranges are accepted
  SteadyParams ok;
  ok.batches = 2;
  ok.inertia_fraction = 0;
  ok.batch = 1e-6;
  EXPECT_NO_THROW(ok.validate());
}

TEST(Steady, EntriesListEveryOption) {
  SteadyParams p;
  p.block = 0.25;
  p.batches = 8;
  const auto e = p.entries();
  ASSERT_EQ(e.size(), 6u);
  const char* keys[] = {"block", "batches", "batch", "window", "inertia_limit", "inertia_fraction"};
  const char* values[] = {"0.25", "8", "0.05", "1", "0.01", "0.01"};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_EQ(e[k].section, "steady");
    EXPECT_EQ(e[k].key, keys[k]);
    EXPECT_EQ(e[k].value, values[k]) << keys[k];
  }
  p.batch = 0.125;
  EXPECT_EQ(p.entries()[2].value, "0.125");
}

// ---------------------------------------------------------------------------------------
// detect.pair_tolerance, detect.pair_min_share, detect.pair_window_cap

TEST(DetectPair, ParametersAreValidatedNamingTheOptionAndListed) {
  auto bad = [](auto set, const std::string& name) {
    DetectParams p;
    set(p);
    expect_input_error([&] { p.validate(); }, name);
    const synth::Series s = synth::pure_noise(1, {200, 0.01, 0, 0});
    expect_input_error([&] { detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, p); }, name);
  };
  bad([](DetectParams& p) { p.pair_tolerance = -1; }, "detect.pair_tolerance must be >= 0 (got -1)");
  bad([](DetectParams& p) { p.pair_tolerance = std::nan(""); }, "detect.pair_tolerance");
  bad([](DetectParams& p) { p.pair_tolerance = kInf; }, "detect.pair_tolerance");
  bad([](DetectParams& p) { p.pair_min_share = 0; }, "detect.pair_min_share must be in (0, 1] (got 0)");
  bad([](DetectParams& p) { p.pair_min_share = 1.5; }, "detect.pair_min_share");
  bad([](DetectParams& p) { p.pair_min_share = std::nan(""); }, "detect.pair_min_share");
  bad([](DetectParams& p) { p.pair_window_cap = 0; }, "detect.pair_window_cap must be >= 1 (got 0)");
  bad([](DetectParams& p) { p.pair_window_cap = -5; }, "detect.pair_window_cap");
  DetectParams edge;
  edge.pair_tolerance = 0;
  edge.pair_min_share = 1;
  edge.pair_window_cap = 1;
  EXPECT_NO_THROW(edge.validate());

  DetectParams p;
  p.pair_tolerance = 2.5;
  p.pair_window_cap = 123;
  std::vector<std::pair<std::string, std::string>> want = {
      {"pair_tolerance", "2.5"}, {"pair_min_share", "0.5"}, {"pair_window_cap", "123"}};
  const auto e = p.entries();
  for (const auto& [key, value] : want) {
    bool found = false;
    for (const ParamEntry& x : e)
      if (x.section == "detect" && x.key == key) {
        found = true;
        EXPECT_EQ(x.value, value) << key;
      }
    EXPECT_TRUE(found) << key;
  }
}

TEST(DetectPair, BracketOfAStepWithASlowRampBesideIt) {
  // n_C steps up by 0.2 between samples 999 and 1000, then ramps up by another 0.1 over 40
  // samples (slower than dt_q: flagged too, so the event's window spans step and ramp).
  synth::Series s = synth::pure_noise(4, {3000, 0.002, 0, 0});
  for (std::size_t i = 1000; i < s.n_C.size(); ++i)
    s.n_C[i] += 0.2 + 0.1 * std::min(1.0, static_cast<double>(i - 999) / 40.0);
  auto event = [&](const DetectParams& p) {
    const DetectResult r = detect_events(s.time, s.strain, s.n_C, s.rho_EE, IncrementParams{}, p);
    EXPECT_EQ(r.events.size(), 1u);
    return r.events.empty() ? Event{} : r.events[0];
  };
  auto width = [](const Event& e) { return e.index_plus - e.index_minus; };
  const Event def = event(DetectParams{});
  DetectParams share1;
  share1.pair_min_share = 1;
  const Event largest = event(share1);
  DetectParams cap1;
  cap1.pair_window_cap = 1;
  const Event capped = event(cap1);
  DetectParams tol0;
  tol0.pair_tolerance = 0;
  const Event tight = event(tol0);
  DetectParams loose;  // target = half of the largest rise: the step alone
  loose.pair_tolerance = 1e3;
  const Event step = event(loose);
  std::printf("detect pairs: default [%zu, %zu] dn %.4f; share 1 [%zu, %zu] dn %.4f; cap 1 [%zu, %zu] dn %.4f; "
              "tolerance 1e3 [%zu, %zu] dn %.4f\n",
              def.index_minus, def.index_plus, def.dn_C, largest.index_minus, largest.index_plus, largest.dn_C,
              capped.index_minus, capped.index_plus, capped.dn_C, step.index_minus, step.index_plus, step.dn_C);

  // Every bracket holds the step.
  for (const Event* e : {&def, &largest, &capped, &tight, &step}) {
    EXPECT_LT(e->index_minus, 1000u);
    EXPECT_GE(e->index_plus, 1000u);
    EXPECT_EQ(e->type, 1);
  }
  // pair_min_share = 1 (and pair_tolerance = 0): the largest rise itself, as wide as the
  // default or wider, and the same pair that a window cap of 1 keeps without searching.
  EXPECT_GE(width(largest), width(def));
  EXPECT_GE(largest.dn_C, def.dn_C);
  EXPECT_EQ(largest.index_minus, capped.index_minus);
  EXPECT_EQ(largest.index_plus, capped.index_plus);
  EXPECT_EQ(tight.index_minus, largest.index_minus);
  EXPECT_EQ(tight.index_plus, largest.index_plus);
  // The largest rise reaches out to noise extremes around step and ramp: strictly wider than
  // the default bracket, which holds most of the ramp (within 3 noise scales of the rise).
  EXPECT_GT(width(largest), width(def));
  EXPECT_GT(def.dn_C, 0.28);
  EXPECT_GE(def.dn_C, largest.dn_C - 3 * std::sqrt(2.0) * 0.002 * 1.2);
  // A tolerance so wide that only the share binds: the shortest pair rising half of it is
  // the step alone.
  EXPECT_EQ(step.index_minus, 999u);
  EXPECT_EQ(step.index_plus, 1000u);
  EXPECT_NEAR(step.dn_C, 0.2 + 0.1 / 40, 0.01);
}

// ---------------------------------------------------------------------------------------
// CLI: summary --json and regime carry the findings; bad steady options are refused.

TEST(SteadyCli, SummaryJsonAndRegimeCarryTheSteadyStateAndQuasiStaticFindings) {
  TempDir dir;
  // Stationary white noise over strain 0.001 .. 10 (20000 samples).
  const synth::Series s = synth::pure_noise(6, {});
  synth::write_record(dir.file("r.h5"), s);
  const auto r = run(kQuakes + " summary --json " + dir.file("r.h5"), dir);
  ASSERT_EQ(r.rc, 0) << r.err;
  const Json j = parse_json(r.out);
  ASSERT_TRUE(j.has("steady")) << r.out;
  ASSERT_TRUE(j.has("quasi_static")) << r.out;
  const Json& st = j["steady"];
  const SteadyResult want = steady_state(s.strain, s.n_C, s.rho_EE, s.shear_stress, SteadyParams{});
  EXPECT_EQ(st["steady"].kind, Json::kBool);
  EXPECT_EQ(st["steady"].b, want.steady);
  EXPECT_EQ(st["reason"].str, want.reason);
  EXPECT_NEAR(st["mean_nC"].num, want.final_nC.mean, 1e-12);
  EXPECT_NEAR(st["se_nC"].num, want.final_nC.se, 1e-12);
  EXPECT_NEAR(st["mean_rhoEE"].num, want.final_rhoEE.mean, 1e-9);
  EXPECT_EQ(st["windows"].items.size(), want.blocks_nC.size());
  const Json& qs = j["quasi_static"];
  EXPECT_EQ(qs["quasi_static"].kind, Json::kBool);
  EXPECT_TRUE(qs["quasi_static"].b);  // the synthetic record's I is 1e-4 throughout
  EXPECT_EQ(qs["n_samples"].num, static_cast<double>(s.n_C.size()));
  EXPECT_EQ(qs["n_above"].num, 0);

  // A narrow inertia limit puts every sample above it.
  const auto tight = run(kQuakes + " summary --json --steady.inertia_limit=1e-5 " + dir.file("r.h5"), dir);
  ASSERT_EQ(tight.rc, 0) << tight.err;
  const Json t = parse_json(tight.out);
  EXPECT_FALSE(t["quasi_static"]["quasi_static"].b);
  EXPECT_EQ(t["quasi_static"]["frac_above"].num, 1.0);

  // steady.batch reaches the analysis and the stored parameters.
  EXPECT_EQ(j["parameters"]["steady"]["batch"].num, 0.05);
  const auto wide = run(kQuakes + " summary --json --steady.batch=0.2 " + dir.file("r.h5"), dir);
  ASSERT_EQ(wide.rc, 0) << wide.err;
  const Json w = parse_json(wide.out);
  SteadyParams p;
  p.batch = 0.2;
  const SteadyResult want_wide = steady_state(s.strain, s.n_C, s.rho_EE, s.shear_stress, p);
  EXPECT_EQ(w["parameters"]["steady"]["batch"].num, 0.2);
  EXPECT_EQ(w["steady"]["reason"].str, want_wide.reason);
  EXPECT_NE(want_wide.reason, want.reason);
  EXPECT_TRUE(contains(w["steady"]["reason"].str, "batches of 0.2 strain")) << w["steady"]["reason"].str;

  const auto g = run(kQuakes + " regime " + dir.file("r.h5"), dir);
  ASSERT_EQ(g.rc, 0) << g.err;
  const Json rg = parse_json(g.out);
  ASSERT_TRUE(rg.has("quasi_static")) << g.out;
  EXPECT_EQ(rg["quasi_static"].kind, Json::kBool);
  EXPECT_TRUE(rg["quasi_static"].b);
}

TEST(SteadyCli, BadSteadyOptionsAreRefusedNamingThem) {
  TempDir dir;
  const std::string rec = dir.file("r.h5");
  synth::write_record(rec, synth::pure_noise(6, {2000, 0.01, 0, 0}));
  // {command and option, what the one-line error must say}
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"summary --steady.block=0", "steady.block"},
      {"regime --steady.batches=1", "steady.batches"},
      {"summary --steady.inertia_fraction=1", "steady.inertia_fraction"},
      {"summary --steady.batch=0", "steady.batch must be > 0 (got 0)"},
      {"regime --steady.batch=-0.05", "steady.batch must be > 0"},
      {"catalog -o " + dir.file("c.h5") + " --steady.batch=0", "steady.batch"},
      // the options of the earlier t-test rule are gone
      {"summary --steady.confidence=0.9", "unrecognised option '--steady.confidence=0.9'"},
      {"summary --steady.z=2", "unrecognised option '--steady.z=2'"},
      {"detect --detect.pair_min_share=0", "detect.pair_min_share"},
      {"detect --detect.pair_window_cap=0", "detect.pair_window_cap"},
  };
  for (const auto& [args, says] : cases) expect_one_line_error(run(kQuakes + " " + args + " " + rec, dir), 2, says);
}
