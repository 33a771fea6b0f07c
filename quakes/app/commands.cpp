#include "quakes/app/commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>

#include "formats/catalog.h"
#include "quakes/analysis/errors.h"
#include "quakes/app/analysis.h"
#include "quakes/io/catalog_export.h"
#include "quakes/io/event_export.h"
#include "quakes/io/json.h"
#include "quakes/io/output.h"
#include "quakes/io/run.h"
#include "quakes/io/sha256.h"

#include "code_version.h"

namespace quakes {

std::string toolkit_version() { return CODE_VERSION; }

namespace {

std::vector<ParamEntry> derived_entries(const Analysis& a, bool with_events) {
  const Run& r = a.run;
  std::vector<ParamEntry> d = {
      {"derived", "n_shear_samples", std::to_string(r.strain.size()), "1", "samples of the shear stage analysed"},
      {"derived", "strain_first", exact_text(r.strain.front()), "1", "strain of the first shear sample"},
      {"derived", "strain_last", exact_text(r.strain.back()), "1", "strain of the last shear sample"},
      {"derived", "strain_step", exact_text(a.inc.strain_step), "1", "strain between samples"},
      {"derived", "lag", std::to_string(a.inc.lag), "1", "samples per increment interval"},
      {"derived", "volume", exact_text(r.volume), "m^3", "box volume X0 Y0 Z0"},
      {"derived", "z0_source", r.z0_source, "", "where Z0 came from"},
  };
  if (with_events) {
    const DetectResult& t = a.det;
    d.push_back({"derived", "median_dn_C", exact_text(t.median_dn), "1", "median of dn_C"});
    d.push_back({"derived", "noise_scale", exact_text(t.sigma), "1", "noise scale of dn_C"});
    d.push_back({"derived", "noise_scale_source", t.sigma_source, "", "mad, std (MAD was 0) or none"});
    d.push_back({"derived", "threshold_abs", exact_text(t.threshold_abs), "1", "threshold on |dn_C - median|"});
    d.push_back({"derived", "merge_gap_samples", std::to_string(t.merge_gap_samples), "1", "merge gap in samples"});
    d.push_back({"derived", "n_flagged", std::to_string(t.n_flagged), "1", "increments above the threshold"});
  }
  return d;
}

// The steady-state and quasi-static findings, as stored numbers (summary, regime, catalog).
std::vector<ParamEntry> steady_entries(const Analysis& a) {
  const SteadyResult& t = a.steady;
  const QuasiStatic& q = a.qs;
  auto b = [](bool v) { return std::string(v ? "true" : "false"); };
  return {
      {"derived", "steady_state", b(t.steady), "", "n_C and rho_EE stopped drifting (steady.*)"},
      {"derived", "steady_strain", exact_text(t.steady_strain), "1", "start of the steady part, the MSER truncation (NaN: not steady)"},
      {"derived", "steady_reason", t.reason, "", "the truncation found, or why not steady"},
      {"derived", "final_window_from", exact_text(t.final_nC.strain_from), "1", "start strain of the averaging window"},
      {"derived", "final_window_short", b(t.final_window_short), "", "series shorter than steady.window: all of it averaged"},
      {"derived", "final_mean_nC", exact_text(t.final_nC.mean), "1", "mean n_C over the final window"},
      {"derived", "final_se_nC", exact_text(t.final_nC.se), "1", "its batch-means standard error"},
      {"derived", "final_mean_rhoEE", exact_text(t.final_rhoEE.mean), "Pa", "mean rho_EE over the final window"},
      {"derived", "final_se_rhoEE", exact_text(t.final_rhoEE.se), "Pa", "its batch-means standard error"},
      {"derived", "final_mean_shear_stress", exact_text(t.final_shear_stress.mean), "Pa", "mean wall shear stress, final window"},
      {"derived", "final_se_shear_stress", exact_text(t.final_shear_stress.se), "Pa", "its batch-means standard error"},
      {"derived", "inertia_frac_above", exact_text(q.frac_above), "1", "fraction of shear samples with I > steady.inertia_limit"},
      {"derived", "inertia_median", exact_text(q.median), "1", "median inertia number of the shear samples"},
      {"derived", "quasi_static", b(q.quasi_static), "", "inertia_frac_above <= steady.inertia_fraction"},
  };
}

void json_steady(JsonWriter& j, const Analysis& a) {
  const SteadyResult& t = a.steady;
  j.key("steady").begin_object();
  j.field("steady", t.steady).field("steady_strain", t.steady_strain).field("reason", t.reason);
  j.field("final_window_from", t.final_nC.strain_from).field("final_window_to", t.final_nC.strain_to);
  j.field("final_window_short", t.final_window_short);
  j.field("mean_nC", t.final_nC.mean).field("se_nC", t.final_nC.se);
  j.field("mean_rhoEE", t.final_rhoEE.mean).field("se_rhoEE", t.final_rhoEE.se);
  j.field("mean_shear_stress", t.final_shear_stress.mean).field("se_shear_stress", t.final_shear_stress.se);
  j.key("windows").begin_array();
  for (std::size_t k = 0; k < t.blocks_nC.size(); ++k) {
    j.begin_object().field("strain_from", t.blocks_nC[k].strain_from).field("strain_to", t.blocks_nC[k].strain_to);
    j.field("mean_nC", t.blocks_nC[k].mean).field("se_nC", t.blocks_nC[k].se);
    j.field("mean_rhoEE", t.blocks_rhoEE[k].mean).field("se_rhoEE", t.blocks_rhoEE[k].se).end_object();
  }
  j.end_array().end_object();
  const QuasiStatic& q = a.qs;
  j.key("quasi_static").begin_object();
  j.field("quasi_static", q.quasi_static).field("frac_above", q.frac_above).field("n_samples", q.n);
  j.field("n_above", q.n_above).field("n_infinite", q.n_infinite).field("median", q.median).field("max_finite", q.max_finite);
  j.field("reason", q.reason).end_object();
}

void json_releases(JsonWriter& j, const Analysis& a) {
  const ReleaseResult& r = a.rel;
  j.key("releases").begin_object();
  j.field("n", r.releases.size()).field("n_type1", r.n_type1).field("n_type2", r.n_type2).field("n_untyped", r.n_untyped);
  j.field("n_without_event", r.n_without_event).field("n_type1_without_event", r.n_type1_without_event);
  j.field("n_type2_without_event", r.n_type2_without_event).end_object();
}

// A parameter's text as a JSON value: a number or boolean when it is one, else a string.
void json_param_value(JsonWriter& j, const std::string& v) {
  if (v == "true" || v == "false") {
    j.value(v == "true");
    return;
  }
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (!v.empty() && end && *end == '\0' && std::isfinite(x) && v.find(',') == std::string::npos) j.value(x);
  else j.value(v);
}

void json_parameters(JsonWriter& j, const std::vector<ParamEntry>& ps) {
  j.key("parameters").begin_object();
  std::vector<std::string> sections;
  for (const auto& p : ps)
    if (std::find(sections.begin(), sections.end(), p.section) == sections.end()) sections.push_back(p.section);
  for (const auto& s : sections) {
    j.key(s).begin_object();
    for (const auto& p : ps)
      if (p.section == s) {
        j.key(p.key);
        json_param_value(j, p.value);
      }
    j.end_object();
  }
  j.end_object();
}

void json_input(JsonWriter& j, const Analysis& a) {
  j.field("input", a.run.name).field("input_sha256", a.id.sha256).field("input_bytes", static_cast<std::int64_t>(a.id.bytes));
  j.field("toolkit_version", toolkit_version());
}

// ---------------------------------------------------------------------------------------

// Every parameter behind an output: option_parameters, then the numbers derived from the
// run (with or without the detection's).
template <class... Sections>
std::vector<ParamEntry> parameters_of(const Options& o, const Analysis& a, bool with_detection, const Sections&... s) {
  std::vector<ParamEntry> ps = option_parameters(o, s...);
  append(ps, derived_entries(a, with_detection));
  return ps;
}

void cmd_increments(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, false);
  std::vector<ParamEntry> ps = parameters_of(o, a, false);
  const IncrementResult& r = a.inc;
  JsonWriter j;
  j.begin_object();
  json_input(j, a);
  j.field("lag", r.lag).field("strain_step", r.strain_step).field("n_increments", r.dn_C.size());
  j.field("corr_drho_dn", r.corr);
  j.field("cdf_drho_at_zero", r.cdf_at_zero).field("cdf_drho_below_zero", r.cdf_below_zero);
  j.field("cdf_drho_ci_low", r.ci_low).field("cdf_drho_ci_high", r.ci_high).field("confidence", o.inc.confidence);
  j.field("statistical_inefficiency", r.inefficiency).field("n_eff", r.n_eff);
  j.field("frac_drho_below_drop_level", r.frac_below).field("drop_level", o.inc.drop_level);
  j.field("frac_drho_below_minus_0p1", frac_below(r.x, -0.1));
  j.field("mean_nC", r.mean_nC).field("mean_rhoEE", r.mean_rhoEE);
  json_parameters(j, ps);
  j.end_object();

