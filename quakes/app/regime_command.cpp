// quakes/app/regime_command.cpp -- `quakes regime RECORD`: the regime label (analysis/regime.h)
// and the numbers that decided it, as JSON.
#include <string>
#include <vector>

#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"

namespace quakes {

void cmd_regime(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  const RegimeResult g = regime_of(a, o);
  const std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.reg, o.steady);
  Json j = json_input(a);
  j["regime"] = regime_name(g.regime);
  j["reason"] = g.reason;
  j["quasi_static"] = a.qs.quasi_static;
  j["inertia_frac_above"] = a.qs.frac_above;
  j["quasi_static_reason"] = a.qs.reason;
  j["cdf_contains_half"] = g.cdf_contains_half;
  j["quaking"] = g.quaking;
  j["cdf_drho_ci_low"] = a.inc.ci_low;
  j["cdf_drho_ci_high"] = a.inc.ci_high;
  j["frac_drho_below_drop_level"] = a.inc.frac_below;
  j["drop_level"] = o.inc.drop_level;
  j["n_events"] = a.det.events.size();
  j["n_type1"] = a.det.n_type1;
  j["n_type2"] = a.det.n_type2;
  j["type1_fraction"] = g.type1_fraction;
  j["mean_mu"] = a.mean_mu;
  j["releases"] = json_releases(a);
  j["parameters"] = json_parameters(ps);
  emit(o, json_text(j) + "\n");
}

}  // namespace quakes
