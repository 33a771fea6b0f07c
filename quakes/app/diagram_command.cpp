// quakes/app/diagram_command.cpp -- `quakes diagram RECORD...`: every record analysed as
// `quakes summary` does, its numbers grouped into state-diagram points (analysis/diagram.h)
// and written as one CSV row per point.
#include <charconv>
#include <cstdint>
#include <string>
#include <vector>

#include "quakes/analysis/diagram.h"
#include "quakes/analysis/errors.h"
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"

namespace quakes {
namespace {

// The parameter that sets the friction of each contact model: the diagram's second axis
// (none for frictionless contacts), a key of /parameters/contact.
struct ControlAxis {
  const char* model;
  const char* name;
  const char* key;
};
constexpr ControlAxis kControlAxes[] = {{"sh", "Sl", "slipperiness"}, {"ch", "mu0", "mu0"}, {"frictionless", "none", nullptr}};

const ControlAxis& control_axis(const Run& r, const std::string& model) {
  for (const ControlAxis& c : kControlAxes)
    if (model == c.model) return c;
  throw DataError(r.path + ": /parameters/contact/model is '" + model + "' (expected sh, ch or frictionless)");
}

std::uint64_t seed_of(const Run& r) {
  const std::string& text = require_parameter(r, "protocol", "seed");
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto res = std::from_chars(text.data(), end, v);
  if (text.empty() || res.ec != std::errc() || res.ptr != end)
    throw DataError(r.path + ": /parameters/protocol/seed is '" + text + "', not a non-negative integer");
  return v;
}

// One run's row of the diagram: where it sits (its parameters) and what summary finds.
RunPoint run_point(const Analysis& a, const Options& o) {
  const Run& r = a.run;
  RunPoint p;
  p.file = r.path;
  p.phi = parameter_number(r, "derived", "phi");
  p.model = require_parameter(r, "contact", "model");
  const ControlAxis& axis = control_axis(r, p.model);
  p.control_name = axis.name;
  p.control = axis.key ? parameter_number(r, "contact", axis.key) : 0.0;
  p.wall_speed = parameter_number(r, "protocol", "wall_speed");
  p.seed = seed_of(r);
  p.mean_nC = a.steady.final_nC.mean;
  p.mean_rhoEE = a.steady.final_rhoEE.mean;
  p.corr = a.inc.corr;
  p.cdf0 = a.inc.cdf_at_zero;
  p.frac_below = frac_below(a.inc.x, -0.1);
  p.n_type1 = a.det.n_type1;
  p.n_type2 = a.det.n_type2;
  p.regime = regime_name(regime_of(a, o).regime);
  p.steady = a.steady.steady;
  p.quasi_static = a.qs.quasi_static;
  p.strain_span = r.strain.back() - r.strain.front();
  return p;
}

const char* kDiagramColumns =
    "phi,phi_mean,model,control_name,control,wall_speed,n_seeds,mean_nC,se_nC,mean_rhoEE,se_rhoEE,corr_drho_dn,se_corr_drho_dn,"
    "cdf_drho_at_zero,se_cdf_drho_at_zero,frac_drho_below_minus_0p1,se_frac_drho_below_minus_0p1,n_type1_total,"
    "n_type1_mean,n_type2_total,n_type2_mean,regime,regime_agree,n_steady,n_quasi_static,strain_span_mean,"
    "strain_span_min,seeds";

std::string diagram_row(const GridPoint& g) {
  auto cell = [](double v) { return csv_number(v) + ","; };
  auto count = [](std::size_t n) { return std::to_string(n) + ","; };
  auto both = [&](const MeanSe& m) { return cell(m.mean) + cell(m.se); };
  std::string seeds;
  for (std::uint64_t s : g.seeds) seeds.append(seeds.empty() ? "" : " ").append(std::to_string(s));
  return cell(g.phi) + cell(g.phi_mean) + g.model + "," + g.control_name + "," + cell(g.control) + cell(g.wall_speed) + count(g.n_seeds) +
         both(g.nC) + both(g.rhoEE) + both(g.corr) + both(g.cdf0) + both(g.frac_below) + count(g.n_type1_total) +
         cell(g.n_type1_mean) + count(g.n_type2_total) + cell(g.n_type2_mean) + g.regime + "," +
         count(g.regime_agree) + count(g.n_steady) + count(g.n_quasi_static) + cell(g.strain_span_mean) +
         cell(g.strain_span_min) + seeds + "\n";
}

}  // namespace

void cmd_diagram(const Options& o) {
  std::vector<RunPoint> runs;
  std::string inputs;
  for (const std::string& path : o.inputs) {
    const Analysis a = analyse(path, o, true);
    runs.push_back(run_point(a, o));
    inputs += "# input " + path + " (sha256 " + a.id.sha256 + ", " + std::to_string(a.id.bytes) + " bytes)\n";
  }
  const std::vector<GridPoint> points = group_runs(runs);
  std::string s = "# quakes diagram, toolkit " + toolkit_version() + "\n# records: " + std::to_string(runs.size()) +
                  ", grid points: " + std::to_string(points.size()) + "\n# a row per (phi on 4 decimals, model, control value): means over seeds, se = sd / sqrt(n) "
                  "(nan for one seed)\n" +
                  inputs + csv_parameter_lines(option_parameters(o, o.det, o.reg, o.steady)) + kDiagramColumns + "\n";
  for (const GridPoint& g : points) s += diagram_row(g);
  emit(o, s);
}

}  // namespace quakes
