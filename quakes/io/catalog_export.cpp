#include "quakes/io/catalog_export.h"

#include <algorithm>
#include <cmath>

#include "formats/schema.h"
#include "quakes/io/event_export.h"
#include "quakes/io/output.h"

namespace quakes {

formats::Catalog build_catalog(const Run& run, const InputIdentity& input, const DetectResult& det,
                               const std::vector<ParamEntry>& parameters, const std::string& version) {
  formats::Catalog c;
  c.creator = "quakes";
  c.creator_version = version;
  c.input_name = run.name;
  c.input_sha256 = input.sha256;
  c.input_bytes = input.bytes;
  c.input_schema = run.schema;
  for (const auto& p : parameters) c.parameters.push_back({p.section, p.key, p.value, p.unit});
  const auto& snaps = run.snapshot_steps;
  const bool have_volume = std::isfinite(run.volume) && run.volume > 0;
  for (const Event& e : det.events) {
    formats::CatalogEvent ce;
    ce.index_minus = static_cast<std::int64_t>(e.index_minus);
    ce.index_plus = static_cast<std::int64_t>(e.index_plus);
    ce.step_minus = run.step.at(e.index_minus);
    ce.step_plus = run.step.at(e.index_plus);
    ce.t_minus = e.t_minus;
    ce.t_plus = e.t_plus;
    ce.strain_minus = e.strain_minus;
    ce.strain_plus = e.strain_plus;
    ce.duration = e.duration;
    ce.duration_strain = e.duration_strain;
    ce.dn_C = e.dn_C;
    ce.drho_EE = e.drho_EE;
    ce.energy_drop = e.energy_drop;
    ce.energy_drop_J = have_volume ? e.energy_drop * run.volume : std::nan("");
    ce.peak_sigma = e.peak_sigma;
    ce.type = e.type;
    // Snapshot steps never decrease (the writer refuses it), so both are binary searches.
    const auto before = std::upper_bound(snaps.begin(), snaps.end(), ce.step_minus);
    if (before != snaps.begin()) {
      ce.snapshot_before = static_cast<std::int64_t>(before - snaps.begin()) - 1;
      ce.snapshot_step_before = snaps[static_cast<std::size_t>(ce.snapshot_before)];
    }
    const auto after = std::lower_bound(snaps.begin(), snaps.end(), ce.step_plus);
    if (after != snaps.end()) {
      ce.snapshot_after = static_cast<std::int64_t>(after - snaps.begin());
      ce.snapshot_step_after = *after;
    }
    ce.window = event_window(ce.snapshot_before, ce.snapshot_after, run.snapshot_windows);
    c.events.push_back(ce);
  }
  return c;
}

std::string catalog_csv(const formats::Catalog& c) {
  using namespace formats;
  static_assert(kCatalogColumnCount == 21, "catalog_csv writes the 21 columns of kCatalogColumns in order");
  std::string out = std::string("# ") + kCatalogSchemaName + " version " + std::to_string(kCatalogSchemaVersion) +
                    " (CSV twin of the HDF5 catalog)\n";
  out += "# creator = " + c.creator + "\n";
  out += "# creator_version = " + c.creator_version + "\n";
  out += "# input_name = " + c.input_name + "\n";
  out += "# input_sha256 = " + c.input_sha256 + "\n";
  out += "# input_bytes = " + std::to_string(c.input_bytes) + "\n";
  out += "# input_schema = " + c.input_schema + "\n";
  out += "# n_events = " + std::to_string(c.events.size()) + "\n";
  for (const auto& p : c.parameters)
    out += "# [" + p.section + "] " + p.key + " = " + p.value + (p.unit.empty() ? "" : " (" + p.unit + ")") + "\n";
  for (std::size_t k = 0; k < kCatalogColumnCount; ++k) out += std::string(k ? "," : "") + kCatalogColumns[k].name;
  out += "\n";
  for (const CatalogEvent& e : c.events) {
    const std::string cells[kCatalogColumnCount] = {
        std::to_string(e.index_minus), std::to_string(e.index_plus), std::to_string(e.step_minus),
        std::to_string(e.step_plus), csv_number(e.t_minus), csv_number(e.t_plus), csv_number(e.strain_minus),
        csv_number(e.strain_plus), csv_number(e.duration), csv_number(e.duration_strain), csv_number(e.dn_C),
        csv_number(e.drho_EE), csv_number(e.energy_drop), csv_number(e.energy_drop_J), csv_number(e.peak_sigma),
        std::to_string(e.type), std::to_string(e.snapshot_before), std::to_string(e.snapshot_after),
        std::to_string(e.snapshot_step_before), std::to_string(e.snapshot_step_after), std::to_string(e.window)};
    for (std::size_t k = 0; k < kCatalogColumnCount; ++k) out += (k ? "," : "") + cells[k];
    out += "\n";
  }
  return out;
}

}  // namespace quakes
