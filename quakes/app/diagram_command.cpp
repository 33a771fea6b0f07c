// quakes/app/diagram_command.cpp -- `quakes diagram RECORD...`: every record analysed as
// `quakes summary` does, its numbers grouped into state-diagram points (analysis/diagram.h)
// and written as one CSV row per point.
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "quakes/analysis/diagram.h"
#include "quakes/analysis/errors.h"
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/point.h"
#include "quakes/app/report.h"
#include "quakes/io/json.h"
#include "quakes/io/sha256.h"

namespace quakes {
namespace {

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

// The summaries of one diagram must come from one analysis: their "parameters" (without the
// per-run "derived" part) are compared with the first summary's.
Json analysis_parameters(const Json& summary, const std::string& file) {
  const auto it = summary.find("parameters");
  if (it == summary.end() || !it->is_object()) throw DataError(file + ": summary has no \"parameters\" object");
  Json p = *it;
  p.erase("derived");
  return p;
}

// Every JSON object (one per non-empty line) of a `quakes summary --json` output.
std::vector<Json> read_summaries(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot open the summary");
  std::vector<Json> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Json j = Json::parse(line, nullptr, false);
    if (j.is_discarded()) throw DataError(path + ": line " + std::to_string(out.size() + 1) + " is not JSON");
    out.push_back(std::move(j));
  }
  if (out.empty()) throw DataError(path + ": no summary in the file");
  return out;
}

std::string diagram_text(const Options& o, const std::vector<RunPoint>& runs, const std::string& inputs,
                         const std::string& parameters) {
  const std::vector<GridPoint> points = group_runs(runs);
  std::string s = "# quakes diagram, toolkit " + toolkit_version() + "\n# " + (o.from_summaries ? "summaries" : "records") +
                  ": " + std::to_string(runs.size()) + ", grid points: " + std::to_string(points.size()) +
                  "\n# a row per (phi on 4 decimals, model, control value): means over seeds, se = sd / sqrt(n) "
                  "(nan for one seed)\n" +
                  inputs + parameters + kDiagramColumns + "\n";
  for (const GridPoint& g : points) s += diagram_row(g);
  return s;
}

}  // namespace

void cmd_diagram(const Options& o) {
  std::vector<RunPoint> runs;
  std::string inputs;
  if (!o.from_summaries) {
    for (const std::string& path : o.inputs) {
      const Analysis a = analyse(path, o, true);
      runs.push_back(run_point(a, o));
      inputs += "# input " + path + " (sha256 " + a.id.sha256 + ", " + std::to_string(a.id.bytes) + " bytes)\n";
    }
    emit(o, diagram_text(o, runs, inputs, csv_parameter_lines(option_parameters(o, o.det, o.reg, o.steady))));
    return;
  }
  Json first_params;
  std::string first_file;
  for (const std::string& path : o.inputs) {
    const std::string sha = sha256_file(path);
    for (const Json& j : read_summaries(path)) {
      runs.push_back(point_from_json(j, path));
      const Json params = analysis_parameters(j, path);
      if (first_file.empty()) {
        first_params = params;
        first_file = path;
      } else if (params != first_params) {
        throw InputError(path + ": its analysis parameters differ from those of " + first_file +
                         " (a diagram combines summaries made with the same quakes options)");
      }
      const auto rec = j.find("input_sha256");
      inputs += "# input " + path + " (sha256 " + sha + "), summary of " + j.value("input", std::string("?")) +
                " (sha256 " + (rec != j.end() && rec->is_string() ? rec->get<std::string>() : std::string("?")) +
                "), toolkit " + j.value("toolkit_version", std::string("?")) + "\n";
    }
  }
  emit(o, diagram_text(o, runs, inputs, "# analysis parameters (from the summaries): " + json_text(first_params) + "\n"));
}

}  // namespace quakes
