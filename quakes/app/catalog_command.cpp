// quakes/app/catalog_command.cpp -- `quakes catalog RECORD -o FILE.h5`: the HDF5 event catalog
// (formats/catalog.h) and its CSV twin (--csv, default FILE.csv), written together or not at all.
#include <cstdio>
#include <filesystem>
#include <string>

#include "formats/catalog.h"
#include "quakes/analysis/errors.h"
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"
#include "quakes/io/catalog_export.h"
#include "quakes/io/output.h"

namespace quakes {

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

}  // namespace quakes
