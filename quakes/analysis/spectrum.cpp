#include "quakes/analysis/spectrum.h"

#include <fftw3.h>

#include <cmath>
#include <memory>

#include "quakes/analysis/errors.h"

namespace quakes {

void SpectrumParams::validate() const {
  if (segments < 1) throw InputError("spectrum.segments must be >= 1 (got " + std::to_string(segments) + ")");
  if (!(overlap >= 0 && overlap < 1)) throw InputError("spectrum.overlap must be in [0, 1) (got " + exact_text(overlap) + ")");
  if (window != "hann" && window != "boxcar")
    throw InputError("spectrum.window must be hann or boxcar (got '" + window + "')");
  if (detrend != "linear" && detrend != "constant" && detrend != "none")
    throw InputError("spectrum.detrend must be linear, constant or none (got '" + detrend + "')");
}

std::vector<double> detrended(std::span<const double> x, const std::string& how) {
  std::vector<double> y(x.begin(), x.end());
  const std::size_t n = y.size();
  if (n == 0 || how == "none") return y;
  const double my = mean(x);
  if (how == "constant" || n < 2) {
    for (double& v : y) v -= my;
    return y;
  }
  // Least-squares line against the centred index, so that slope and intercept decouple.
  const double mt = 0.5 * static_cast<double>(n - 1);
  double stt = 0, sty = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) - mt;
    stt += t * t;
    sty += t * (x[i] - my);
  }
  const double slope = sty / stt;
  for (std::size_t i = 0; i < n; ++i) y[i] = x[i] - my - slope * (static_cast<double>(i) - mt);
  return y;
}

namespace {

struct FftwFree {
  void operator()(void* p) const { fftw_free(p); }
};
struct PlanDestroy {
  void operator()(fftw_plan_s* p) const { fftw_destroy_plan(p); }
};

}  // namespace

Psd welch_psd(std::span<const double> x, double spacing, const SpectrumParams& p) {
  p.validate();
  if (!(std::isfinite(spacing) && spacing > 0))
    throw InputError("spectrum sample spacing must be > 0 (got " + exact_text(spacing) + ")");
  require_finite(x, "spectrum input");
  const std::size_t n = x.size();
  const double span_segments = 1.0 + static_cast<double>(p.segments - 1) * (1.0 - p.overlap);
  const auto m = static_cast<std::size_t>(std::floor(static_cast<double>(n) / span_segments));
  if (m < 8)
    throw DataError("the series has " + std::to_string(n) + " samples: " + std::to_string(p.segments) +
                    " Welch segments (spectrum.segments) would hold " + std::to_string(m) +
                    " samples each, at least 8 are needed");
  const std::size_t hop = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(static_cast<double>(m) * (1.0 - p.overlap))));

  std::vector<double> w(m, 1.0);
  if (p.window == "hann")
    for (std::size_t i = 0; i < m; ++i) w[i] = 0.5 * (1.0 - std::cos(2.0 * M_PI * static_cast<double>(i) / static_cast<double>(m)));
  double u = 0;
  for (double v : w) u += v * v;

  const std::size_t nf = m / 2 + 1;
  std::unique_ptr<double, FftwFree> in(static_cast<double*>(fftw_malloc(sizeof(double) * m)));
  std::unique_ptr<fftw_complex, FftwFree> out(static_cast<fftw_complex*>(fftw_malloc(sizeof(fftw_complex) * nf)));
  if (!in || !out) throw std::bad_alloc();
  // FFTW_ESTIMATE: the plan, and so the rounding, does not depend on timing measurements,
  // which keeps repeated runs bit-identical.
  std::unique_ptr<fftw_plan_s, PlanDestroy> plan(fftw_plan_dft_r2c_1d(static_cast<int>(m), in.get(), out.get(), FFTW_ESTIMATE));
  if (!plan) throw std::runtime_error("FFTW could not plan a transform of length " + std::to_string(m));

  Psd r;
  r.segment_length = m;
  r.df = 1.0 / (static_cast<double>(m) * spacing);
  r.f.resize(nf);
  r.S.assign(nf, 0.0);
  for (std::size_t k = 0; k < nf; ++k) r.f[k] = static_cast<double>(k) * r.df;
  for (std::size_t start = 0; start + m <= n; start += hop) {
    const std::vector<double> y = detrended(x.subspan(start, m), p.detrend);
    for (std::size_t i = 0; i < m; ++i) {
      in.get()[i] = w[i] * y[i];
      r.segment_variance += y[i] * y[i] / static_cast<double>(m);
    }
    fftw_execute(plan.get());
    for (std::size_t k = 0; k < nf; ++k) {
      const double re = out.get()[k][0], im = out.get()[k][1];
      const double c = (k == 0 || (m % 2 == 0 && k == m / 2)) ? 1.0 : 2.0;
      r.S[k] += c * spacing * (re * re + im * im) / u;
    }
    ++r.n_segments;
  }
  for (double& s : r.S) s /= static_cast<double>(r.n_segments);
  r.segment_variance /= static_cast<double>(r.n_segments);
  for (double s : r.S) r.integral += s * r.df;
  r.variance = variance(detrended(x, p.detrend));
  if (p.detrend == "none") {
    const double mx = mean(x);
    r.variance += mx * mx;  // without detrending the spectrum holds the mean square
  }
  return r;
}

}  // namespace quakes
