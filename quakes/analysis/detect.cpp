#include "quakes/analysis/detect.h"

#include <algorithm>
#include <cmath>

#include "quakes/analysis/errors.h"

namespace quakes {

void DetectParams::validate() const {
  if (!(std::isfinite(dt_q) && dt_q >= 0))
    throw InputError("detect.dt_q must be >= 0 (got " + exact_text(dt_q) + ")");
  if (!(std::isfinite(threshold) && threshold > 0))
    throw InputError("detect.threshold must be > 0 (got " + exact_text(threshold) + ")");
  if (!(std::isfinite(merge_gap) && merge_gap >= 0))
    throw InputError("detect.merge_gap must be >= 0 (got " + exact_text(merge_gap) + ")");
  if (!(std::isfinite(min_jump) && min_jump >= 0))
    throw InputError("detect.min_jump must be >= 0 (got " + exact_text(min_jump) + ")");
  if (!(std::isfinite(pair_tolerance) && pair_tolerance >= 0))
    throw InputError("detect.pair_tolerance must be >= 0 (got " + exact_text(pair_tolerance) + ")");
  if (!(pair_min_share > 0 && pair_min_share <= 1))
    throw InputError("detect.pair_min_share must be in (0, 1] (got " + exact_text(pair_min_share) + ")");
  if (pair_window_cap < 1)
    throw InputError("detect.pair_window_cap must be >= 1 (got " + std::to_string(pair_window_cap) + ")");
}

namespace {

struct Run {
  std::size_t a, b;  // first and last flagged increment
  int sign;
};

// Where a run's change lies: where all its increments overlap, [b, a + L], for a run shorter
// than L; otherwise (a change slower than dt_q) their union, [a, b + L].
void run_window(const Run& run, std::size_t L, std::size_t& lo, std::size_t& hi) {
  if (run.b - run.a < L) {
    lo = run.b;
    hi = run.a + L;
  } else {
    lo = run.a;
    hi = run.b + L;
  }
}

// The increments dn_C over L samples less their median (into dev), and their noise scale.
std::vector<double> centred_increments(std::span<const double> n_C, std::size_t L, DetectResult& r) {
  const std::size_t m = n_C.size() - L;
  std::vector<double> dev(m);
  for (std::size_t i = 0; i < m; ++i) dev[i] = n_C[i + L] - n_C[i];
  r.median_dn = median(dev);
  std::vector<double> absdev(m);
  for (std::size_t i = 0; i < m; ++i) {
    dev[i] -= r.median_dn;
    absdev[i] = std::abs(dev[i]);
  }
  r.sigma = 1.4826 * median(absdev);
  r.sigma_source = "mad";
  if (r.sigma == 0) {
    r.sigma = std::sqrt(variance(dev) + mean(dev) * mean(dev));
    r.sigma_source = r.sigma > 0 ? "std" : "none";
  }
  return dev;
}

// Runs of same-sign increments past the threshold, merged across short gaps.
std::vector<Run> flagged_runs(const std::vector<double>& dev, std::size_t L, DetectResult& r) {
  std::vector<Run> runs;
  for (std::size_t i = 0; i < dev.size(); ++i) {
    if (!(std::abs(dev[i]) > r.threshold_abs)) continue;
    ++r.n_flagged;
    const int s = dev[i] > 0 ? 1 : -1;
    // Same sign and contiguous, or closer than the merge gap, or still within one interval
    // of the run's first increment (noise splitting the plateau of a jump near threshold).
    if (!runs.empty() && runs.back().sign == s &&
        (i - runs.back().b - 1 < std::max<std::size_t>(r.merge_gap_samples, 1) || i - runs.back().a < L))
      runs.back().b = i;
    else
      runs.push_back({i, i, s});
  }
  return runs;
}

// The samples t- < t+ of a run's jump within [lo, hi].
void bracket_jump(std::span<const double> n_C, const Run& run, std::size_t lo, std::size_t hi, double sigma,
                  const DetectParams& p, std::size_t& best_p, std::size_t& best_q) {
  // Best pair p < q in [lo, hi]: for each q, the p before it with the smallest s n_C(p)
  // (the latest one among equals, for the shortest pair).
  const double s = run.sign;
  std::size_t cur_p = lo;
  best_p = lo;
  best_q = lo + 1;
  double best = -INFINITY;
  for (std::size_t q = lo + 1; q <= hi; ++q) {
    if (s * n_C[q - 1] <= s * n_C[cur_p]) cur_p = q - 1;
    const double rise = s * (n_C[q] - n_C[cur_p]);
    if (rise > best) {
      best = rise;
      best_p = cur_p;
      best_q = q;
    }
  }
  // The widest-rising pair reaches out to noise extremes at the window's edges (each a
  // couple of noise scales off); the shortest pair that rises to within pair_tolerance
  // noise scales of it brackets the jump itself. (Skipped for windows so long that the
  // O(window x duration) search would be slow.)
  if (!(sigma > 0 && hi - lo <= static_cast<std::size_t>(p.pair_window_cap))) return;
  // ... but never less than a share of it, so that a jump near the threshold keeps its size.
  const double target = std::max(best - p.pair_tolerance * sigma, p.pair_min_share * best);
  for (std::size_t d = 1; d <= best_q - best_p; ++d)
    for (std::size_t q0 = lo; q0 + d <= hi; ++q0)
      if (s * (n_C[q0 + d] - n_C[q0]) >= target) {
        best_p = q0;
        best_q = q0 + d;
        return;
      }
}

}  // namespace

DetectResult detect_events(std::span<const double> time, std::span<const double> strain,
                           std::span<const double> n_C, std::span<const double> rho_EE,
                           const IncrementParams& inc, const DetectParams& p) {
  inc.validate();
  p.validate();
  require_finite(strain, "strain");
  require_length(time, strain.size(), "time");
  require_length(n_C, strain.size(), "n_C");
  require_length(rho_EE, strain.size(), "rho_EE");
  require_finite(time, "time");
  require_finite(n_C, "n_C");
  require_finite(rho_EE, "rho_EE");
  const StrainSampling sampling = strain_sampling(strain);
  DetectResult r;
  r.lag = lag_for(strain, inc.dt_q, inc.min_lags);
  r.merge_gap_samples = static_cast<std::size_t>(std::llround(p.merge_gap / sampling.step));
  const std::size_t L = r.lag;
  const std::vector<double> dev = centred_increments(n_C, L, r);
  r.threshold_abs = std::max(p.threshold * r.sigma, p.min_jump);
  if (r.threshold_abs == 0) return r;

  for (const Run& run : flagged_runs(dev, L, r)) {
    std::size_t lo, hi, best_p, best_q;
    run_window(run, L, lo, hi);
    bracket_jump(n_C, run, lo, hi, r.sigma, p, best_p, best_q);
    Event e;
    e.index_minus = best_p;
    e.index_plus = best_q;
    e.t_minus = time[best_p];
    e.t_plus = time[best_q];
    e.strain_minus = strain[best_p];
    e.strain_plus = strain[best_q];
    e.duration = e.t_plus - e.t_minus;
    e.duration_strain = e.strain_plus - e.strain_minus;
    e.dn_C = n_C[best_q] - n_C[best_p];
    e.drho_EE = rho_EE[best_q] - rho_EE[best_p];
    e.energy_drop = -e.drho_EE;
    for (std::size_t i = run.a; i <= run.b; ++i) e.peak_sigma = std::max(e.peak_sigma, std::abs(dev[i]));
    e.peak_sigma = r.sigma > 0 ? e.peak_sigma / r.sigma : std::nan("");
    e.type = run.sign > 0 ? 1 : 2;
    (e.type == 1 ? r.n_type1 : r.n_type2) += 1;
    r.events.push_back(e);
  }
  std::stable_sort(r.events.begin(), r.events.end(),
                   [](const Event& x, const Event& y) { return x.index_minus < y.index_minus; });
  return r;
}

ReleaseResult detect_releases(std::span<const double> strain, std::span<const double> n_C,
                              std::span<const double> rho_EE, const IncrementParams& inc, const DetectParams& p,
                              const DetectResult& det, double type_sigma) {
  inc.validate();
  p.validate();
  if (!(std::isfinite(type_sigma) && type_sigma >= 0))
    throw InputError("regime.release_type_sigma must be >= 0 (got " + exact_text(type_sigma) + ")");
  require_length(n_C, strain.size(), "n_C");
  require_length(rho_EE, strain.size(), "rho_EE");
  ReleaseResult r;
  const std::size_t n = strain.size(), L = det.lag;
  if (L == 0 || n <= L) return r;
  const double mean_rho = mean(rho_EE);
  if (!(mean_rho > 0)) return r;
  const std::size_t m = n - L;
  const std::size_t gap = std::max<std::size_t>(det.merge_gap_samples, 1);
  std::vector<Run> runs;
  for (std::size_t i = 0; i < m; ++i) {
    if (!((rho_EE[i + L] - rho_EE[i]) / mean_rho < inc.drop_level)) continue;
    if (!runs.empty() && (i - runs.back().b - 1 < gap || i - runs.back().a < L)) runs.back().b = i;
    else runs.push_back({i, i, -1});
  }
  for (const Run& run : runs) {
    std::size_t lo, hi;
    run_window(run, L, lo, hi);
    // Largest drop rho(p) - rho(q), p < q: for each q the highest rho before it (the latest
    // among equals, for the shortest bracket).
    std::size_t best_p = lo, best_q = lo + 1, cur_p = lo;
    double best = -INFINITY;
    for (std::size_t q = lo + 1; q <= hi; ++q) {
      if (rho_EE[q - 1] >= rho_EE[cur_p]) cur_p = q - 1;
      const double drop = rho_EE[cur_p] - rho_EE[q];
      if (drop > best) {
        best = drop;
        best_p = cur_p;
        best_q = q;
      }
    }
    Release e;
    e.index_minus = best_p;
    e.index_plus = best_q;
    e.strain_minus = strain[best_p];
    e.strain_plus = strain[best_q];
    e.drho_EE = rho_EE[best_q] - rho_EE[best_p];
    e.dn_C = n_C[best_q] - n_C[best_p];
    e.dn_C_net = e.dn_C - det.median_dn * static_cast<double>(best_q - best_p) / static_cast<double>(L);
    const double level = type_sigma * det.sigma;
    e.type = e.dn_C_net > level ? 1 : e.dn_C_net < -level ? 2 : 0;
    if (det.sigma == 0 && e.dn_C_net == 0) e.type = 0;
    for (const Event& ev : det.events)
      if (ev.index_minus <= best_q && best_p <= ev.index_plus) e.overlaps_event = true;
    (e.type == 1 ? r.n_type1 : e.type == 2 ? r.n_type2 : r.n_untyped) += 1;
    if (!e.overlaps_event) {
      ++r.n_without_event;
      if (e.type == 1) ++r.n_type1_without_event;
      if (e.type == 2) ++r.n_type2_without_event;
    }
    r.releases.push_back(e);
  }
  return r;
}

}  // namespace quakes
