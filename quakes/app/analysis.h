// quakes/app/analysis.h -- what the subcommands share: the analysis of one record (its
// increments, events, steady state and the regime label). What their outputs share is in
// report.h; each command's own formatting stays in its file (<name>_command.cpp).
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
  KineticRatio kinetic;  // rho_K / rho_EE over the shear samples
  ReleaseResult rel;
};

// Reads the record at path and analyses it with o's parameters; with_events adds the event
// detection and the energy releases.
// The increment parameters of the event detection: o.inc with detect.dt_q (when > 0) as the
// interval, at least one sample of r.
IncrementParams detection_increments(const Run& r, const Options& o);
// A DataError from the analysis of the record at path names that record.
Analysis analyse(const std::string& path, const Options& o, bool with_events);
// e's message prefixed with "path: " (unless it starts so already).
DataError naming(const std::string& path, const DataError& e);

// The regime label of an analysis made with events.
RegimeResult regime_of(const Analysis& a, const Options& o);

// Fraction of x below level (0 for an empty x).
double frac_below(const std::vector<double>& x, double level);

}  // namespace quakes
