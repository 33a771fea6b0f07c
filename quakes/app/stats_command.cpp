// quakes/app/stats_command.cpp -- `quakes stats RECORD`: per event quantity (|dn_C|, energy
// drop, duration, waiting time) its CCDF and power-law fit (analysis/stats.h), the b-value of
// the energy drops and the power-law exponent against the detection threshold, as JSON.
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "quakes/analysis/stats.h"
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"

namespace quakes {
namespace {

Json fit_json(const PowerLawFit& f) {
  Json j;
  j["fitted"] = f.fitted;
  if (!f.fitted) {
    j["reason"] = f.reason;
    j["n"] = f.n;
    return j;
  }
  j["n"] = f.n;
  j["n_tail"] = f.n_tail;
  j["xmin"] = f.xmin;
  j["alpha"] = f.alpha;
  j["alpha_err"] = f.alpha_err;
  j["alpha_err_bootstrap"] = f.alpha_err_bootstrap;
  j["xmin_err_bootstrap"] = f.xmin_err_bootstrap;
  j["ks_distance"] = f.D;
  j["p_value"] = f.p_value;
  j["log_likelihood"] = f.log_likelihood;
  j["vs_exponential"] = {{"R", f.vs_exponential.R}, {"p", f.vs_exponential.p},
                         {"favours", f.vs_exponential.favours}, {"lambda", f.exp_lambda}};
  j["vs_lognormal"] = {{"R", f.vs_lognormal.R}, {"p", f.vs_lognormal.p}, {"favours", f.vs_lognormal.favours},
                       {"mu", f.lognormal_mu}, {"sigma", f.lognormal_sigma}};
  return j;
}

struct Quantity {
  const char* name;
  std::string unit;
  const std::vector<double>* x;
};

Json quantity_json(const Quantity& q, const PowerLawFit& fit) {
  const Ccdf c = ccdf(*q.x);
  Json j;
  j["unit"] = q.unit;
  j["n"] = q.x->size();
  j["fit"] = fit_json(fit);
  j["ccdf"] = {{"x", c.x}, {"p", c.p}};
  return j;
}

Json b_value_json(const BValue& b, const std::string& energy_unit) {
  Json j;
  j["fitted"] = b.fitted;
  if (b.fitted) {
    j["energy_c"] = b.energy_c;
    j["m_c"] = b.m_c;
    j["n"] = b.n;
    j["b"] = b.b;
    j["b_err"] = b.b_err;
  } else {
    j["reason"] = b.reason;
  }
  j["magnitude"] = "M = (2/3) log10(energy drop / 1 " + energy_unit + ")";
  return j;
}

Json sweep_json(const std::vector<SweepPoint>& sweep) {
  Json rows = Json::array();
  for (const SweepPoint& p : sweep) {
    Json j;
    j["threshold"] = p.threshold;
    j["n_events"] = p.n_events;
    j["fitted"] = p.fit.fitted;
    if (p.fit.fitted) {
      j["alpha"] = p.fit.alpha;
      j["alpha_err"] = p.fit.alpha_err;
      j["xmin"] = p.fit.xmin;
      j["n_tail"] = p.fit.n_tail;
    } else {
      j["reason"] = p.fit.reason;
    }
    rows.push_back(std::move(j));
  }
  return rows;
}

}  // namespace

void cmd_stats(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  const bool have_volume = std::isfinite(a.run.volume) && a.run.volume > 0;
  const EventSamples s = event_samples(a.det.events, have_volume ? a.run.volume : 1.0);
  const std::string energy_unit = have_volume ? "J" : "Pa";
  const Quantity qs[4] = {{"abs_dn_C", "1", &s.abs_dn_C},
                          {"energy_drop", energy_unit, &s.energy_drop},
                          {"duration", "s", &s.duration},
                          {"waiting_time", "s", &s.waiting_time}};
  PowerLawFit fits[4];
  for (int k = 0; k < 4; ++k) fits[k] = fit_power_law(*qs[k].x, o.stats);
  const double e_c = o.stats.mc_energy > 0 ? o.stats.mc_energy : (fits[1].fitted ? fits[1].xmin : 0.0);
  BValue b;
  if (e_c > 0) b = b_value(s.energy_drop, e_c);
  else b.reason = "no energy of completeness: stats.mc_energy is 0 and the energy drops have no power-law x_min (" +
                  fits[1].reason + ")";
  const std::vector<SweepPoint> sweep = threshold_sweep(a.run.time, a.run.strain, a.run.n_C, a.run.rho_EE, detection_increments(a.run, o), o.det, o.stats);

  const std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.stats);
  Json j = json_input(a);
  j["n_events"] = a.det.events.size();
  j["n_type1"] = a.det.n_type1;
  j["n_type2"] = a.det.n_type2;
  j["energy_unit"] = energy_unit;
  Json quantities = Json::object();
  for (int k = 0; k < 4; ++k) quantities[qs[k].name] = quantity_json(qs[k], fits[k]);
  j["quantities"] = std::move(quantities);
  j["b_value"] = b_value_json(b, energy_unit);
  j["threshold_sweep"] = sweep_json(sweep);
  j["parameters"] = json_parameters(ps);
  emit(o, json_text(j) + "\n");
}

}  // namespace quakes
