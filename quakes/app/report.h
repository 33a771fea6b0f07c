// quakes/app/report.h -- what the outputs of several subcommands share: the parameter lists
// behind every output, the event catalog (detect, catalog, export), the JSON blocks common to
// several JSON outputs, and writing an output to its file or stdout. Each command's own
// formatting stays in its file (<name>_command.cpp).
#pragma once

#include <string>
#include <vector>

#include "formats/catalog.h"
#include "quakes/analysis/series.h"
#include "quakes/app/analysis.h"
#include "quakes/app/options.h"
#include "quakes/io/json.h"
#include "quakes/io/output.h"

namespace quakes {

void append(std::vector<ParamEntry>& to, const std::vector<ParamEntry>& from);

// The parameters of an output's options: the increments', then the given sections' (o.det,
// o.reg, ...), in that order.
template <class... Sections>
std::vector<ParamEntry> option_parameters(const Options& o, const Sections&... s) {
  std::vector<ParamEntry> ps = o.inc.entries();
  (append(ps, s.entries()), ...);
  return ps;
}

// The numbers the run decided (section "derived"): shear samples, strain range and step, lag,
// volume and, with_detection, the detection's median, noise scale, threshold and counts.
std::vector<ParamEntry> derived_entries(const Analysis& a, bool with_detection);

// Every parameter behind an output: option_parameters, then derived_entries.
template <class... Sections>
std::vector<ParamEntry> parameters_of(const Options& o, const Analysis& a, bool with_detection, const Sections&... s) {
  std::vector<ParamEntry> ps = option_parameters(o, s...);
  append(ps, derived_entries(a, with_detection));
  return ps;
}

// The event catalog of an analysis made with events. Its parameters: the increments',
// detection's and steady state's options, the derived numbers and the steady-state findings.
formats::Catalog catalog_of(const Analysis& a, const Options& o);

// "# [section] key = value (unit)" lines, one per parameter: the head of the CSV outputs.
std::string csv_parameter_lines(const std::vector<ParamEntry>& ps);

// The head of every per-run JSON output: input, input_sha256, input_bytes, toolkit_version.
Json json_input(const Analysis& a);
// The counts of the energy releases (regime, summary).
Json json_releases(const Analysis& a);
// {section: {key: value}}, sections in their first order; a value is a number or boolean
// when its text is one, else a string.
Json json_parameters(const std::vector<ParamEntry>& ps);

// Writes text to the -o file (atomically, with the rest of extra's files) or to stdout.
void emit(const Options& o, const std::string& text, OutputSet* extra = nullptr);

}  // namespace quakes
