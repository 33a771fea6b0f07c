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