  OutputSet out;
  const std::string head = "# quakes increments of " + a.run.name + " (sha256 " + a.id.sha256 + "), toolkit " +
                           toolkit_version() + "\n" + csv_parameter_lines(ps);
  if (!o.series_out.empty()) {
    std::string s = head + "index,t,strain,dn_C,drho_EE,drho_over_mean\n";
    for (std::size_t i = 0; i < r.dn_C.size(); ++i)
      s += std::to_string(i) + "," + csv_number(a.run.time[i]) + "," + csv_number(a.run.strain[i]) + "," +
           csv_number(r.dn_C[i]) + "," + csv_number(r.drho_EE[i]) + "," + csv_number(r.x[i]) + "\n";
    out.add_text(o.series_out, s);
  }
  if (!o.cdf_out.empty()) {
    std::string s = head + "drho_over_mean,cdf\n";
    const double n = static_cast<double>(r.cdf_x.size());
    for (std::size_t k = 0; k < r.cdf_x.size(); ++k)
      if (k + 1 == r.cdf_x.size() || r.cdf_x[k + 1] != r.cdf_x[k])
        s += csv_number(r.cdf_x[k]) + "," + csv_number(static_cast<double>(k + 1) / n) + "\n";
    out.add_text(o.cdf_out, s);
  }
  emit(o, j.str() + "\n", &out);
}

formats::Catalog catalog_of(const Analysis& a, const Options& o) {
  std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.steady);
  append(ps, steady_entries(a));
  return build_catalog(a.run, a.id, a.det, ps, toolkit_version());
}

