#include "quakes/app/commands.h"

#include "quakes/analysis/errors.h"

#include "code_version.h"

namespace quakes {

std::string toolkit_version() { return CODE_VERSION; }

void run_command(const Options& o) {
  if (o.command == "increments") cmd_increments(o);
  else if (o.command == "detect") cmd_detect(o);
  else if (o.command == "regime") cmd_regime(o);
  else if (o.command == "spectrum") cmd_spectrum(o);
  else if (o.command == "stats") cmd_stats(o);
  else if (o.command == "catalog") cmd_catalog(o);
  else if (o.command == "summary") cmd_summary(o);
  else if (o.command == "export") cmd_export(o);
  else if (o.command == "diagram") cmd_diagram(o);
  else throw InputError("unknown command '" + o.command + "'");
}

}  // namespace quakes
