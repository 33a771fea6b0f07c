// quakes/analysis/detect.h -- quake events from jumps of n_C over the increment interval.
//
// A quake (SPEC section 5) is an abrupt jump of n_C within dt_q with a release of elastic
// energy; Type-I when n_C jumps up, Type-II when it drops (Tsai et al., section III).
//
// With L samples per dt_q and dn(i) = n_C(i + L) - n_C(i):
//   m = median(dn), sigma = 1.4826 median |dn - m| (robust noise scale, series.h);
//   increment i is flagged when |dn(i) - m| > max(threshold * sigma, min_jump).
// Deviations from the median, not dn itself, so that the steady drift of n_C between events
// (down between Type-I events, up between Type-II events) is not itself an event. MAD and
// median ignore up to half the increments being inside jumps. When more than half of dn is
// equal (n_C is a count over spheres, so quiet series are quantised) the MAD is 0 and
// sigma falls back to the standard deviation of dn - m; a constant series has no events.
//
// A jump between samples j-1 and j lifts every increment that spans it, i = j-L .. j-1, so
// it shows as a run of flagged increments of one sign. Runs of the same sign separated by
// fewer than merge_gap (strain, converted to samples) unflagged increments are one event, and
// so are runs that all lie within L increments of the first (they share a sample: noise has
// split the run of one jump near the threshold).
// For a run [a, b]: if b - a < L, the jump lies where all its increments overlap,
// [b, a + L]; otherwise (a change slower than dt_q) in the union [a, b + L]. Inside that
// window, with s the run's sign, R = max over p < q of s (n_C(q) - n_C(p)); t- and t+ are the
// shortest pair p < q (the earliest among equally short) with
// s (n_C(q) - n_C(p)) >= max(R - pair_tolerance sigma, pair_min_share R): the largest rise reaches out to noise
// extremes at the window's edges, the shortest one within three noise scales of it (and at
// least half of it) brackets the jump. For a clean step, t- = j-1 and t+ = j.
//
// Per event: dn_C = n_C(t+) - n_C(t-), drho_EE = rho_EE(t+) - rho_EE(t-), energy drop
// = -drho_EE (Pa = J/m^3), duration = t+ - t-, type 1 (s > 0) or 2 (s < 0), and the peak
// |dn - m| / sigma. Resolution: jumps closer than L + merge_gap samples are one event.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "quakes/analysis/increments.h"
#include "quakes/analysis/series.h"

namespace quakes {

struct DetectParams {
  // Strain interval of the n_C and rho_EE increments that the detection reads (its own, not
  // increments.dt_q of C and the CDF): at least one sample, 0 = increments.dt_q. Over the
  // 0.006 of increments.dt_q, the steady fall of n_C between Type-I quakes widens the noise
  // scale until most visible jumps stay under 5 of them (phi 0.622, Sl 0.01, U = 0.1 cm/s:
  // 9 of 33 jumps seen by eye in strain 0.5); over 0.002 (4 samples there) all 33 are found,
  // and 0.001 and 0.0005 find 34 (README "Quakes that the detector misses").
  double dt_q = 0.002;
  double threshold = 5.0;    // in units of the noise scale sigma
  double merge_gap = 0.003;  // strain; default dt_q / 2
  double min_jump = 0.0;     // absolute floor of |dn_C - median| (n_C units); 0 = none
  // The t-/t+ bracket (see above): within pair_tolerance noise scales of the largest rise, and
  // at least pair_min_share of it; windows longer than pair_window_cap samples keep the
  // largest-rise pair (the shortest-pair search is O(window x duration)).
  double pair_tolerance = 3.0;
  double pair_min_share = 0.5;
  std::int64_t pair_window_cap = 5000;

