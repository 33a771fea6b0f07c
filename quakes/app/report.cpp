#include "quakes/app/report.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "quakes/analysis/errors.h"
#include "quakes/app/commands.h"
#include "quakes/io/catalog_export.h"

namespace quakes {
namespace {

// The steady-state and quasi-static findings, as stored numbers (the catalog's).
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

// A parameter's text as a JSON value: a number or boolean when it is one, else a string.
Json param_value(const std::string& v) {
  if (v == "true" || v == "false") return v == "true";
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (!v.empty() && end && *end == '\0' && std::isfinite(x) && v.find(',') == std::string::npos) return x;
  return v;
}

}  // namespace

void append(std::vector<ParamEntry>& to, const std::vector<ParamEntry>& from) { to.insert(to.end(), from.begin(), from.end()); }

std::vector<ParamEntry> derived_entries(const Analysis& a, bool with_detection) {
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
  if (with_detection) {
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

formats::Catalog catalog_of(const Analysis& a, const Options& o) {
  std::vector<ParamEntry> ps = parameters_of(o, a, true, o.det, o.steady);
  append(ps, steady_entries(a));
  return build_catalog(a.run, a.id, a.det, ps, toolkit_version());
}

std::string csv_parameter_lines(const std::vector<ParamEntry>& ps) {
  std::string s;
  for (const auto& p : ps)
    s += "# [" + p.section + "] " + p.key + " = " + p.value + (p.unit.empty() ? "" : " (" + p.unit + ")") + "\n";
  return s;
}

Json json_input(const Analysis& a) {
  Json j;
  j["input"] = a.run.name;
  j["input_sha256"] = a.id.sha256;
  j["input_bytes"] = a.id.bytes;
  j["toolkit_version"] = toolkit_version();
  return j;
}

Json json_releases(const Analysis& a) {
  const ReleaseResult& r = a.rel;
  Json j;
  j["n"] = r.releases.size();
  j["n_type1"] = r.n_type1;
  j["n_type2"] = r.n_type2;
  j["n_untyped"] = r.n_untyped;
  j["n_without_event"] = r.n_without_event;
  j["n_type1_without_event"] = r.n_type1_without_event;
  j["n_type2_without_event"] = r.n_type2_without_event;
  return j;
}

Json json_parameters(const std::vector<ParamEntry>& ps) {
  Json j = Json::object();
  for (const auto& p : ps) j[p.section][p.key] = param_value(p.value);
  return j;
}

void emit(const Options& o, const std::string& text, OutputSet* extra) {
  OutputSet local;
  OutputSet& out = extra ? *extra : local;
  if (!o.output.empty()) out.add_text(o.output, text);
  out.commit();
  if (o.output.empty()) std::fwrite(text.data(), 1, text.size(), stdout);
}

}  // namespace quakes
