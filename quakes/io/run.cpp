#include "quakes/io/run.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "formats/record.h"
#include "formats/schema.h"
#include "quakes/analysis/errors.h"
#include "quakes/analysis/series.h"

namespace quakes {

Run read_run(const std::string& path) {
  formats::RecordReader reader(path);
  Run r;
  r.path = path;
  r.name = std::filesystem::path(path).filename().string();
  r.schema = std::string(formats::kRecordSchemaName) + "/" + std::to_string(formats::kRecordSchemaVersion);
  r.n_samples_total = reader.n_samples();
  const std::vector<std::int32_t> stage = reader.sample_stage();
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < stage.size(); ++i)
    if (stage[i] == kShearStage) rows.push_back(i);
  if (rows.empty())
    throw DataError(path + ": no shear-stage samples (no row of /observables/stage is " + std::to_string(kShearStage) +
                    " among " + std::to_string(stage.size()) + "): the run never reached the shear");

  auto take = [&](const char* name, std::vector<double>& out, bool allow_pos_inf = false) {
    const formats::Series s = reader.observable(name);
    out.reserve(rows.size());
    for (std::size_t i : rows) out.push_back(s.value[i]);
    try {
      require_finite(out, name, allow_pos_inf);
    } catch (const DataError& e) {
      throw DataError(path + ": " + e.what());
    }
    if (r.time.empty()) {
      for (std::size_t i : rows) {
        r.time.push_back(s.time[i]);
        r.step.push_back(s.step[i]);
      }
    }
  };
  take("strain", r.strain);
  take("n_C", r.n_C);
  take("rho_EE", r.rho_EE);
  take("shear_stress", r.shear_stress);
  take("inertia_number", r.inertia_number, true);
  take("mean_mu", r.mean_mu);
  take("frac_sliding", r.frac_sliding);
  take("rho_K", r.rho_K);
  require_finite(r.time, "time");

  r.snapshot_steps = reader.snapshot_steps();
  r.snapshot_windows = reader.snapshot_windows();
  const formats::RecordHeader& h = reader.header();
  r.box_x = h.box_x;
  r.box_y = h.box_y;
  for (const auto& p : h.parameters) r.parameters.push_back({p.section, p.key, p.value, p.unit});
  r.z0 = std::nan("");
  if (const std::string* text = find_parameter(r, formats::kParamDerivedSection, formats::kParamZ0)) {
    char* end = nullptr;
    const double v = std::strtod(text->c_str(), &end);
    if (end != text->c_str() && std::isfinite(v) && v > 0) {
      r.z0 = v;
      r.z0_source = "parameters/derived/z0";
    }
  }
  if (!std::isfinite(r.z0)) {
    std::vector<double> z;
    take("top_wall_z", z);
    r.z0 = mean(z);
    r.z0_source = "mean top_wall_z";
  }
  r.volume = r.box_x * r.box_y * r.z0;
  return r;
}

const std::string* find_parameter(const Run& r, const std::string& section, const std::string& key) {
  for (const RunParameter& p : r.parameters)
    if (p.section == section && p.key == key) return &p.value;
  return nullptr;
}

const std::string& require_parameter(const Run& r, const std::string& section, const std::string& key) {
  const std::string* v = find_parameter(r, section, key);
  if (!v) throw DataError(r.path + ": the record has no parameter /parameters/" + section + "/" + key);
  return *v;
}

double parameter_number(const Run& r, const std::string& section, const std::string& key) {
  const std::string& text = require_parameter(r, section, key);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw DataError(r.path + ": /parameters/" + section + "/" + key + " is '" + text + "', not a finite number");
  return v;
}

}  // namespace quakes
