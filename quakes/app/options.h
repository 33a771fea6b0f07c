// quakes/app/options.h -- the command line of `quakes`: a subcommand, its inputs, output
// paths and the parameters of the analyses it runs (each with its default, see README).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "quakes/analysis/detect.h"
#include "quakes/analysis/increments.h"
#include "quakes/analysis/regime.h"
#include "quakes/analysis/spectrum.h"
#include "quakes/analysis/steady.h"
#include "quakes/analysis/stats.h"

namespace quakes {

struct Options {
  std::string command;              // increments | detect | regime | spectrum | stats | catalog | summary | export | diagram
  std::vector<std::string> inputs;  // run records
  std::string output;               // -o; empty = stdout (catalog: required; export: a directory)
  std::string series_out, cdf_out;  // increments --series, --cdf
  std::string csv_out;              // catalog --csv (default: output with .csv)
  bool json = false;                // summary --json
  bool from_summaries = false;      // diagram --summaries: inputs are summary JSON files
  std::int64_t event = -1;          // export --event (-1: not given)
  bool all_events = false;          // export --all
  bool help = false;
  std::string help_text;
  IncrementParams inc;
  DetectParams det;
  RegimeParams reg;
  SteadyParams steady;
  SpectrumParams spec;
  StatsParams stats;
};

// Throws InputError for unknown subcommands, unknown options and malformed or
// out-of-range values.
Options parse_command_line(int argc, char** argv);

}  // namespace quakes