void cmd_detect(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  emit(o, catalog_csv(catalog_of(a, o)));
}

void cmd_catalog(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  const formats::Catalog c = catalog_of(a, o);
  std::string csv = o.csv_out;
  if (csv.empty()) csv = std::filesystem::path(o.output).replace_extension(".csv").string();
  if (csv == o.output) throw InputError("quakes catalog: --csv must differ from --output (both '" + csv + "')");
  OutputSet out;
  out.add_text(csv, catalog_csv(c));
  out.add_writer(o.output, [&c](const std::string& path) { formats::write_catalog(path, c); });
  out.commit();
  std::printf("%s: %zu events -> %s, %s\n", a.run.name.c_str(), c.events.size(), o.output.c_str(), csv.c_str());
}

void cmd_regime(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  const RegimeResult g = regime_of(a, o);
  std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.reg, o.steady);
  JsonWriter j;
  j.begin_object();
  json_input(j, a);
  j.field("regime", regime_name(g.regime)).field("reason", g.reason);
  j.field("quasi_static", a.qs.quasi_static).field("inertia_frac_above", a.qs.frac_above);
  j.field("quasi_static_reason", a.qs.reason);
  j.field("cdf_contains_half", g.cdf_contains_half).field("quaking", g.quaking);
  j.field("cdf_drho_ci_low", a.inc.ci_low).field("cdf_drho_ci_high", a.inc.ci_high);
  j.field("frac_drho_below_drop_level", a.inc.frac_below).field("drop_level", o.inc.drop_level);
  j.field("n_events", a.det.events.size()).field("n_type1", a.det.n_type1).field("n_type2", a.det.n_type2);
  j.field("type1_fraction", g.type1_fraction).field("mean_mu", a.mean_mu);
  json_releases(j, a);
  json_parameters(j, ps);
  j.end_object();
  emit(o, j.str() + "\n");
}

