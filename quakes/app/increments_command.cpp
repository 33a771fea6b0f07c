// quakes/app/increments_command.cpp -- `quakes increments RECORD`: the increments of n_C and
// rho_EE over the increment interval, their correlation and the CDF of drho_EE/mean at 0, as
// JSON; with --series the increments and with --cdf their empirical CDF as CSV.
#include <string>
#include <vector>

#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"

namespace quakes {
namespace {

Json increments_json(const Analysis& a, const Options& o, const std::vector<ParamEntry>& ps) {
  const IncrementResult& r = a.inc;
  Json j = json_input(a);
  j["lag"] = r.lag;
  j["strain_step"] = r.strain_step;
  j["n_increments"] = r.dn_C.size();
  j["corr_drho_dn"] = r.corr;
  j["cdf_drho_at_zero"] = r.cdf_at_zero;
  j["cdf_drho_below_zero"] = r.cdf_below_zero;
  j["cdf_drho_ci_low"] = r.ci_low;
  j["cdf_drho_ci_high"] = r.ci_high;
  j["confidence"] = o.inc.confidence;
  j["statistical_inefficiency"] = r.inefficiency;
  j["n_eff"] = r.n_eff;
  j["frac_drho_below_drop_level"] = r.frac_below;
  j["drop_level"] = o.inc.drop_level;
  j["frac_drho_below_minus_0p1"] = frac_below(r.x, -0.1);
  j["mean_nC"] = r.mean_nC;
  j["mean_rhoEE"] = r.mean_rhoEE;
  j["parameters"] = json_parameters(ps);
  return j;
}

std::string series_csv(const Analysis& a) {
  const IncrementResult& r = a.inc;
  std::string s = "index,t,strain,dn_C,drho_EE,drho_over_mean\n";
  for (std::size_t i = 0; i < r.dn_C.size(); ++i)
    s += std::to_string(i) + "," + csv_number(a.run.time[i]) + "," + csv_number(a.run.strain[i]) + "," +
         csv_number(r.dn_C[i]) + "," + csv_number(r.drho_EE[i]) + "," + csv_number(r.x[i]) + "\n";
  return s;
}

// The empirical CDF of drho_EE/mean: one row per distinct value, at its last (sorted) copy.
std::string cdf_csv(const IncrementResult& r) {
  std::string s = "drho_over_mean,cdf\n";
  const double n = static_cast<double>(r.cdf_x.size());
  for (std::size_t k = 0; k < r.cdf_x.size(); ++k)
    if (k + 1 == r.cdf_x.size() || r.cdf_x[k + 1] != r.cdf_x[k])
      s += csv_number(r.cdf_x[k]) + "," + csv_number(static_cast<double>(k + 1) / n) + "\n";
  return s;
}

}  // namespace

void cmd_increments(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, false);
  const std::vector<ParamEntry> ps = parameters_of(o, a, false);
  OutputSet out;
  const std::string head = "# quakes increments of " + a.run.name + " (sha256 " + a.id.sha256 + "), toolkit " +
                           toolkit_version() + "\n" + csv_parameter_lines(ps);
  if (!o.series_out.empty()) out.add_text(o.series_out, head + series_csv(a));
  if (!o.cdf_out.empty()) out.add_text(o.cdf_out, head + cdf_csv(a.inc));
  emit(o, json_text(increments_json(a, o, ps)) + "\n", &out);
}

}  // namespace quakes
