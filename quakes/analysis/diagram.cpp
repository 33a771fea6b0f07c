#include "quakes/analysis/diagram.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/series.h"

namespace quakes {

double grid_phi(double phi) { return static_cast<double>(std::llround(phi * 1e4)) / 1e4; }

MeanSe mean_se(std::span<const double> x) {
  MeanSe m;
  m.mean = mean(x);
  // se^2 = sd^2 / n, sd^2 = variance() n / (n - 1) the sample variance (variance() divides by n).
  const double n = static_cast<double>(x.size());
  m.se = x.size() < 2 ? std::numeric_limits<double>::quiet_NaN() : std::sqrt(variance(x) / (n - 1));
  return m;
}

std::pair<std::string, std::size_t> majority(const std::vector<std::string>& names) {
  std::map<std::string, std::size_t> count;  // sorted by name
  for (const std::string& s : names) ++count[s];
  std::pair<std::string, std::size_t> best{"", 0};
  // Strictly more only: of names with equal counts the first in sort order (the map's) wins.
  for (const auto& [name, n] : count)
    if (n > best.second) best = {name, n};
  return best;
}

namespace {

std::string point_text(const RunPoint& r) {
  return "phi " + exact_text(grid_phi(r.phi)) + ", model " + r.model + ", " + r.control_name + " " +
         exact_text(r.control) + ", U " + exact_text(r.wall_speed) + " m/s";
}

// The mean and error over runs of one number of theirs.
MeanSe over(const std::vector<const RunPoint*>& runs, double RunPoint::*field) {
  std::vector<double> x;
  for (const RunPoint* r : runs) x.push_back(r->*field);
  return mean_se(x);
}

GridPoint combine(std::vector<const RunPoint*> runs) {
  std::sort(runs.begin(), runs.end(), [](const RunPoint* a, const RunPoint* b) { return a->seed < b->seed; });
  for (std::size_t k = 1; k < runs.size(); ++k)
    if (runs[k]->seed == runs[k - 1]->seed)
      throw InputError(runs[k - 1]->file + " and " + runs[k]->file + " are the same grid point (" +
                       point_text(*runs[k]) + ") with the same seed " + std::to_string(runs[k]->seed));
  const RunPoint& first = *runs.front();
  GridPoint g;
  g.phi = grid_phi(first.phi);
  g.model = first.model;
  g.control_name = first.control_name;
  g.control = first.control;
  g.wall_speed = first.wall_speed;
  g.n_seeds = runs.size();
  g.phi_mean = over(runs, &RunPoint::phi).mean;
  g.nC = over(runs, &RunPoint::mean_nC);
  g.rhoEE = over(runs, &RunPoint::mean_rhoEE);
  g.corr = over(runs, &RunPoint::corr);
  g.cdf0 = over(runs, &RunPoint::cdf0);
  g.frac_below = over(runs, &RunPoint::frac_below);
  g.strain_span_mean = over(runs, &RunPoint::strain_span).mean;
  g.strain_span_min = first.strain_span;
  std::vector<std::string> regimes;
  for (const RunPoint* r : runs) {
    g.n_type1_total += r->n_type1;
    g.n_type2_total += r->n_type2;
    g.n_steady += r->steady;
    g.n_quasi_static += r->quasi_static;
    g.strain_span_min = std::min(g.strain_span_min, r->strain_span);
    g.seeds.push_back(r->seed);
    regimes.push_back(r->regime);
  }
  g.n_type1_mean = static_cast<double>(g.n_type1_total) / static_cast<double>(g.n_seeds);
  g.n_type2_mean = static_cast<double>(g.n_type2_total) / static_cast<double>(g.n_seeds);
  std::tie(g.regime, g.regime_agree) = majority(regimes);
  return g;
}

}  // namespace

std::vector<GridPoint> group_runs(const std::vector<RunPoint>& runs) {
  // Ordered by model, then phi, then control value, then wall speed: the rows' order.
  using Key = std::tuple<std::string, double, double, double>;
  std::map<Key, std::vector<const RunPoint*>> groups;
  for (const RunPoint& r : runs) {
    if (!std::isfinite(r.phi) || !std::isfinite(r.control))
      throw InputError(r.file + ": phi (" + exact_text(r.phi) + ") and " + r.control_name + " (" +
                       exact_text(r.control) + ") must be finite");
    groups[Key{r.model, grid_phi(r.phi), r.control, r.wall_speed}].push_back(&r);
  }
  std::vector<GridPoint> out;
  for (const auto& [key, members] : groups) out.push_back(combine(members));
  return out;
}

}  // namespace quakes