double median_step(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d.push_back(t[i + 1] - t[i]);
  return median(d);
}

void spectrum_of(const Options& o);

void cmd_spectrum(const Options& o) {
  try {
    spectrum_of(o);
  } catch (const DataError& e) {
    throw naming(o.inputs[0], e);
  }
}

void spectrum_of(const Options& o) {
  const Run run = read_run(o.inputs[0]);
  InputIdentity id;
  id.sha256 = sha256_file(o.inputs[0], &id.bytes);
  const double dgamma = strain_sampling(run.strain).step;
  const double dt = median_step(run.time);
  if (!(dt > 0)) throw DataError(o.inputs[0] + ": shear-stage sample times do not increase");
  struct Column {
    const char* name;
    const char* unit;
    const std::vector<double>* x;
  };
  const Column cols[3] = {{"n_C", "1", &run.n_C}, {"rho_EE", "Pa", &run.rho_EE}, {"shear_stress", "Pa", &run.shear_stress}};
  Psd per_s[3], per_strain[3];
  for (int k = 0; k < 3; ++k) {
    per_s[k] = welch_psd(*cols[k].x, dt, o.spec);
    per_strain[k] = welch_psd(*cols[k].x, dgamma, o.spec);
  }
  std::vector<ParamEntry> ps = o.spec.entries();
  ps.push_back({"derived", "n_shear_samples", std::to_string(run.strain.size()), "1", "samples analysed"});
  ps.push_back({"derived", "sample_dt", exact_text(dt), "s", "time between samples"});
  ps.push_back({"derived", "sample_dstrain", exact_text(dgamma), "1", "strain between samples"});
  ps.push_back({"derived", "segment_length", std::to_string(per_s[0].segment_length), "1", "samples per segment"});
  ps.push_back({"derived", "n_segments", std::to_string(per_s[0].n_segments), "1", "segments averaged"});
  for (int k = 0; k < 3; ++k) {
    ps.push_back({"derived", std::string("variance_") + cols[k].name, exact_text(per_s[k].variance),
                  std::string(cols[k].unit) + "^2", "variance of the detrended series"});
    ps.push_back({"derived", std::string("segment_variance_") + cols[k].name, exact_text(per_s[k].segment_variance),
                  std::string(cols[k].unit) + "^2", "mean over segments of the detrended segment's variance"});
    ps.push_back({"derived", std::string("integral_") + cols[k].name, exact_text(per_s[k].integral),
                  std::string(cols[k].unit) + "^2", "sum of S df (Parseval: the window-weighted segment variance)"});
  }
  std::string s = "# quakes spectrum of " + run.name + " (sha256 " + id.sha256 + "), toolkit " + toolkit_version() +
                  "\n# one-sided Welch PSD; S_per_Hz integrates over f_Hz, S_per_strain over f_per_strain, to the "
                  "variance\n" +
                  csv_parameter_lines(ps);
  s += "f_Hz,f_per_strain";
  for (const auto& c : cols) {
    s.append(",S_").append(c.name).append("_per_Hz");
    s.append(",S_").append(c.name).append("_per_strain");
  }
  s += "\n";
  for (std::size_t i = 0; i < per_s[0].f.size(); ++i) {
    s += csv_number(per_s[0].f[i]) + "," + csv_number(per_strain[0].f[i]);
    for (int k = 0; k < 3; ++k) {
      s.append(",").append(csv_number(per_s[k].S[i]));
      s.append(",").append(csv_number(per_strain[k].S[i]));
    }
    s += "\n";
  }
  emit(o, s);
}