  void validate() const;  // throws InputError
  static constexpr const char* kSection = "detect";
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f("dt_q", s.dt_q, "1", "strain interval of the increments the detection reads (>= one sample; 0 = increments.dt_q)");
    f("threshold", s.threshold, "1", "jump threshold in units of the noise scale 1.4826 MAD(dn_C)");
    f("merge_gap", s.merge_gap, "1", "strain gap below which same-sign jumps are one event");
    f("min_jump", s.min_jump, "1", "absolute floor of the threshold on |dn_C - median| (0 = none)");
    f("pair_tolerance", s.pair_tolerance, "1",
      "t-/t+: shortest pair within this many noise scales of the largest rise");
    f("pair_min_share", s.pair_min_share, "1", "t-/t+: and rising at least this share of it");
    f("pair_window_cap", s.pair_window_cap, "1", "longest window (samples) searched for the shortest pair");
  }
  std::vector<ParamEntry> entries() const { return param_entries(*this); }

};

struct Event {
  std::size_t index_minus = 0, index_plus = 0;  // shear-sample indices of t-, t+
  double t_minus = 0, t_plus = 0;               // s
  double strain_minus = 0, strain_plus = 0;
  double duration = 0, duration_strain = 0;
  double dn_C = 0, drho_EE = 0, energy_drop = 0;  // energy drop in Pa (J/m^3)
  double peak_sigma = 0;
  int type = 0;  // 1 Type-I, 2 Type-II
};

struct DetectResult {
  std::size_t lag = 0;
  double median_dn = 0;
  double sigma = 0;             // noise scale of dn_C
  std::string sigma_source;     // "mad", "std" (MAD was 0) or "none" (constant dn)
  double threshold_abs = 0;     // max(threshold * sigma, min_jump), n_C units
  std::size_t merge_gap_samples = 0;
  std::size_t n_flagged = 0;    // increments above threshold
  std::vector<Event> events;    // ordered by index_minus
  std::size_t n_type1 = 0, n_type2 = 0;
};

// Energy releases: the other half of a quake's definition, found from rho_EE instead of n_C.
// Increment i is flagged when x(i) = drho_EE(i) / mean(rho_EE) < increments.drop_level (the
// level of frac_below, increments.h); flagged runs are merged and windowed as the n_C runs
// above (merge_gap, L). In each window t- < t+ bracket the largest drop of rho_EE, and the
// release is typed by the change of n_C across it, net of the steady drift (median dn_C
// scaled to the bracket's length): Type-I when it exceeds +type_sigma noise scales of dn_C,
// Type-II below -type_sigma, untyped (0) between. This finds quakes whose n_C jump is too
// small for the n_C threshold but whose energy drop is steep (Tsai et al.'s mixed state).
struct Release {
  std::size_t index_minus = 0, index_plus = 0;
  double strain_minus = 0, strain_plus = 0;
  double drho_EE = 0;   // rho_EE(t+) - rho_EE(t-) < 0
  double dn_C = 0;      // n_C(t+) - n_C(t-)
  double dn_C_net = 0;  // dn_C minus the median drift over the bracket
  int type = 0;         // 1, 2, or 0 (|dn_C_net| <= type_sigma sigma)
  bool overlaps_event = false;  // its bracket overlaps an n_C-jump event's
};

struct ReleaseResult {
  std::vector<Release> releases;
  std::size_t n_type1 = 0, n_type2 = 0, n_untyped = 0;
  std::size_t n_without_event = 0;  // releases that overlap no n_C-jump event
  std::size_t n_type1_without_event = 0, n_type2_without_event = 0;
};

// det: the n_C detection of the same series (its lag, median, sigma and events are used).
ReleaseResult detect_releases(std::span<const double> strain, std::span<const double> n_C,
                              std::span<const double> rho_EE, const IncrementParams& inc, const DetectParams& p,
                              const DetectResult& det, double type_sigma);

// Throws InputError for bad parameters, DataError for bad series (as compute_increments).
DetectResult detect_events(std::span<const double> time, std::span<const double> strain,
                           std::span<const double> n_C, std::span<const double> rho_EE,
                           const IncrementParams& inc, const DetectParams& p);

}  // namespace quakes
