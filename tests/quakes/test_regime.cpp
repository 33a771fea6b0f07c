// tests/quakes/test_regime.cpp -- each regime label from inputs on either side of its rule.
#include <gtest/gtest.h>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/regime.h"

using namespace quakes;

namespace {
RegimeInput packed() {
  RegimeInput in;
  in.cdf_ci_low = 0.30;
  in.cdf_ci_high = 0.40;
  in.mean_mu = 0.9;
  in.strain_span = 1.0;  // rates below are quakes per unit strain = counts
  return in;
}
}  // namespace

TEST(Regime, EachLabel) {
  const RegimeParams p;
  RegimeInput in = packed();
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFullFriction);
  in.mean_mu = 0.3;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFreeSlipping);

  in = packed();
  in.frac_below = 0.03;
  in.n_type1 = 10;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kTypeI);
  in.n_type2 = 10;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kMixed);
  in.n_type1 = 1;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kTypeII);

  in.cdf_ci_low = 0.47;
  in.cdf_ci_high = 0.52;
  const RegimeResult u = classify_regime(in, p);
  EXPECT_EQ(u.regime, Regime::kFullyUnjammed);
  EXPECT_TRUE(u.cdf_contains_half);
  EXPECT_NE(u.reason.find("contains 0.5"), std::string::npos);
}

TEST(Regime, ThresholdsDecide) {
  RegimeParams p;
  RegimeInput in = packed();
  in.n_type1 = 5;
  in.frac_below = 0.004;  // just under 0.5 %
  EXPECT_FALSE(classify_regime(in, p).quaking);
  in.frac_below = 0.005;
  EXPECT_TRUE(classify_regime(in, p).quaking);
  in.n_type1 = 1;  // below min_events
  EXPECT_FALSE(classify_regime(in, p).quaking);
  p.min_events = 1;
  EXPECT_TRUE(classify_regime(in, p).quaking);
  // 8 of 10 Type-I is exactly type_fraction: Type-I; 7 of 10 is mixed.
  in.n_type1 = 8;
  in.n_type2 = 2;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kTypeI);
  in.n_type1 = 7;
  in.n_type2 = 3;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kMixed);
  EXPECT_NE(classify_regime(in, p).reason.find("type-I share 0.7"), std::string::npos);
  in = packed();
  in.mean_mu = 0.5;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFullFriction);  // >= mu_split
}

TEST(Regime, NamesAndValidation) {
  EXPECT_STREQ(regime_name(Regime::kTypeI), "type_I_quaking");
  EXPECT_STREQ(regime_name(Regime::kFullyUnjammed), "fully_unjammed");
  RegimeParams bad;
  bad.type_fraction = 0.5;
  EXPECT_THROW(classify_regime(packed(), bad), InputError);
  bad = RegimeParams{};
  bad.quake_fraction = 0;
  EXPECT_THROW(classify_regime(packed(), bad), InputError);
}

TEST(Regime, QuakesMustRecurAtMinRate) {
  RegimeParams p;
  RegimeInput in = packed();
  in.frac_below = 0.03;
  in.n_type1 = 5;
  in.strain_span = 5.0;  // 1 per unit strain: exactly min_rate
  EXPECT_TRUE(classify_regime(in, p).quaking);
  in.strain_span = 5.5;  // 0.91 per unit strain
  const RegimeResult r = classify_regime(in, p);
  EXPECT_FALSE(r.quaking);
  EXPECT_EQ(r.regime, Regime::kFullFriction);
  EXPECT_NE(r.reason.find("min_rate 1"), std::string::npos) << r.reason;
  p.min_rate = 0.5;
  EXPECT_TRUE(classify_regime(in, p).quaking);
  p.min_rate = -1;
  EXPECT_THROW(classify_regime(in, p), InputError);
}

TEST(Regime, TypedReleasesWithoutAnNcJumpCountAsQuakes) {
  const RegimeParams p;
  RegimeInput in = packed();
  in.frac_below = 0.1;  // energy drops are frequent ...
  in.n_type1 = 0;       // ... but no n_C jump passed the threshold
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFullFriction);
  in.n_release1 = 6;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kTypeI);
  in.n_release2 = 6;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kMixed);
  in.n_release1 = 0;
  const RegimeResult r = classify_regime(in, p);
  EXPECT_EQ(r.regime, Regime::kTypeII);
  EXPECT_NE(r.reason.find("0 + 6 typed releases"), std::string::npos) << r.reason;
  // an n_C-jump event and a release of the other type share the count
  in.n_type1 = 2;
  in.n_release2 = 2;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kMixed);
  RegimeParams bad;
  bad.release_type_sigma = -1;
  EXPECT_THROW(classify_regime(in, bad), InputError);
}

// A label that rests on too little data says so: an interval of the CDF at 0 that holds 0.5
// and a packed state's 0.4 (the tiny-grid case [0.36, 0.59]), or an unbiased CDF in a
// packing above the frictionless isostatic n_C = 6 (CH mu0 = 0.001 at strain 0.5: n_C 7.2).
TEST(Regime, UndeterminedWhenTheDataCannotTell) {
  const RegimeParams p;
  RegimeInput in = packed();
  in.mean_nC = 5.0;
  in.cdf_ci_low = 0.36;
  in.cdf_ci_high = 0.59;
  RegimeResult r = classify_regime(in, p);
  EXPECT_EQ(r.regime, Regime::kUndetermined);
  EXPECT_NE(r.reason.find("packed_cdf 0.4"), std::string::npos) << r.reason;
  in.cdf_ci_low = 0.41;  // above packed_cdf: the interval tells
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFullyUnjammed);
  in.cdf_ci_low = 0.40;  // packed_cdf itself is inside: cannot tell
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kUndetermined);
  in.cdf_ci_low = 0.45;
  in.mean_nC = 7.2;
  r = classify_regime(in, p);
  EXPECT_EQ(r.regime, Regime::kUndetermined);
  EXPECT_NE(r.reason.find("mean n_C 7.2 > unjammed_max_nC 6"), std::string::npos) << r.reason;
  in.mean_nC = 6.0;  // at the isostatic value: allowed
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFullyUnjammed);
  EXPECT_STREQ(regime_name(Regime::kUndetermined), "undetermined");
  // a CDF interval that excludes 0.5 is unaffected by either rule
  in = packed();
  in.mean_nC = 7.2;
  EXPECT_EQ(classify_regime(in, p).regime, Regime::kFullFriction);
  RegimeParams bad;
  bad.packed_cdf = 0.5;
  EXPECT_THROW(classify_regime(packed(), bad), InputError);
}
