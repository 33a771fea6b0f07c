#include "quakes/analysis/regime.h"

#include <cmath>

#include "quakes/analysis/errors.h"

namespace quakes {

const char* regime_name(Regime r) {
  switch (r) {
    case Regime::kFullFriction: return "full_friction";
    case Regime::kTypeI: return "type_I_quaking";
    case Regime::kMixed: return "mixed";
    case Regime::kTypeII: return "type_II_quaking";
    case Regime::kFullyUnjammed: return "fully_unjammed";
    case Regime::kFreeSlipping: return "free_slipping";
    case Regime::kUndetermined: return "undetermined";
  }
  return "?";
}

void RegimeParams::validate() const {
  if (!(quake_fraction > 0 && quake_fraction < 1))
    throw InputError("regime.quake_fraction must be in (0, 1) (got " + exact_text(quake_fraction) + ")");
  if (min_events < 1) throw InputError("regime.min_events must be >= 1 (got " + std::to_string(min_events) + ")");
  if (!(std::isfinite(min_rate) && min_rate >= 0))
    throw InputError("regime.min_rate must be >= 0 (got " + exact_text(min_rate) + ")");
  if (!(type_fraction > 0.5 && type_fraction <= 1))
    throw InputError("regime.type_fraction must be in (0.5, 1] (got " + exact_text(type_fraction) + ")");
  if (!(std::isfinite(mu_split) && mu_split > 0))
    throw InputError("regime.mu_split must be > 0 (got " + exact_text(mu_split) + ")");
  if (!(std::isfinite(release_type_sigma) && release_type_sigma >= 0))
    throw InputError("regime.release_type_sigma must be >= 0 (got " + exact_text(release_type_sigma) + ")");
  if (!(packed_cdf > 0 && packed_cdf < 0.5))
    throw InputError("regime.packed_cdf must be in (0, 0.5) (got " + exact_text(packed_cdf) + ")");
  if (!(unjammed_max_nC > 0))
    throw InputError("regime.unjammed_max_nC must be > 0 (got " + exact_text(unjammed_max_nC) + ")");
}

RegimeResult classify_regime(const RegimeInput& in, const RegimeParams& p) {
  p.validate();
  RegimeResult r;
  const std::size_t n1 = in.n_type1 + in.n_release1, n2 = in.n_type2 + in.n_release2;
  const std::size_t n_events = n1 + n2;
  r.type1_fraction = n_events > 0 ? static_cast<double>(n1) / static_cast<double>(n_events) : std::nan("");
  r.cdf_contains_half = in.cdf_ci_low <= 0.5 && 0.5 <= in.cdf_ci_high;
  const double rate = in.strain_span > 0 ? static_cast<double>(n_events) / in.strain_span : 0.0;
  r.quaking = in.frac_below >= p.quake_fraction && n_events >= static_cast<std::size_t>(p.min_events) &&
              rate >= p.min_rate;
  const std::string cdf = "CDF at 0 in [" + exact_text(in.cdf_ci_low) + ", " + exact_text(in.cdf_ci_high) + "]";
  const std::string fb = "frac_below = " + exact_text(in.frac_below) + " (quake_fraction " +
                         exact_text(p.quake_fraction) + "), " + std::to_string(n_events) + " quakes (" +
                         std::to_string(in.n_type1) + " + " + std::to_string(in.n_type2) + " n_C jumps, " +
                         std::to_string(in.n_release1) + " + " + std::to_string(in.n_release2) +
                         " typed releases without one; min_events " + std::to_string(p.min_events) + "), " +
                         exact_text(rate) + " per unit strain (min_rate " + exact_text(p.min_rate) + ")";
  if (r.cdf_contains_half && in.cdf_ci_low <= p.packed_cdf) {
    r.regime = Regime::kUndetermined;
    r.reason = cdf + " contains 0.5 and packed_cdf " + exact_text(p.packed_cdf) +
               ": too few increments to tell an unbiased run from a packed one (shear further)";
  } else if (r.cdf_contains_half && in.mean_nC > p.unjammed_max_nC) {
    r.regime = Regime::kUndetermined;
    r.reason = cdf + " contains 0.5, but mean n_C " + exact_text(in.mean_nC) + " > unjammed_max_nC " +
               exact_text(p.unjammed_max_nC) + ": a packing above the isostatic contact number is not unjammed";
  } else if (r.cdf_contains_half) {
    r.regime = Regime::kFullyUnjammed;
    r.reason = cdf + " contains 0.5";
  } else if (r.quaking) {
    const std::string f1 = "type-I share " + exact_text(r.type1_fraction) + " (type_fraction " +
                           exact_text(p.type_fraction) + ")";
    if (r.type1_fraction >= p.type_fraction) r.regime = Regime::kTypeI;
    else if (r.type1_fraction <= 1 - p.type_fraction) r.regime = Regime::kTypeII;
    else r.regime = Regime::kMixed;
    r.reason = cdf + " excludes 0.5; quaking: " + fb + "; " + f1;
  } else {
    r.regime = in.mean_mu >= p.mu_split ? Regime::kFullFriction : Regime::kFreeSlipping;
    r.reason = cdf + " excludes 0.5; not quaking: " + fb + "; mean mu " + exact_text(in.mean_mu) +
               (in.mean_mu >= p.mu_split ? " >= " : " < ") + "mu_split " + exact_text(p.mu_split);
  }
  return r;
}

}  // namespace quakes
