// quakes/io/run.h -- one run record read through formats::RecordReader into the plain shear-
// stage series the analysis works on. The only place in quakes/ that sees a record.
//
// Only samples of the shear stage are kept (/observables/stage == 3, SPEC section 3 step 4):
// the preparation stages have no strain clock. The box volume X0 Y0 Z0 (for energies in J)
// uses Z0 from /parameters/derived/z0, or the mean top-wall height of the shear stage if the
// record has no such parameter. The record's /parameters/<section> attributes (the run's
// options and derived numbers) are kept as stored text.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "formats/schema.h"

namespace quakes {

inline constexpr std::int32_t kShearStage = formats::kStageShear;

// One attribute of /parameters/<section>, as the record stores it.
struct RunParameter {
  std::string section, key, value, unit;
};

struct Run {
  std::string path;
  std::string name;    // file name without directory
  std::string schema;  // "shearsim-record/1"
  std::size_t n_samples_total = 0;  // all stages
  std::vector<std::int64_t> step;   // global step of each shear sample
  std::vector<double> time, strain, n_C, rho_EE, shear_stress, inertia_number, mean_mu, frac_sliding;
  std::vector<double> rho_K;  // kinetic energy density (Pa)
  std::vector<std::int64_t> snapshot_steps;  // every snapshot of the record, in order
  std::vector<std::int64_t> snapshot_windows;  // their event windows (-1: periodic)
  double box_x = 0, box_y = 0, z0 = 0;       // m
  double volume = 0;                         // m^3
  std::string z0_source;                     // "parameters/derived/z0" or "mean top_wall_z"
  std::vector<RunParameter> parameters;      // every /parameters/<section> attribute
};

// Throws formats::FormatError for file and schema problems (missing, truncated, wrong
// schema, missing dataset) and quakes::DataError when the shear stage is missing or a series
// holds NaN (the inertia number may be +inf where the normal stress is not positive).
Run read_run(const std::string& path);

// The stored text of /parameters/<section>/<key>, or nullptr when the record has none.
const std::string* find_parameter(const Run& r, const std::string& section, const std::string& key);
// The same, required: throws DataError naming the file and the missing key.
const std::string& require_parameter(const Run& r, const std::string& section, const std::string& key);
// A required parameter that must be a finite number: throws DataError naming the file, the
// key and the text otherwise.
double parameter_number(const Run& r, const std::string& section, const std::string& key);

}  // namespace quakes
