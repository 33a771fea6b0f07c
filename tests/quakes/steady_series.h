// tests/quakes/steady_series.h -- what the steady-state tests (test_steady*.cpp) share: seeded
// synthetic series at strain i / 1000 around given profiles, and the MSER rule by hand against
// the reason string the library gives.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "quakes/analysis/steady.h"

namespace steadytest {

using quakes::SteadyParams;
using quakes::SteadyResult;

constexpr double kInf = std::numeric_limits<double>::infinity();

// Samples at strain i / 1000 (exact at every multiple of 0.5), i = first .. last.
struct Steady {
  std::vector<double> strain, n_C, rho_EE, shear_stress;
};

// n_C = 6 + nc(strain) + 0.05 N(0,1), rho_EE = 50 + rho(strain) + 0.5 N(0,1), shear stress
// = 100 + N(0,1): white noise around the given profiles. A batch of 0.05 strain holds 50
// samples: its mean scatters by 0.05 / sqrt(50) = 0.0071 (n_C) and 0.071 Pa (rho_EE).
template <class NC, class Rho>
Steady series(std::uint64_t seed, std::size_t first, std::size_t last, NC nc, Rho rho) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  Steady s;
  for (std::size_t i = first; i <= last; ++i) {
    const double e = static_cast<double>(i) / 1000.0;
    s.strain.push_back(e);
    s.n_C.push_back(6.0 + nc(e) + 0.05 * gauss(rng));
    s.rho_EE.push_back(50.0 + rho(e) + 0.5 * gauss(rng));
    s.shear_stress.push_back(100.0 + gauss(rng));
  }
  return s;
}

inline Steady flat(std::uint64_t seed, std::size_t first = 0, std::size_t last = 3000) {
  return series(seed, first, last, [](double) { return 0.0; }, [](double) { return 0.0; });
}

inline SteadyResult steady_of(const Steady& s, const SteadyParams& p = {}) {
  return quakes::steady_state(s.strain, s.n_C, s.rho_EE, s.shear_stress, p);
}

// The MSER truncation by hand, in sample counts (independently of the library's strain
// arithmetic): samples evenly spaced, batches of m samples aligned on the last sample (batch
// k of B covers samples [n-1 - (B-k) m, n-1 - (B-k-1) m), the last one also the end sample;
// the leading remainder dropped), MSER(d) = sum_{i >= d} (y_i - mean)^2 / (B - d)^2 with a
// two-pass sum, the first minimum over d <= B/2.
struct HandMser {
  std::size_t B = 0, d = 0;
};

inline HandMser hand_mser(const std::vector<double>& x, std::size_t m) {
  HandMser h;
  const std::size_t n = x.size();
  h.B = (n - 1) / m;
  std::vector<double> y;
  for (std::size_t k = 0; k < h.B; ++k) {
    const std::size_t from = n - 1 - (h.B - k) * m, to = k + 1 == h.B ? n : from + m;
    double t = 0;
    for (std::size_t i = from; i < to; ++i) t += x[i];
    y.push_back(t / static_cast<double>(to - from));
  }
  double best = kInf;
  for (std::size_t d = 0; 2 * d <= h.B; ++d) {
    const double len = static_cast<double>(h.B - d);
    double t = 0;
    for (std::size_t i = d; i < h.B; ++i) t += y[i];
    const double ybar = t / len;
    double ss = 0;
    for (std::size_t i = d; i < h.B; ++i) ss += (y[i] - ybar) * (y[i] - ybar);
    const double v = ss / (len * len);
    if (v < best) {
      best = v;
      h.d = d;
    }
  }
  return h;
}

// The truncation counts the reason states: "MSER truncation after d_n (n_C) and d_r (rho_EE)
// of B batches ...". False when the reason has no such counts.
struct Truncation {
  std::size_t d_n = 0, d_r = 0, B = 0;
};
inline bool truncation_of(const std::string& reason, Truncation* t) {
  return std::sscanf(reason.c_str(), "MSER truncation after %zu (n_C) and %zu (rho_EE) of %zu batches", &t->d_n,
                     &t->d_r, &t->B) == 3;
}

inline bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

inline std::string g4(double x) {  // as the reason writes a strain
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

// The whole rule by hand for a series at strain i / 1000 with batches of m samples: the
// truncation counts the reason states are the hand MSER's, the later one counts, and the run
// is steady exactly when that truncation lies before the end of the search range (2d < B - 1)
// and its strain at or before the start of the final window; then steady_strain is the start
// of batch d. Returns the later truncation's strain (NaN when the reason carries no counts).
inline double expect_hand_rule(const Steady& s, const SteadyResult& r, std::size_t m, const std::string& what) {
  const HandMser hn = hand_mser(s.n_C, m), hr = hand_mser(s.rho_EE, m);
  Truncation t;
  EXPECT_TRUE(truncation_of(r.reason, &t)) << what << ": " << r.reason;
  if (!truncation_of(r.reason, &t)) return std::nan("");
  EXPECT_EQ(t.B, hn.B) << what;
  EXPECT_EQ(t.d_n, hn.d) << what;
  EXPECT_EQ(t.d_r, hr.d) << what;
  const std::size_t d = std::max(hn.d, hr.d);
  const double from = s.strain[s.strain.size() - 1 - (hn.B - d) * m];
  EXPECT_TRUE(contains(r.reason, "steady part from strain " + g4(from))) << what << ": " << r.reason;
  const bool want = 2 * d + 1 < hn.B && !r.final_window_short && from <= r.final_nC.strain_from + 1e-12;
  EXPECT_EQ(r.steady, want) << what << ": " << r.reason;
  if (r.steady) {
    EXPECT_DOUBLE_EQ(r.steady_strain, from) << what;
  } else {
    EXPECT_TRUE(std::isnan(r.steady_strain)) << what;
  }
  if (2 * d + 1 >= hn.B) {
    EXPECT_TRUE(contains(r.reason, "at the end of the search range (half the run): drifting")) << what << ": " << r.reason;
  }
  return from;
}

}  // namespace steadytest
