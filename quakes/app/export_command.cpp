// quakes/app/export_command.cpp -- `quakes export RECORD (--event K | --all) [-o DIR]`: the
// particles of events before and after them, for OVITO (io/event_export.h), with export.json
// listing what was written and README.txt. The events and their snapshots are those of
// `quakes catalog` with the same options.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "formats/catalog.h"
#include "formats/record.h"
#include "quakes/analysis/errors.h"
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"
#include "quakes/io/event_export.h"
#include "quakes/io/output.h"

namespace quakes {
namespace {

namespace fs = std::filesystem;

struct Selection {
  std::vector<std::size_t> chosen;
  std::vector<std::pair<std::size_t, std::string>> skipped;  // event, why
};

// --event K: that event, refused when it is out of range or lacks a snapshot on a side;
// --all: every event with snapshots on both sides, the others skipped with the reason.
Selection select_events(const std::string& input, const formats::Catalog& c, const Run& run, const Options& o) {
  const std::size_t n_events = c.events.size();
  auto reason_of = [&](std::size_t k) {
    const formats::CatalogEvent& e = c.events[k];
    const std::string missing =
        missing_snapshot_reason(e.snapshot_before, e.snapshot_after, e.step_minus, e.step_plus, run.snapshot_steps);
    return missing.empty() ? outside_windows_reason(e.snapshot_before, e.snapshot_after, run.snapshot_windows) : missing;
  };
  Selection s;
  if (o.all_events) {
    for (std::size_t k = 0; k < n_events; ++k) {
      const std::string why = reason_of(k);
      if (why.empty()) s.chosen.push_back(k);
      else s.skipped.emplace_back(k, why);
    }
    return s;
  }
  const auto k = static_cast<std::size_t>(o.event);
  if (k >= n_events)
    throw DataError(input + ": event " + std::to_string(k) + " out of range: " +
                    (n_events == 0 ? std::string("no events were detected")
                                   : std::to_string(n_events) + " events were detected (0.." +
                                         std::to_string(n_events - 1) + ")") +
                    " with these detection parameters");
  const std::string why = reason_of(k);
  if (!why.empty()) throw DataError(input + ": event " + std::to_string(k) + " cannot be exported: " + why);
  s.chosen.push_back(k);
  return s;
}

// The output directory, made if it does not exist. A directory made here is removed again
// unless keep() is called (when everything was written), so a failed export leaves nothing.
class OutputDir {
 public:
  explicit OutputDir(fs::path path) : m_path(std::move(path)) {
    std::error_code ec;
    if (fs::exists(m_path, ec) && !fs::is_directory(m_path, ec))
      throw formats::FormatError(m_path.string() + ": exists and is not a directory");
    m_created = !fs::exists(m_path, ec);
    if (m_created && !fs::create_directories(m_path, ec))
      throw formats::FormatError(m_path.string() + ": cannot create the output directory: " + ec.message());
  }
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  ~OutputDir() {
    std::error_code ec;
    if (m_created && fs::is_empty(m_path, ec)) fs::remove(m_path, ec);
  }
  const fs::path& path() const { return m_path; }
  void keep() { m_created = false; }

