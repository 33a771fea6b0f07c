// quakes/app/commands.h -- the subcommands of `quakes`: read the run, call the analyses,
// format and write the results. No analysis happens here.
#pragma once

#include <string>

#include "quakes/app/options.h"

namespace quakes {

// Runs o.command; results go to o.output (or stdout). Throws InputError, DataError or
// formats::FormatError; nothing is written unless everything succeeded.
void run_command(const Options& o);

// Toolkit version stored in every output: project version + git describe.
std::string toolkit_version();

// The subcommands that run_command dispatches to, one file each (<name>_command.cpp).
void cmd_increments(const Options& o);
void cmd_detect(const Options& o);
void cmd_catalog(const Options& o);
void cmd_regime(const Options& o);
void cmd_spectrum(const Options& o);
void cmd_stats(const Options& o);
void cmd_summary(const Options& o);
void cmd_export(const Options& o);
void cmd_diagram(const Options& o);

}  // namespace quakes
