// quakes/analysis/diagram.h -- many runs grouped into the points of a state diagram: one
// point per (packing fraction, contact model, friction control value), its seeds combined.
//
// A run's packing fraction is grouped on 4 decimals (grid_phi), its control value (the
// slipperiness Sl for model sh, mu0 for ch, 0 for frictionless) and its wall speed U exactly:
// runs at another wall speed are another point, even at the same Sl. Per point: the mean
// over seeds of each number and its standard error sd / sqrt(n), sd the sample standard
// deviation (n - 1); NaN for a single seed (no spread to estimate). A NaN in one seed makes
// the mean and error of that number NaN. Event counts are summed and averaged; the regime is
// the one most seeds have, with the number of seeds that have it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace quakes {

// The numbers of one run (one record) that the diagram combines.
struct RunPoint {
  std::string file;                  // the record, for messages
  double phi = 0;                    // packing fraction (/parameters/derived/phi)
  std::string model;                 // contact model: ch | sh | frictionless
  std::string control_name;          // "Sl", "mu0" or "none"
  double control = 0;                // its value (0 for none)
  double wall_speed = 0;             // m/s, protocol.wall_speed
  std::uint64_t seed = 0;            // protocol.seed
  double mean_nC = 0;                // steady final-window mean of n_C
  double mean_rhoEE = 0;             // ... of rho_EE (Pa)
  double corr = 0;                   // C(drho_EE, dn_C)
  double cdf0 = 0;                   // CDF of drho_EE/mean at 0
  double frac_below = 0;             // fraction of drho_EE/mean below -0.1
  std::size_t n_type1 = 0, n_type2 = 0;  // n_C-jump events by type
  std::string regime;                // regime_name of the run's label
  bool steady = false;               // steady-state flag
  bool quasi_static = false;         // quasi-static flag
  double strain_span = 0;            // strain covered by the shear stage
};

// A mean over seeds and its standard error (NaN for one seed).
struct MeanSe {
  double mean = 0, se = 0;
};

// One point of the diagram: the runs of one (grid_phi, model, control, wall speed) combined.
struct GridPoint {
  double phi = 0;       // grid_phi of its runs
  double phi_mean = 0;  // mean of the runs' unrounded phi
  std::string model, control_name;
  double control = 0;
  double wall_speed = 0;  // m/s
  std::size_t n_seeds = 0;
  MeanSe nC, rhoEE, corr, cdf0, frac_below;
  std::size_t n_type1_total = 0, n_type2_total = 0;
  double n_type1_mean = 0, n_type2_mean = 0;
  std::string regime;             // the majority regime
  std::size_t regime_agree = 0;   // seeds with that regime
  std::size_t n_steady = 0, n_quasi_static = 0;
  double strain_span_mean = 0, strain_span_min = 0;
  std::vector<std::uint64_t> seeds;  // ascending
};

// phi rounded to 4 decimals: the grid coordinate that groups runs.
double grid_phi(double phi);

// Mean and standard error of x (at least one value).
MeanSe mean_se(std::span<const double> x);

// The most frequent of names (at least one) and how often it occurs; a tie goes to the name
// that sorts first.
std::pair<std::string, std::size_t> majority(const std::vector<std::string>& names);

// Groups runs into grid points, sorted by model, phi, control value and wall speed. Throws InputError
// naming both files when two runs of one point have the same seed.
std::vector<GridPoint> group_runs(const std::vector<RunPoint>& runs);

}  // namespace quakes