void json_fit(JsonWriter& j, const PowerLawFit& f) {
  j.begin_object();
  j.field("fitted", f.fitted);
  if (!f.fitted) {
    j.field("reason", f.reason).field("n", f.n);
    j.end_object();
    return;
  }
  j.field("n", f.n).field("n_tail", f.n_tail).field("xmin", f.xmin).field("alpha", f.alpha).field("alpha_err", f.alpha_err);
  j.field("alpha_err_bootstrap", f.alpha_err_bootstrap).field("xmin_err_bootstrap", f.xmin_err_bootstrap);
  j.field("ks_distance", f.D).field("p_value", f.p_value).field("log_likelihood", f.log_likelihood);
  j.key("vs_exponential").begin_object().field("R", f.vs_exponential.R).field("p", f.vs_exponential.p);
  j.field("favours", f.vs_exponential.favours).field("lambda", f.exp_lambda).end_object();
  j.key("vs_lognormal").begin_object().field("R", f.vs_lognormal.R).field("p", f.vs_lognormal.p);
  j.field("favours", f.vs_lognormal.favours).field("mu", f.lognormal_mu).field("sigma", f.lognormal_sigma).end_object();
  j.end_object();
}

void cmd_stats(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  const bool have_volume = std::isfinite(a.run.volume) && a.run.volume > 0;
  const EventSamples s = event_samples(a.det.events, have_volume ? a.run.volume : 1.0);
  const std::string energy_unit = have_volume ? "J" : "Pa";
  struct Quantity {
    const char* name;
    std::string unit;
    const std::vector<double>* x;
  };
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
  const std::vector<SweepPoint> sweep = threshold_sweep(a.run.time, a.run.strain, a.run.n_C, a.run.rho_EE, o.inc, o.det, o.stats);

  std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.stats);
  JsonWriter j;
  j.begin_object();
  json_input(j, a);
  j.field("n_events", a.det.events.size()).field("n_type1", a.det.n_type1).field("n_type2", a.det.n_type2);
  j.field("energy_unit", energy_unit);
  j.key("quantities").begin_object();
  for (int k = 0; k < 4; ++k) {
    j.key(qs[k].name).begin_object();
    j.field("unit", qs[k].unit).field("n", qs[k].x->size());
    j.key("fit");
    json_fit(j, fits[k]);
    const Ccdf c = ccdf(*qs[k].x);
    j.key("ccdf").begin_object().key("x").array(c.x).key("p").array(c.p).end_object();
    j.end_object();
  }
  j.end_object();
  j.key("b_value").begin_object().field("fitted", b.fitted);
  if (b.fitted) j.field("energy_c", b.energy_c).field("m_c", b.m_c).field("n", b.n).field("b", b.b).field("b_err", b.b_err);
  else j.field("reason", b.reason);
  j.field("magnitude", "M = (2/3) log10(energy drop / 1 " + energy_unit + ")").end_object();
  j.key("threshold_sweep").begin_array();
  for (const SweepPoint& p : sweep) {
    j.begin_object().field("threshold", p.threshold).field("n_events", p.n_events).field("fitted", p.fit.fitted);
    if (p.fit.fitted) {
      j.field("alpha", p.fit.alpha).field("alpha_err", p.fit.alpha_err).field("xmin", p.fit.xmin);
      j.field("n_tail", p.fit.n_tail);
    } else {
      j.field("reason", p.fit.reason);
    }
    j.end_object();
  }
  j.end_array();
  json_parameters(j, ps);
  j.end_object();
  emit(o, j.str() + "\n");
}

void cmd_summary(const Options& o) {
  std::string text;
  for (const std::string& path : o.inputs) {
    const Analysis a = analyse(path, o, true);
    const RegimeResult g = regime_of(a, o);
    std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.reg, o.steady);
    JsonWriter j;
    j.begin_object();
    json_input(j, a);
    j.field("n_events", a.det.events.size()).field("n_type1", a.det.n_type1).field("n_type2", a.det.n_type2);
    j.field("regime", regime_name(g.regime)).field("regime_reason", g.reason);
    j.field("corr_drho_dn", a.inc.corr);
    j.field("cdf_drho_at_zero", a.inc.cdf_at_zero).field("cdf_drho_below_zero", a.inc.cdf_below_zero);
    j.field("cdf_drho_ci_low", a.inc.ci_low).field("cdf_drho_ci_high", a.inc.ci_high);
    j.field("frac_drho_below_minus_0p1", frac_below(a.inc.x, -0.1));
    j.field("frac_drho_below_drop_level", a.inc.frac_below);
    j.field("mean_nC", a.inc.mean_nC).field("mean_rhoEE", a.inc.mean_rhoEE).field("mean_mu", a.mean_mu);
    j.field("max_inertia_number", a.max_inertia).field("n_inertia_infinite", a.n_inertia_inf);
    j.field("noise_scale_dn_C", a.det.sigma).field("lag", a.inc.lag);
    j.field("strain_first", a.run.strain.front()).field("strain_last", a.run.strain.back());
    json_steady(j, a);
    json_releases(j, a);
    json_parameters(j, ps);
    j.end_object();
    if (o.json) {
      text += j.str() + "\n";
    } else {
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
      text += buf;
    }
  }
  emit(o, text);
}

