#include "quakes/app/analysis.h"

#include <algorithm>
#include <cmath>

#include "quakes/io/sha256.h"

namespace quakes {

namespace {

Analysis analyse_unnamed(const std::string& path, const Options& o, bool with_events) {
  Analysis a;
  a.run = read_run(path);
  a.id.sha256 = sha256_file(path, &a.id.bytes);
  const Run& r = a.run;
  a.inc = compute_increments(r.strain, r.n_C, r.rho_EE, o.inc);
  if (with_events) {
    const IncrementParams di = detection_increments(r, o);
    a.det = detect_events(r.time, r.strain, r.n_C, r.rho_EE, di, o.det);
    a.rel = detect_releases(r.strain, r.n_C, r.rho_EE, di, o.det, a.det, o.reg.release_type_sigma);
  }
  a.mean_mu = mean(r.mean_mu);
  a.steady = steady_state(r.strain, r.n_C, r.rho_EE, r.shear_stress, o.steady);
  a.qs = quasi_static(r.inertia_number, o.steady);
  a.kinetic = kinetic_ratio(r.rho_K, r.rho_EE);
  for (double v : r.inertia_number) {
    if (std::isfinite(v)) a.max_inertia = std::max(a.max_inertia, v);
    else ++a.n_inertia_inf;
  }
  return a;
}

}  // namespace

// The increments the detection reads: detect.dt_q (0: increments.dt_q), at least one sample.
IncrementParams detection_increments(const Run& r, const Options& o) {
  IncrementParams di = o.inc;
  if (o.det.dt_q > 0) {
    const double step = r.strain.size() > 1 ? strain_sampling(r.strain).step : o.det.dt_q;
    di.dt_q = std::max(o.det.dt_q, step);
  }
  return di;
}

DataError naming(const std::string& path, const DataError& e) {
  const std::string what = e.what();
  return DataError(what.rfind(path + ":", 0) == 0 ? what : path + ": " + what);
}

Analysis analyse(const std::string& path, const Options& o, bool with_events) {
  try {
    return analyse_unnamed(path, o, with_events);
  } catch (const DataError& e) {
    throw naming(path, e);
  }
}

double frac_below(const std::vector<double>& x, double level) {
  if (x.empty()) return 0.0;
  std::size_t n = 0;
  for (double v : x) n += v < level;
  return static_cast<double>(n) / static_cast<double>(x.size());
}

RegimeResult regime_of(const Analysis& a, const Options& o) {
  RegimeInput in;
  in.frac_below = a.inc.frac_below;
  in.cdf_ci_low = a.inc.ci_low;
  in.cdf_ci_high = a.inc.ci_high;
  in.n_type1 = a.det.n_type1;
  in.n_type2 = a.det.n_type2;
  in.n_release1 = a.rel.n_type1_without_event;
  in.n_release2 = a.rel.n_type2_without_event;
  in.mean_mu = a.mean_mu;
  in.strain_span = a.run.strain.back() - a.run.strain.front();
  in.mean_nC = a.inc.mean_nC;
  return classify_regime(in, o.reg);
}

}  // namespace quakes