 private:
  fs::path m_path;
  bool m_created = false;
};

ExportEvent export_event(const formats::CatalogEvent& e, std::size_t k) {
  ExportEvent ev;
  static_cast<formats::CatalogEvent&>(ev) = e;
  ev.index = k;
  return ev;
}

double max_displacement(const EventFrames& f) {
  double m = 0;
  for (std::size_t i = 0; i < f.id.size(); ++i)
    m = std::max(m, std::hypot(f.displacement[3 * i], f.displacement[3 * i + 1], f.displacement[3 * i + 2]));
  return m;
}

// An exported event's row of export.json.
Json event_json(const formats::CatalogEvent& e, std::size_t k, const EventFrames& f, const std::string& stem) {
  Json j;
  j["index"] = k;
  j["type"] = static_cast<int>(e.type);
  j["type_name"] = e.type == 1 ? "I" : "II";
  j["step_minus"] = e.step_minus;
  j["step_plus"] = e.step_plus;
  j["t_minus"] = e.t_minus;
  j["t_plus"] = e.t_plus;
  j["strain_minus"] = e.strain_minus;
  j["strain_plus"] = e.strain_plus;
  j["dn_C"] = e.dn_C;
  j["energy_drop_J"] = e.energy_drop_J;
  j["snapshot_before"] = e.snapshot_before;
  j["snapshot_after"] = e.snapshot_after;
  if (e.window >= 0)
    j["window"] = e.window;
  else
    j["window"] = nullptr;
  j["snapshot_step_before"] = f.before.step;
  j["snapshot_step_after"] = f.after.step;
  j["snapshot_time_before"] = f.before.time;
  j["snapshot_time_after"] = f.after.time;
  j["snapshot_strain_before"] = f.before.strain;
  j["snapshot_strain_after"] = f.after.strain;
  j["n_particles"] = f.id.size();
  j["n_contacts_before"] = f.before.id_a.size();
  j["n_contacts_after"] = f.after.id_a.size();
  j["max_displacement"] = max_displacement(f);
  j["xyz"] = stem + ".xyz";
  j["dump"] = stem + ".dump";
  j["contacts_dump"] = stem + ".contacts.dump";
  return j;
}

// Stages the three files of each chosen event in dir and returns their rows of export.json.
Json stage_events(const std::string& input, const formats::Catalog& c, const std::vector<std::size_t>& chosen,
                  const fs::path& dir, OutputSet& out) {
  const formats::RecordReader reader(input);
  std::map<std::int64_t, formats::Snapshot> cache;  // the snapshots of the last event: its
                                                    // after is often the next one's before
  auto snapshot = [&](std::int64_t k) -> const formats::Snapshot& {
    auto it = cache.find(k);
    if (it != cache.end()) return it->second;
    return cache.emplace(k, reader.snapshot(static_cast<std::size_t>(k))).first->second;
  };
  Json rows = Json::array();
  for (std::size_t k : chosen) {
    const formats::CatalogEvent& e = c.events[k];
    for (auto it = cache.begin(); it != cache.end();)
      it = it->first < e.snapshot_before ? cache.erase(it) : std::next(it);
    EventFrames f;
    try {
      f = build_event_frames(reader.header(), snapshot(e.snapshot_before), snapshot(e.snapshot_after), export_event(e, k));
    } catch (const formats::FormatError& err) {
      throw formats::FormatError(input + ": event " + std::to_string(k) + ": " + err.what());
    } catch (const DataError& err) {
      throw DataError(input + ": event " + std::to_string(k) + ": " + err.what());
    }
    const std::string stem = event_file_stem(k);
    out.stage_text((dir / (stem + ".xyz")).string(), event_extxyz(f));
    out.stage_text((dir / (stem + ".dump")).string(), event_dump(f));
    out.stage_text((dir / (stem + ".contacts.dump")).string(), event_dump_local(f));
    rows.push_back(event_json(e, k, f, stem));
  }
  return rows;
}

void report_skipped(const Selection& s, std::size_t n_events) {
  if (s.skipped.empty()) return;
  std::string line = "quakes export: skipped " + std::to_string(s.skipped.size()) + " of " + std::to_string(n_events) +
                     " events without snapshots on both sides or outside the event windows:";
  for (std::size_t i = 0; i < s.skipped.size(); ++i)
    line += (i ? "; " : " ") + std::string("event ") + std::to_string(s.skipped[i].first) + " (" + s.skipped[i].second + ")";
  std::fprintf(stderr, "%s\n", line.c_str());
}

}  // namespace

void cmd_export(const Options& o) {
  const std::string& input = o.inputs[0];
  const Analysis a = analyse(input, o, true);
  const formats::Catalog c = catalog_of(a, o);
  const std::size_t n_events = c.events.size();
  const Selection s = select_events(input, c, a.run, o);
  OutputDir dir(o.output.empty() ? fs::path(fs::path(input).stem().string() + "_export") : fs::path(o.output));

  Json j = json_input(a);
  j["units"] = "SI (m, m/s, s, N, J)";
  j["box_x"] = a.run.box_x;
  j["box_y"] = a.run.box_y;
  j["n_events"] = n_events;
  j["n_exported"] = s.chosen.size();
  j["n_skipped"] = s.skipped.size();
  {
    std::set<std::int64_t> ids(a.run.snapshot_windows.begin(), a.run.snapshot_windows.end());
    ids.erase(-1);
    j["n_event_windows"] = ids.size();
  }
  j["selection"] = o.all_events ? std::string("all") : "event " + std::to_string(o.event);
  {
    OutputSet out;
    j["events"] = stage_events(input, c, s.chosen, dir.path(), out);
    Json skipped = Json::array();
    for (const auto& [k, why] : s.skipped) skipped.push_back(Json{{"index", k}, {"reason", why}});
    j["skipped"] = std::move(skipped);
    j["parameters"] = json_parameters(parameters_of(o, a, true, o.det));
    out.add_text((dir.path() / "export.json").string(), json_text(j) + "\n");
    out.add_text((dir.path() / "README.txt").string(), export_readme());
    out.commit();
  }
  dir.keep();
  report_skipped(s, n_events);
  std::printf("%s: %zu of %zu events exported -> %s\n", a.run.name.c_str(), s.chosen.size(), n_events,
              dir.path().string().c_str());
}

}  // namespace quakes
