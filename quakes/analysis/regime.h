// quakes/analysis/regime.h -- one regime label per run (SPEC section 5), decided by rules
// whose thresholds are parameters and whose inputs are returned with the label.
//
// In this order:
//  1. fully unjammed: the interval of the CDF of drho_EE/mean(rho_EE) at 0 (from F(0-) to
//     F(0), increments.h) contains 0.5: no bias between release and accumulation of elastic
//     energy (Tsai et al., Fig. 7c: every packed state has F(0) < 0.5). Unless the data
//     cannot tell: the label is undetermined when that interval also contains packed_cdf (a
//     value of the packed states, 0.4 by default: too few increments to tell 0.5 from it), or
//     when the mean n_C is above unjammed_max_nC (6 by default, the isostatic contact number
//     of frictionless spheres: a packing with more contacts than that is rigid whatever its
//     friction, so an unbiased CDF there says the run is too short or too quiet, not that the
//     packing has unjammed).
//  2. quaking: frac_below = P(drho_EE/mean < -0.1) >= quake_fraction and at least
//     min_events quakes and at least min_rate quakes per unit strain (quaking recurs: a
//     couple of events in a long run is not a quaking state). Tsai et al. (section IV) read a few per cent for quaking
//     states and well under 0.1 % for the others; the default 0.5 % sits between the two on
//     a log scale. The quakes are the n_C-jump events (detect.h) and the energy releases
//     that overlap none of them and whose n_C change is typed (detect_releases, with
//     release_type_sigma noise scales): a steep energy drop with a small n_C change of a
//     clear sign is a quake too. Then, with f1 = (type-I quakes) / (typed quakes):
//     f1 >= type_fraction: Type-I quaking; f1 <= 1 - type_fraction: Type-II quaking;
//     otherwise mixed (both types alternate).
//  3. not quaking: full friction when the time-averaged mean friction coefficient over
//     contacts is >= mu_split, free slipping when it is below. With mu(0) = 1 (SPEC
//     defaults) the mean mu is the factor by which sliding reduces friction, which is what
//     the slipperiness Sl measures (Tsai et al., section II); mu_split = 0.5 puts the
//     border at half the full friction.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "quakes/analysis/series.h"

namespace quakes {

enum class Regime { kFullFriction, kTypeI, kMixed, kTypeII, kFullyUnjammed, kFreeSlipping, kUndetermined };

// "full_friction", "type_I_quaking", "mixed", "type_II_quaking", "fully_unjammed",
// "free_slipping", "undetermined".
const char* regime_name(Regime r);

struct RegimeParams {
  double quake_fraction = 0.005;  // frac_below at or above which a run is quaking
  int min_events = 2;             // and at least this many quakes
  double min_rate = 1.0;          // and at least this many quakes per unit strain
  double type_fraction = 0.8;     // share of one type for a pure Type-I / Type-II label
  double mu_split = 0.5;          // mean mu between full friction and free slipping
  double release_type_sigma = 2.0; // n_C change (noise scales) that types an energy release
  double packed_cdf = 0.4;        // a CDF(0) of packed states: an interval holding it and 0.5 cannot tell
  double unjammed_max_nC = 6.0;   // above this mean n_C a run is not called fully unjammed

  void validate() const;  // throws InputError
  static constexpr const char* kSection = "regime";
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f("quake_fraction", s.quake_fraction, "1",
      "fraction of increments below drop_level at or above which a run is quaking");
    f("min_events", s.min_events, "1", "fewest quakes for a quaking run");
    f("min_rate", s.min_rate, "1", "fewest quakes per unit strain for a quaking run");
    f("type_fraction", s.type_fraction, "1", "share of one type for a pure Type-I/II label");
    f("mu_split", s.mu_split, "1", "mean friction coefficient between full friction and free slipping");
    f("release_type_sigma", s.release_type_sigma, "1",
      "net n_C change, in noise scales of dn_C, that types an energy release without an n_C-jump event");
    f("packed_cdf", s.packed_cdf, "1",
      "CDF(0) of a packed state: a CDF interval that holds it and 0.5 gives undetermined, not fully_unjammed");
    f("unjammed_max_nC", s.unjammed_max_nC, "1",
      "largest mean n_C of a fully unjammed run (frictionless isostatic value 6); above it: undetermined");
  }
  std::vector<ParamEntry> entries() const { return param_entries(*this); }

};

struct RegimeInput {
  double frac_below = 0;                   // P(drho/mean < drop_level)
  double cdf_ci_low = 0, cdf_ci_high = 0;  // interval of the CDF at 0
  std::size_t n_type1 = 0, n_type2 = 0;    // n_C-jump events
  std::size_t n_release1 = 0, n_release2 = 0;  // typed releases that overlap no n_C-jump event
  double mean_mu = 0;                      // time average of the mean friction coefficient
  double strain_span = 0;                  // strain covered by the series (for the quake rate)
  double mean_nC = 0;                      // mean contact number of the series (NaN: not used)
};

struct RegimeResult {
  Regime regime = Regime::kFullFriction;
  bool cdf_contains_half = false;
  bool quaking = false;
  double type1_fraction = 0;  // NaN without events
  std::string reason;         // the rule that decided, with its numbers
};

RegimeResult classify_regime(const RegimeInput& in, const RegimeParams& p);

}  // namespace quakes
