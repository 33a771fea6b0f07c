// tests/quakes/test_spectrum.cpp -- the Welch PSD: Parseval (exactly, and for Hann with
// overlap against a direct sum), a sine's peak at its frequency with its power, the flat
// level of white noise, and the change of variable from time to strain.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "quakes/analysis/errors.h"
#include "quakes/analysis/spectrum.h"

using namespace quakes;

namespace {
std::vector<double> noisy_trend(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 3.0 + 0.01 * static_cast<double>(i) + g(rng);
  return x;
}
}  // namespace

TEST(Spectrum, ParsevalExactWithBoxcarAndOneSegment) {
  for (std::size_t n : {1000u, 1001u}) {  // even and odd lengths (Nyquist bin or not)
    const std::vector<double> x = noisy_trend(n, 3);
    SpectrumParams p;
    p.segments = 1;
    p.window = "boxcar";
    const Psd s = welch_psd(x, 0.01, p);
    EXPECT_EQ(s.n_segments, 1u);
    EXPECT_EQ(s.segment_length, n);
    // The linear trend is removed, so this is the variance about the fitted line.
    EXPECT_NEAR(s.integral / s.variance, 1.0, 1e-12);
    EXPECT_NEAR(s.integral / s.segment_variance, 1.0, 1e-12);
    const std::vector<double> y = detrended(x, "linear");
    double ms = 0;
    for (double v : y) ms += v * v / static_cast<double>(n);
    EXPECT_NEAR(s.integral / ms, 1.0, 1e-12);
  }
}

TEST(Spectrum, ParsevalForHannWithOverlapAgainstADirectSum) {
  const std::vector<double> x = noisy_trend(4096, 4);
  const SpectrumParams p;  // 8 segments, 50 %, Hann, linear
  const Psd s = welch_psd(x, 0.5, p);
  ASSERT_EQ(s.n_segments, 8u);
  // (1/K) sum over segments of sum (w y)^2 / sum w^2, computed here independently.
  const std::size_t m = s.segment_length, hop = m / 2;
  double u = 0, acc = 0;
  std::vector<double> w(m);
  for (std::size_t i = 0; i < m; ++i) {
    w[i] = 0.5 * (1 - std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(m)));
    u += w[i] * w[i];
  }
  for (std::size_t k = 0; k < 8; ++k) {
    const std::vector<double> y = detrended(std::span<const double>(x).subspan(k * hop, m), "linear");
    for (std::size_t i = 0; i < m; ++i) acc += w[i] * w[i] * y[i] * y[i] / u;
  }
  EXPECT_NEAR(s.integral / (acc / 8.0), 1.0, 1e-12);
  // For this stationary (after detrending) white series it is the variance to a few per cent.
  EXPECT_NEAR(s.integral / s.variance, 1.0, 0.05);
}

TEST(Spectrum, SinePeakAtItsFrequencyWithItsPower) {
  const double fs = 100, f0 = 7.3, a = 2.0;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0, 0.1);
  std::vector<double> x(8192);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = a * std::sin(2 * M_PI * f0 * static_cast<double>(i) / fs) + g(rng);
  const Psd s = welch_psd(x, 1 / fs, SpectrumParams{});
  std::size_t peak = 0;
  for (std::size_t k = 1; k < s.S.size(); ++k)
    if (s.S[k] > s.S[peak]) peak = k;
  EXPECT_NEAR(s.f[peak], f0, s.df);
  // The Hann window spreads the line over a few bins; their sum is the sine's power a^2/2.
  double power = 0;
  for (std::size_t k = peak - 4; k <= peak + 4; ++k) power += s.S[k] * s.df;
  EXPECT_NEAR(power, a * a / 2, 0.03 * a * a / 2);
}

TEST(Spectrum, WhiteNoiseIsFlatAtTwoSigmaSquaredD) {
  const double sigma = 2.0, d = 0.01;
  std::mt19937_64 rng(6);
  std::normal_distribution<double> g(0, sigma);
  std::vector<double> x(1 << 16);
  for (double& v : x) v = g(rng);
  SpectrumParams p;
  p.segments = 63;  // many segments: each bin's estimate averages ~60 periodograms
  const Psd s = welch_psd(x, d, p);
  const double level = 2 * sigma * sigma * d;
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t k = 2; k + 1 < s.S.size(); ++k) {
    sum += s.S[k];
    ++n;
  }
  EXPECT_NEAR(sum / static_cast<double>(n) / level, 1.0, 0.02);
  // Flat: the low and the high halves agree.
  double lo = 0, hi = 0;
  const std::size_t half = s.S.size() / 2;
  for (std::size_t k = 2; k < half; ++k) lo += s.S[k];
  for (std::size_t k = half; k + 1 < s.S.size(); ++k) hi += s.S[k];
  EXPECT_NEAR(lo / static_cast<double>(half - 2) / (hi / static_cast<double>(s.S.size() - 1 - half)), 1.0, 0.04);
}

TEST(Spectrum, PerStrainIsAChangeOfVariable) {
  const std::vector<double> x = noisy_trend(2048, 7);
  const double dt = 0.005, dgamma = 0.0005;  // strain rate 0.1 / s
  const Psd t = welch_psd(x, dt, SpectrumParams{}), g = welch_psd(x, dgamma, SpectrumParams{});
  ASSERT_EQ(t.f.size(), g.f.size());
  const double rate = dgamma / dt;
  for (std::size_t k = 1; k < t.f.size(); k += 37) {
    EXPECT_NEAR(g.f[k], t.f[k] / rate, 1e-9 * g.f[k]);
    EXPECT_NEAR(g.S[k], t.S[k] * rate, 1e-9 * g.S[k]);
  }
  EXPECT_NEAR(g.integral, t.integral, 1e-12 * t.integral);
}

TEST(Spectrum, RefusesBadInput) {
  std::vector<double> x = noisy_trend(100, 1);
  SpectrumParams p;
  p.segments = 0;
  EXPECT_THROW(welch_psd(x, 1, p), InputError);
  p = SpectrumParams{};
  p.window = "hamming";
  try {
    welch_psd(x, 1, p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "spectrum.window must be hann or boxcar (got 'hamming')");
  }
  EXPECT_THROW(welch_psd(x, 0, SpectrumParams{}), InputError);
  EXPECT_THROW(welch_psd(std::vector<double>(30, 1.0), 1, SpectrumParams{}), DataError);  // segments of 6
  x[10] = std::nan("");
  EXPECT_THROW(welch_psd(x, 1, SpectrumParams{}), DataError);
}
