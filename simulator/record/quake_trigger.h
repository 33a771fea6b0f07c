// simulator/record/quake_trigger.h -- the toolkit's quake criterion, applied as the run goes.
//
// quakes detect (quakes/analysis/detect.h) flags an increment dn_C(t) = n_C(t) - n_C(t - dt_q)
// when |dn_C - median| exceeds `threshold` noise scales sigma = 1.4826 MAD of the increments,
// and merges flagged increments of one sign into an event. Afterwards it knows every
// increment of the run; online only the past is known, so the trigger takes the median and the
// MAD over the last `history` increments (the current one included once it has been tested).
// It stays quiet until `warmup` increments have been seen. Increments are taken between shear
// samples L = round(dt_q / dgamma) apart, dgamma the strain between two samples; the
// sampling must be uniform in strain (fixed dt and wall speed, or integration.dt = auto).
//
// feed() is called with every shear-stage sample. It returns +1 or -1 on the sample where an
// event starts (n_C rising: Type I; falling: Type II), 0 otherwise. A flagged increment of the
// sign of the previous one within merge_gap strain of it continues that event.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace sim {

struct TriggerParams {
  double dt_q = 0.006;        // increment interval, strain (as quakes' increments.dt_q)
  double threshold = 5.0;     // noise scales (as quakes' detect.threshold)
  double merge_gap = 0.003;   // strain (as quakes' detect.merge_gap)
  std::int64_t history = 2000;  // increments in the running median and MAD
  std::int64_t warmup = 100;    // increments seen before the trigger may fire
};

class QuakeTrigger {
 public:
  explicit QuakeTrigger(const TriggerParams& p) : m_p(p) {}

  int feed(double strain, double n_C);
  // The noise scale and median of the last test (0 before the warm-up ends).
  double sigma() const { return m_sigma; }
  double median() const { return m_median; }
  std::int64_t events() const { return m_events; }
  std::size_t lag() const { return m_lag; }

 private:
  TriggerParams m_p;
  std::deque<double> m_nc;        // the last lag + 1 samples of n_C
  std::deque<double> m_dn;        // the last `history` increments
  double m_first_strain = 0;
  std::size_t m_samples = 0, m_lag = 0;
  double m_sigma = 0, m_median = 0;
  int m_last_sign = 0;
  double m_last_flag_strain = 0;
  std::int64_t m_events = 0;
};

}  // namespace sim
