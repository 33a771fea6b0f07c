// quakes/app/point.cpp -- a run's state-diagram point from its record, to JSON and back.
#include "quakes/app/point.h"

#include <charconv>
#include <cstdint>
#include <limits>

#include "quakes/analysis/errors.h"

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

const Json& member(const Json& j, const char* key, const std::string& file) {
  const auto it = j.find(key);
  if (it == j.end()) throw DataError(file + ": summary has no point." + key + " (written by `quakes summary --json` of this version or later)");
  return *it;
}

// A number; null (how NaN is written) reads back as NaN.
double number(const Json& j, const char* key, const std::string& file) {
  const Json& v = member(j, key, file);
  if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!v.is_number()) throw DataError(file + ": point." + key + " is not a number");
  return v.get<double>();
}

std::uint64_t count(const Json& j, const char* key, const std::string& file) {
  const Json& v = member(j, key, file);
  if (!v.is_number_unsigned()) throw DataError(file + ": point." + key + " is not a non-negative integer");
  return v.get<std::uint64_t>();
}

std::string text(const Json& j, const char* key, const std::string& file) {
  const Json& v = member(j, key, file);
  if (!v.is_string()) throw DataError(file + ": point." + key + " is not a string");
  return v.get<std::string>();
}

bool flag(const Json& j, const char* key, const std::string& file) {
  const Json& v = member(j, key, file);
  if (!v.is_boolean()) throw DataError(file + ": point." + key + " is not true or false");
  return v.get<bool>();
}

}  // namespace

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

Json point_json(const RunPoint& p) {
  Json j;
  j["phi"] = p.phi;
  j["model"] = p.model;
  j["control_name"] = p.control_name;
  j["control"] = p.control;
  j["wall_speed"] = p.wall_speed;
  j["seed"] = p.seed;
  j["mean_nC"] = p.mean_nC;
  j["mean_rhoEE"] = p.mean_rhoEE;
  j["corr_drho_dn"] = p.corr;
  j["cdf_drho_at_zero"] = p.cdf0;
  j["frac_drho_below_minus_0p1"] = p.frac_below;
  j["n_type1"] = p.n_type1;
  j["n_type2"] = p.n_type2;
  j["regime"] = p.regime;
  j["steady"] = p.steady;
  j["quasi_static"] = p.quasi_static;
  j["strain_span"] = p.strain_span;
  return j;
}

RunPoint point_from_json(const Json& summary, const std::string& file) {
  if (!summary.is_object()) throw DataError(file + ": not a JSON object (expected `quakes summary --json` output)");
  const auto it = summary.find("point");
  if (it == summary.end() || !it->is_object())
    throw DataError(file + ": summary has no \"point\" object (written by `quakes summary --json` of this version or later)");
  const Json& j = *it;
  RunPoint p;
  p.file = file;
  p.phi = number(j, "phi", file);
  p.model = text(j, "model", file);
  p.control_name = text(j, "control_name", file);
  p.control = number(j, "control", file);
  p.wall_speed = number(j, "wall_speed", file);
  p.seed = count(j, "seed", file);
  p.mean_nC = number(j, "mean_nC", file);
  p.mean_rhoEE = number(j, "mean_rhoEE", file);
  p.corr = number(j, "corr_drho_dn", file);
  p.cdf0 = number(j, "cdf_drho_at_zero", file);
  p.frac_below = number(j, "frac_drho_below_minus_0p1", file);
  p.n_type1 = count(j, "n_type1", file);
  p.n_type2 = count(j, "n_type2", file);
  p.regime = text(j, "regime", file);
  p.steady = flag(j, "steady", file);
  p.quasi_static = flag(j, "quasi_static", file);
  p.strain_span = number(j, "strain_span", file);
  return p;
}

}  // namespace quakes
