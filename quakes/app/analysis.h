// quakes/app/analysis.h -- what the subcommands share: the analysis of one record (its
// increments, events, steady state and the regime label), and the writers of their outputs.
// Each command's own formatting stays in its file (commands.cpp, diagram_command.cpp).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "quakes/analysis/detect.h"
#include "quakes/analysis/errors.h"
#include "quakes/analysis/increments.h"
#include "quakes/analysis/regime.h"
#include "quakes/analysis/series.h"
#include "quakes/analysis/steady.h"
#include "quakes/app/options.h"
#include "quakes/io/catalog_export.h"
#include "quakes/io/output.h"
#include "quakes/io/run.h"

namespace quakes {

// Everything the per-run commands share: the run, its identity, increments and events.
struct Analysis {
  Run run;
  InputIdentity id;
  IncrementResult inc;
  DetectResult det;
  double mean_mu = 0;
  double max_inertia = 0;        // largest finite inertia number
  std::size_t n_inertia_inf = 0; // samples with P <= 0
  SteadyResult steady;
  QuasiStatic qs;
  ReleaseResult rel;
};

// Reads the record at path and analyses it with o's parameters; with_events adds the event
// detection and the energy releases.
// A DataError from the analysis of the record at path names that record.
Analysis analyse(const std::string& path, const Options& o, bool with_events);
// e's message prefixed with "path: " (unless it starts so already).
DataError naming(const std::string& path, const DataError& e);

// The regime label of an analysis made with events.
RegimeResult regime_of(const Analysis& a, const Options& o);

// Fraction of x below level (0 for an empty x).
double frac_below(const std::vector<double>& x, double level);

void append(std::vector<ParamEntry>& to, const std::vector<ParamEntry>& from);

// The parameters of an output's options: the increments', then the given sections' (o.det,
// o.reg, ...), in that order.
template <class... Sections>
std::vector<ParamEntry> option_parameters(const Options& o, const Sections&... s) {
  std::vector<ParamEntry> ps = o.inc.entries();
  (append(ps, s.entries()), ...);
  return ps;
}

// "# [section] key = value (unit)" lines, one per parameter: the head of the CSV outputs.
std::string csv_parameter_lines(const std::vector<ParamEntry>& ps);

// Writes text to the -o file (atomically, with the rest of extra's files) or to stdout.
void emit(const Options& o, const std::string& text, OutputSet* extra = nullptr);

// Commands defined outside commands.cpp, called by run_command.
void cmd_diagram(const Options& o);

}  // namespace quakes
