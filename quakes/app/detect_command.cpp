// quakes/app/detect_command.cpp -- `quakes detect RECORD`: the event table, the CSV twin of
// the catalog that `quakes catalog` writes with the same options.
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"
#include "quakes/io/catalog_export.h"

namespace quakes {

void cmd_detect(const Options& o) {
  const Analysis a = analyse(o.inputs[0], o, true);
  emit(o, catalog_csv(catalog_of(a, o)));
}

}  // namespace quakes
