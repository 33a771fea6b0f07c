// quakes/app/spectrum_command.cpp -- `quakes spectrum RECORD`: one-sided Welch PSDs
// (analysis/spectrum.h) of n_C, rho_EE and the shear stress, per Hz and per unit strain, as CSV.
#include <string>
#include <vector>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/series.h"
#include "quakes/analysis/spectrum.h"
#include "quakes/app/analysis.h"
#include "quakes/app/commands.h"
#include "quakes/app/report.h"
#include "quakes/io/catalog_export.h"
#include "quakes/io/output.h"
#include "quakes/io/run.h"
#include "quakes/io/sha256.h"

namespace quakes {
namespace {

double median_step(const std::vector<double>& t) {
  std::vector<double> d;
  for (std::size_t i = 0; i + 1 < t.size(); ++i) d.push_back(t[i + 1] - t[i]);
  return median(d);
}

struct Column {
  const char* name;
  const char* unit;
  const std::vector<double>* x;
};

// The spectra of the three columns, per second and per unit strain.
struct Spectra {
  Psd per_s[3], per_strain[3];
};

std::vector<ParamEntry> spectrum_parameters(const Options& o, const Run& run, double dt, double dgamma,
                                            const Column (&cols)[3], const Spectra& p) {
  std::vector<ParamEntry> ps = o.spec.entries();
  ps.push_back({"derived", "n_shear_samples", std::to_string(run.strain.size()), "1", "samples analysed"});
  ps.push_back({"derived", "sample_dt", exact_text(dt), "s", "time between samples"});
  ps.push_back({"derived", "sample_dstrain", exact_text(dgamma), "1", "strain between samples"});
  ps.push_back({"derived", "segment_length", std::to_string(p.per_s[0].segment_length), "1", "samples per segment"});
  ps.push_back({"derived", "n_segments", std::to_string(p.per_s[0].n_segments), "1", "segments averaged"});
  for (int k = 0; k < 3; ++k) {
    const Psd& s = p.per_s[k];
    const std::string unit = std::string(cols[k].unit) + "^2";
    ps.push_back({"derived", std::string("variance_") + cols[k].name, exact_text(s.variance), unit,
                  "variance of the detrended series"});
    ps.push_back({"derived", std::string("segment_variance_") + cols[k].name, exact_text(s.segment_variance), unit,
                  "mean over segments of the detrended segment's variance"});
    ps.push_back({"derived", std::string("integral_") + cols[k].name, exact_text(s.integral), unit,
                  "sum of S df (Parseval: the window-weighted segment variance)"});
  }
  return ps;
}

std::string spectrum_table(const Column (&cols)[3], const Spectra& p) {
  std::string s = "f_Hz,f_per_strain";
  for (const auto& c : cols) {
    s.append(",S_").append(c.name).append("_per_Hz");
    s.append(",S_").append(c.name).append("_per_strain");
  }
  s += "\n";
  for (std::size_t i = 0; i < p.per_s[0].f.size(); ++i) {
    s += csv_number(p.per_s[0].f[i]) + "," + csv_number(p.per_strain[0].f[i]);
    for (int k = 0; k < 3; ++k) {
      s.append(",").append(csv_number(p.per_s[k].S[i]));
      s.append(",").append(csv_number(p.per_strain[k].S[i]));
    }
    s += "\n";
  }
  return s;
}

void spectrum_of(const Options& o) {
  const Run run = read_run(o.inputs[0]);
  InputIdentity id;
  id.sha256 = sha256_file(o.inputs[0], &id.bytes);
  const double dgamma = strain_sampling(run.strain).step;
  const double dt = median_step(run.time);
  if (!(dt > 0)) throw DataError(o.inputs[0] + ": shear-stage sample times do not increase");
  const Column cols[3] = {{"n_C", "1", &run.n_C}, {"rho_EE", "Pa", &run.rho_EE}, {"shear_stress", "Pa", &run.shear_stress}};
  Spectra p;
  for (int k = 0; k < 3; ++k) {
    p.per_s[k] = welch_psd(*cols[k].x, dt, o.spec);
    p.per_strain[k] = welch_psd(*cols[k].x, dgamma, o.spec);
  }
  const std::vector<ParamEntry> ps = spectrum_parameters(o, run, dt, dgamma, cols, p);
  const std::string head = "# quakes spectrum of " + run.name + " (sha256 " + id.sha256 + "), toolkit " +
                           toolkit_version() +
                           "\n# one-sided Welch PSD; S_per_Hz integrates over f_Hz, S_per_strain over f_per_strain, to the "
                           "variance\n" +
                           csv_parameter_lines(ps);
  emit(o, head + spectrum_table(cols, p));
}

}  // namespace

// The spectrum reads the record itself (not through analyse), so it names the record in
// its data errors here.
void cmd_spectrum(const Options& o) {
  try {
    spectrum_of(o);
  } catch (const DataError& e) {
    throw naming(o.inputs[0], e);
  }
}

}  // namespace quakes
