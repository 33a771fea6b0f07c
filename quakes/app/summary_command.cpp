// quakes/app/summary_command.cpp -- `quakes summary RECORD...`: per record the events, the
// regime, the increments' statistics and the steady state, as a line of text or (--json) a
// JSON object per line.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/point.h"
#include "quakes/app/report.h"

namespace quakes {
namespace {

Json steady_json(const SteadyResult& t) {
  Json j;
  j["steady"] = t.steady;
  j["steady_strain"] = t.steady_strain;
  j["reason"] = t.reason;
  j["final_window_from"] = t.final_nC.strain_from;
  j["final_window_to"] = t.final_nC.strain_to;
  j["final_window_short"] = t.final_window_short;
  j["mean_nC"] = t.final_nC.mean;
  j["se_nC"] = t.final_nC.se;
  j["mean_rhoEE"] = t.final_rhoEE.mean;
  j["se_rhoEE"] = t.final_rhoEE.se;
  j["mean_shear_stress"] = t.final_shear_stress.mean;
  j["se_shear_stress"] = t.final_shear_stress.se;
  Json windows = Json::array();
  for (std::size_t k = 0; k < t.blocks_nC.size(); ++k)
    windows.push_back(Json{{"strain_from", t.blocks_nC[k].strain_from}, {"strain_to", t.blocks_nC[k].strain_to},
                       {"mean_nC", t.blocks_nC[k].mean}, {"se_nC", t.blocks_nC[k].se},
                       {"mean_rhoEE", t.blocks_rhoEE[k].mean}, {"se_rhoEE", t.blocks_rhoEE[k].se}});
  j["windows"] = std::move(windows);
  return j;
}

Json quasi_static_json(const QuasiStatic& q) {
  Json j;
  j["quasi_static"] = q.quasi_static;
  j["frac_above"] = q.frac_above;
  j["n_samples"] = q.n;
  j["n_above"] = q.n_above;
  j["n_infinite"] = q.n_infinite;
  j["median"] = q.median;
  j["max_finite"] = q.max_finite;
  j["reason"] = q.reason;
  return j;
}

Json summary_json(const Analysis& a, const Options& o, const RegimeResult& g, const std::vector<ParamEntry>& ps) {
  Json j = json_input(a);
  try {
    j["point"] = point_json(run_point(a, o));  // what `quakes diagram --summaries` reads
  } catch (const DataError&) {
    j["point"] = nullptr;  // a record without the run parameters (phi, model, seed, ...) has no diagram point
  }
  j["n_events"] = a.det.events.size();
  j["n_type1"] = a.det.n_type1;
  j["n_type2"] = a.det.n_type2;
  j["regime"] = regime_name(g.regime);
  j["regime_reason"] = g.reason;
  j["corr_drho_dn"] = a.inc.corr;
  j["cdf_drho_at_zero"] = a.inc.cdf_at_zero;
  j["cdf_drho_below_zero"] = a.inc.cdf_below_zero;
  j["cdf_drho_ci_low"] = a.inc.ci_low;
  j["cdf_drho_ci_high"] = a.inc.ci_high;
  j["frac_drho_below_minus_0p1"] = frac_below(a.inc.x, -0.1);
  j["frac_drho_below_drop_level"] = a.inc.frac_below;
  j["mean_nC"] = a.inc.mean_nC;
  j["mean_rhoEE"] = a.inc.mean_rhoEE;
  j["mean_mu"] = a.mean_mu;
  j["max_inertia_number"] = a.max_inertia;
  j["n_inertia_infinite"] = a.n_inertia_inf;
  j["noise_scale_dn_C"] = a.det.sigma;
  j["lag"] = a.inc.lag;
  j["strain_first"] = a.run.strain.front();
  j["strain_last"] = a.run.strain.back();
  j["steady"] = steady_json(a.steady);
  j["quasi_static"] = quasi_static_json(a.qs);
  j["quasi_static"]["kinetic_to_elastic"] = Json{{"median", a.kinetic.median}, {"p99", a.kinetic.p99},
                                                 {"max_finite", a.kinetic.max_finite}, {"n_infinite", a.kinetic.n_infinite}};
  j["releases"] = json_releases(a);
  j["parameters"] = json_parameters(ps);
  return j;
}

std::string summary_line(const Analysis& a, const RegimeResult& g) {
  char buf[1024];
  const SteadyResult& t = a.steady;
  std::snprintf(buf, sizeof buf,
                "%s: regime %s, %zu events (%zu type I, %zu type II), C = %.4f, CDF(0) = %.4f [%.4f, %.4f], "
                "frac(drho/mean < -0.1) = %.4f, mean n_C = %.4f, mean rho_EE = %.6g Pa, max I = %.3g\n"
                "  final %.3g strain: n_C = %.4f +- %.4f, rho_EE = %.6g +- %.3g Pa; %s\n  %s\n",
                a.run.name.c_str(), regime_name(g.regime), a.det.events.size(), a.det.n_type1, a.det.n_type2,
                a.inc.corr, a.inc.cdf_at_zero, a.inc.ci_low, a.inc.ci_high, frac_below(a.inc.x, -0.1),
                a.inc.mean_nC, a.inc.mean_rhoEE, a.max_inertia, t.final_nC.strain_to - t.final_nC.strain_from,
                t.final_nC.mean, t.final_nC.se, t.final_rhoEE.mean, t.final_rhoEE.se,
                t.steady ? ("steady from strain " + exact_text(t.steady_strain)).c_str()
                         : ("NOT steady: " + t.reason).c_str(),
                a.qs.reason.c_str());
  return buf;
}

}  // namespace

void cmd_summary(const Options& o) {
  std::string text;
  for (const std::string& path : o.inputs) {
    const Analysis a = analyse(path, o, true);
    const RegimeResult g = regime_of(a, o);
    if (o.json) text += json_text(summary_json(a, o, g, parameters_of(o, a, true, o.det, o.reg, o.steady))) + "\n";
    else text += summary_line(a, g);
  }
  emit(o, text);
}

}  // namespace quakes
