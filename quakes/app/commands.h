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

}  // namespace quakes