// The particles of events before and after them, for OVITO (event_export.h). The events
// and their snapshots are those of `quakes catalog` with the same options.
void cmd_export(const Options& o) {
  namespace fs = std::filesystem;
  const std::string& input = o.inputs[0];
  const Analysis a = analyse(input, o, true);
  const formats::Catalog c = catalog_of(a, o);
  const std::size_t n_events = c.events.size();

  std::vector<std::size_t> chosen;
  std::vector<std::pair<std::size_t, std::string>> skipped;  // event, why
  auto reason_of = [&](std::size_t k) {
    const formats::CatalogEvent& e = c.events[k];
    return missing_snapshot_reason(e.snapshot_before, e.snapshot_after, e.step_minus, e.step_plus, a.run.snapshot_steps);
  };
  if (!o.all_events) {
    const auto k = static_cast<std::size_t>(o.event);
    if (k >= n_events)
      throw DataError(input + ": event " + std::to_string(k) + " out of range: " +
                      (n_events == 0 ? std::string("no events were detected")
                                     : std::to_string(n_events) + " events were detected (0.." +
                                           std::to_string(n_events - 1) + ")") +
                      " with these detection parameters");
    const std::string why = reason_of(k);
    if (!why.empty()) throw DataError(input + ": event " + std::to_string(k) + " cannot be exported: " + why);
    chosen.push_back(k);
  } else {
    for (std::size_t k = 0; k < n_events; ++k) {
      const std::string why = reason_of(k);
      if (why.empty()) chosen.push_back(k);
      else skipped.emplace_back(k, why);
    }
  }

  const fs::path dir = o.output.empty() ? fs::path(fs::path(input).stem().string() + "_export") : fs::path(o.output);
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw formats::FormatError(dir.string() + ": exists and is not a directory");
  const bool created = !fs::exists(dir, ec);
  if (created && !fs::create_directories(dir, ec))
    throw formats::FormatError(dir.string() + ": cannot create the output directory: " + ec.message());
  // Remove a directory this command made when it fails, so a failed export leaves nothing.
  struct DirGuard {
    fs::path path;
    bool armed;
    ~DirGuard() {
      std::error_code e;
      if (armed && fs::is_empty(path, e)) fs::remove(path, e);
    }
  } guard{dir, created};

  std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det);
  JsonWriter j;
  j.begin_object();
  json_input(j, a);
  j.field("units", "SI (m, m/s, s, N, J)").field("box_x", a.run.box_x).field("box_y", a.run.box_y);
  j.field("n_events", n_events).field("n_exported", chosen.size()).field("n_skipped", skipped.size());
  j.field("selection", o.all_events ? std::string("all") : "event " + std::to_string(o.event));
  j.key("events").begin_array();

  {
    OutputSet out;
    const formats::RecordReader reader(input);
    std::map<std::int64_t, formats::Snapshot> cache;  // the snapshots of the last event: its
                                                      // after is often the next one's before
    auto snapshot = [&](std::int64_t k) -> const formats::Snapshot& {
      auto it = cache.find(k);
      if (it != cache.end()) return it->second;
      return cache.emplace(k, reader.snapshot(static_cast<std::size_t>(k))).first->second;
    };
    for (std::size_t k : chosen) {
      const formats::CatalogEvent& e = c.events[k];
      ExportEvent ev;
      ev.index = k;
      ev.type = e.type;
      ev.step_minus = e.step_minus;
      ev.step_plus = e.step_plus;
      ev.t_minus = e.t_minus;
      ev.t_plus = e.t_plus;
      ev.strain_minus = e.strain_minus;
      ev.strain_plus = e.strain_plus;
      for (auto it = cache.begin(); it != cache.end();)
        it = it->first < e.snapshot_before ? cache.erase(it) : std::next(it);
      EventFrames f;
      try {
        f = build_event_frames(reader.header(), snapshot(e.snapshot_before), snapshot(e.snapshot_after), ev);
      } catch (const formats::FormatError& err) {
        throw formats::FormatError(input + ": event " + std::to_string(k) + ": " + err.what());
      } catch (const DataError& err) {
        throw DataError(input + ": event " + std::to_string(k) + ": " + err.what());
      }
      const std::string stem = event_file_stem(k);
      out.stage_text((dir / (stem + ".xyz")).string(), event_extxyz(f));
      out.stage_text((dir / (stem + ".dump")).string(), event_dump(f));
      out.stage_text((dir / (stem + ".contacts.dump")).string(), event_dump_local(f));

      double max_disp = 0;
      for (std::size_t i = 0; i < f.id.size(); ++i)
        max_disp = std::max(max_disp, std::hypot(f.displacement[3 * i], f.displacement[3 * i + 1], f.displacement[3 * i + 2]));
      j.begin_object().field("index", k).field("type", static_cast<int>(e.type));
      j.field("type_name", e.type == 1 ? "I" : "II");
      j.field("step_minus", e.step_minus).field("step_plus", e.step_plus);
      j.field("t_minus", e.t_minus).field("t_plus", e.t_plus);
      j.field("strain_minus", e.strain_minus).field("strain_plus", e.strain_plus);
      j.field("dn_C", e.dn_C).field("energy_drop_J", e.energy_drop_J);
      j.field("snapshot_before", e.snapshot_before).field("snapshot_after", e.snapshot_after);
      j.field("snapshot_step_before", f.before.step).field("snapshot_step_after", f.after.step);
      j.field("snapshot_time_before", f.before.time).field("snapshot_time_after", f.after.time);
      j.field("snapshot_strain_before", f.before.strain).field("snapshot_strain_after", f.after.strain);
      j.field("n_particles", f.id.size());
      j.field("n_contacts_before", f.before.id_a.size()).field("n_contacts_after", f.after.id_a.size());
      j.field("max_displacement", max_disp);
      j.field("xyz", stem + ".xyz").field("dump", stem + ".dump").field("contacts_dump", stem + ".contacts.dump");
      j.end_object();
    }
    j.end_array();
    j.key("skipped").begin_array();
    for (const auto& [k, why] : skipped) j.begin_object().field("index", k).field("reason", why).end_object();
    j.end_array();
    json_parameters(j, ps);
    j.end_object();
    out.add_text((dir / "export.json").string(), j.str() + "\n");
    out.add_text((dir / "README.txt").string(), export_readme());
    out.commit();
  }
  guard.armed = false;

  if (!skipped.empty()) {
    std::string line = "quakes export: skipped " + std::to_string(skipped.size()) + " of " + std::to_string(n_events) +
                       " events without snapshots on both sides:";
    for (std::size_t i = 0; i < skipped.size(); ++i)
      line += (i ? "; " : " ") + std::string("event ") + std::to_string(skipped[i].first) + " (" + skipped[i].second + ")";
    std::fprintf(stderr, "%s\n", line.c_str());
  }
  std::printf("%s: %zu of %zu events exported -> %s\n", a.run.name.c_str(), chosen.size(), n_events, dir.string().c_str());
}

}  // namespace

void run_command(const Options& o) {
  if (o.command == "increments") cmd_increments(o);
  else if (o.command == "detect") cmd_detect(o);
  else if (o.command == "regime") cmd_regime(o);
  else if (o.command == "spectrum") cmd_spectrum(o);
  else if (o.command == "stats") cmd_stats(o);
  else if (o.command == "catalog") cmd_catalog(o);
  else if (o.command == "summary") cmd_summary(o);
  else if (o.command == "export") cmd_export(o);
  else if (o.command == "diagram") cmd_diagram(o);
  else throw InputError("unknown command '" + o.command + "'");
}

}  // namespace quakes
