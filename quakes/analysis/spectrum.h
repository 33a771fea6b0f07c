// quakes/analysis/spectrum.h -- one-sided power spectral density by Welch's method
// (Welch 1967, IEEE Trans. Audio Electroacoust. 15, 70), computed with FFTW.
//
// The series x (N samples at spacing d, in seconds or in strain) is cut into K segments of
// M samples overlapping by a fraction r; each segment is detrended (linear fit removed, or
// its mean, or nothing), multiplied by a window w (periodic Hann
// w_n = (1 - cos(2 pi n / M)) / 2, or boxcar w_n = 1) and Fourier transformed,
// X_k = sum_n w_n y_n exp(-2 pi i k n / M). The one-sided estimate, averaged over segments,
//   S(f_k) = c_k d |X_k|^2 / U,   f_k = k / (M d),  k = 0 .. floor(M/2),  U = sum_n w_n^2,
//   c_k = 1 at k = 0 and at the Nyquist bin (M even), 2 elsewhere,
// satisfies Parseval exactly: sum_k S(f_k) df = (1/K) sum_segments sum_n (w_n y_n)^2 / U,
// df = 1 / (M d). With the boxcar window and one segment this is the mean square of the
// detrended series, i.e. its variance; with Hann it is the window-weighted mean square,
// equal to the variance for a stationary series whose power lies above 1/(M d) (detrending a
// segment removes what varies more slowly). Units: [x]^2 per unit of 1/d (e.g. Pa^2/Hz).
// A white series of variance s^2 has the flat level S = 2 s^2 d.
//
// M follows from K and r: M = floor(N / (1 + (K - 1)(1 - r))); segments start every
// max(1, round(M (1 - r))) samples, as many as fit.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "quakes/analysis/series.h"

namespace quakes {

struct SpectrumParams {
  int segments = 8;              // K, Welch segments asked for
  double overlap = 0.5;          // r, fraction of a segment shared with the next
  std::string window = "hann";   // "hann" | "boxcar"
  std::string detrend = "linear";  // "linear" | "constant" | "none", per segment

  void validate() const;  // throws InputError
  static constexpr const char* kSection = "spectrum";
  template <class Self, class F>
  static void fields(Self& s, F&& f) {
    f("segments", s.segments, "1", "Welch segments asked for");
    f("overlap", s.overlap, "1", "fraction of a segment shared with the next");
    f("window", s.window, "", "window applied to each segment: hann | boxcar");
    f("detrend", s.detrend, "", "trend removed from each segment before the window: linear | constant | none");
  }
  std::vector<ParamEntry> entries() const { return param_entries(*this); }

};

struct Psd {
  std::vector<double> f;  // 1/[d]
  std::vector<double> S;  // [x]^2 [d]
  double df = 0;
  std::size_t segment_length = 0;  // M
  std::size_t n_segments = 0;      // K used
  double integral = 0;             // sum S df
  double segment_variance = 0;     // mean over segments of sum y^2 / M (y detrended): = integral for boxcar
  double variance = 0;             // of the whole series after the same detrending (mean square for "none")
};

// Throws InputError for bad parameters or spacing, DataError when a segment would hold fewer
// than 8 samples or x is not finite.
Psd welch_psd(std::span<const double> x, double spacing, const SpectrumParams& p);

// x minus its least-squares line (or its mean, or unchanged).
std::vector<double> detrended(std::span<const double> x, const std::string& how);

}  // namespace quakes
