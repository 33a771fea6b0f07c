#include "quakes/analysis/stats.h"

#include <plfit.h>
#include <plfit_error.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <random>

#include "quakes/analysis/errors.h"

namespace quakes {

void StatsParams::validate() const {
  if (!(p_precision == 0 || (p_precision > 0 && p_precision <= 0.5)))
    throw InputError("stats.p_precision must be 0 (skip) or in (0, 0.5] (got " + exact_text(p_precision) + ")");
  if (error_resamples < 0)
    throw InputError("stats.error_resamples must be >= 0 (got " + std::to_string(error_resamples) + ")");
  if (min_samples < 3) throw InputError("stats.min_samples must be >= 3 (got " + std::to_string(min_samples) + ")");
  if (xmin_method != "linear" && xmin_method != "stratified")
    throw InputError("stats.xmin_method must be linear or stratified (got '" + xmin_method + "')");
  if (!(std::isfinite(xmin) && xmin >= 0))
    throw InputError("stats.xmin must be >= 0 (0 = chosen by the KS distance) (got " + exact_text(xmin) + ")");
  if (!(llr_significance > 0 && llr_significance < 1))
    throw InputError("stats.llr_significance must be in (0, 1) (got " + exact_text(llr_significance) + ")");
  if (!(std::isfinite(mc_energy) && mc_energy >= 0))
    throw InputError("stats.mc_energy must be >= 0 (got " + exact_text(mc_energy) + ")");
  for (double t : sweep)
    if (!(std::isfinite(t) && t > 0)) throw InputError("stats.sweep thresholds must be > 0 (got " + exact_text(t) + ")");
}

Ccdf ccdf(std::span<const double> values) {
  std::vector<double> v(values.begin(), values.end());
  std::sort(v.begin(), v.end());
  Ccdf c;
  const double n = static_cast<double>(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0 && v[i] == v[i - 1]) continue;
    c.x.push_back(v[i]);
    c.p.push_back(static_cast<double>(v.size() - i) / n);
  }
  return c;
}

namespace {

// ln(erfc(z) / 2), also far in the tail where erfc underflows: there the asymptotic series
// erfc(z) = exp(-z^2) / (z sqrt(pi)) (1 - 1/(2z^2) + 3/(4z^4) - 15/(8z^6)) is accurate to 1e-9.
double log_half_erfc(double z) {
  if (z < 5) return std::log(0.5 * std::erfc(z));
  const double z2 = z * z;
  return -z2 - std::log(z * std::sqrt(M_PI)) + std::log1p(-0.5 / z2 + 0.75 / (z2 * z2) - 1.875 / (z2 * z2 * z2)) -
         std::log(2.0);
}

double lognormal_logpdf(double x, double mu, double s, double log_q) {
  const double u = (std::log(x) - mu) / s;
  return -std::log(x) - std::log(s) - 0.5 * std::log(2 * M_PI) - 0.5 * u * u - log_q;
}

// Nelder-Mead on two variables (Nelder & Mead 1965); enough for a smooth two-parameter
// likelihood, and keeps the toolkit free of an optimisation library.
std::array<double, 2> nelder_mead(const std::function<double(const std::array<double, 2>&)>& f,
                                  std::array<double, 2> x0, std::array<double, 2> step) {
  std::array<std::array<double, 2>, 3> x = {x0, x0, x0};
  x[1][0] += step[0];
  x[2][1] += step[1];
  std::array<double, 3> fx = {f(x[0]), f(x[1]), f(x[2])};
  for (int it = 0; it < 2000; ++it) {
    std::array<int, 3> o = {0, 1, 2};
    std::sort(o.begin(), o.end(), [&](int a, int b) { return fx[a] < fx[b]; });
    const int best = o[0], mid = o[1], worst = o[2];
    if (std::abs(fx[worst] - fx[best]) <= 1e-12 * (std::abs(fx[best]) + 1e-12)) break;
    std::array<double, 2> c = {0.5 * (x[best][0] + x[mid][0]), 0.5 * (x[best][1] + x[mid][1])};
    auto along = [&](double t) {
      return std::array<double, 2>{c[0] + t * (x[worst][0] - c[0]), c[1] + t * (x[worst][1] - c[1])};
    };
    const auto xr = along(-1.0);
    const double fr = f(xr);
    if (fr < fx[best]) {
      const auto xe = along(-2.0);
      const double fe = f(xe);
      if (fe < fr) x[worst] = xe, fx[worst] = fe;
      else x[worst] = xr, fx[worst] = fr;
    } else if (fr < fx[mid]) {
      x[worst] = xr, fx[worst] = fr;
    } else {
      const auto xc = fr < fx[worst] ? along(-0.5) : along(0.5);
      const double fc = f(xc);
      if (fc < std::min(fr, fx[worst])) {
        x[worst] = xc, fx[worst] = fc;
      } else {
        for (int k : {mid, worst}) {
          x[k] = {0.5 * (x[k][0] + x[best][0]), 0.5 * (x[k][1] + x[best][1])};
          fx[k] = f(x[k]);
        }
      }
    }
  }
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (fx[k] < fx[best]) best = k;
  return x[best];
}

LlrTest vuong(const std::vector<double>& l, double significance, const char* alternative) {
  LlrTest t;
  const double n = static_cast<double>(l.size());
  double m = 0;
  for (double v : l) m += v;
  t.R = m;
  m /= n;
  double var = 0;
  for (double v : l) var += (v - m) * (v - m);
  const double sd = std::sqrt(var / n);
  t.p = sd > 0 ? std::erfc(std::abs(t.R) / (sd * std::sqrt(2.0 * n))) : 1.0;
  t.favours = t.p >= significance ? "neither" : (t.R > 0 ? "power_law" : alternative);
  return t;
}

// Restores plfit's error handler on scope exit: the library's default aborts the process.
struct QuietPlfit {
  plfit_error_handler_t* old;
  QuietPlfit() : old(plfit_set_error_handler(plfit_error_handler_ignore)) {}
  ~QuietPlfit() { plfit_set_error_handler(old); }
};

// Why values (sorted, positive) cannot be fitted under p, or "" when they can.
std::string fit_refusal(const std::vector<double>& x, const StatsParams& p) {
  std::vector<double> u = x;
  u.erase(std::unique(u.begin(), u.end()), u.end());
  if (x.size() < static_cast<std::size_t>(p.min_samples))
    return std::to_string(x.size()) + " positive values, fewer than stats.min_samples = " + std::to_string(p.min_samples);
  if (u.size() < 3) return std::to_string(u.size()) + " distinct values: at least 3 are needed";
  if (p.xmin > 0 && static_cast<std::size_t>(std::count_if(x.begin(), x.end(), [&](double v) { return v >= p.xmin; })) <
                        static_cast<std::size_t>(p.min_samples))
    return "fewer than stats.min_samples = " + std::to_string(p.min_samples) + " values at or above stats.xmin = " +
           exact_text(p.xmin);
  return "";
}

// plfit's estimate of xmin (unless p fixes it), alpha, D and, with bootstrap, the p-value.
int run_plfit(const std::vector<double>& x, const StatsParams& p, bool bootstrap, plfit_result_t& res) {
  plfit_continuous_options_t opt;
  plfit_continuous_options_init(&opt);
  opt.finite_size_correction = p.finite_size_correction ? 1 : 0;
  opt.xmin_method = p.xmin_method == "linear" ? PLFIT_LINEAR_ONLY : PLFIT_STRATIFIED_SAMPLING;
  opt.p_value_method = bootstrap ? PLFIT_P_VALUE_EXACT : PLFIT_P_VALUE_SKIP;
  opt.p_value_precision = bootstrap ? p.p_precision : 0.01;
  // plfit's Mersenne Twister filled from our own seeded generator: its plfit_mt_init would
  // draw from the C library's global rand().
  plfit_mt_rng_t rng;
  std::mt19937 gen(static_cast<std::mt19937::result_type>(p.seed ^ (p.seed >> 32)));
  for (auto& word : rng.mt_buffer) word = static_cast<std::uint32_t>(gen());
  rng.mt_index = 0;
  opt.rng = &rng;
  QuietPlfit quiet;
  std::vector<double> work = x;  // plfit copies, but takes a non-const pointer
  return p.xmin > 0 ? plfit_estimate_alpha_continuous(work.data(), work.size(), p.xmin, &opt, &res)
                    : plfit_continuous(work.data(), work.size(), &opt, &res);
}

// Standard deviations of alpha and xmin over p.error_resamples resamples of x with
// replacement (NaN when fewer than two resamples could be fitted).
void bootstrap_errors(const std::vector<double>& x, const StatsParams& p, PowerLawFit& fit) {
  StatsParams q = p;
  q.p_precision = 0;
  q.error_resamples = 0;
  q.seed = p.seed + 1;
  std::mt19937_64 pick(p.seed + 1);
  std::uniform_int_distribution<std::size_t> idx(0, x.size() - 1);
  double sa = 0, sa2 = 0, sx = 0, sx2 = 0;
  int n_ok = 0;
  std::vector<double> resample(x.size());
  for (int k = 0; k < p.error_resamples; ++k) {
    for (double& v : resample) v = x[idx(pick)];
    const PowerLawFit f = fit_power_law(resample, q, false);
    if (!f.fitted) continue;
    sa += f.alpha;
    sa2 += f.alpha * f.alpha;
    sx += f.xmin;
    sx2 += f.xmin * f.xmin;
    ++n_ok;
  }
  if (n_ok >= 2) {
    const double m = static_cast<double>(n_ok);
    fit.alpha_err_bootstrap = std::sqrt(std::max(0.0, (sa2 - sa * sa / m) / (m - 1)));
    fit.xmin_err_bootstrap = std::sqrt(std::max(0.0, (sx2 - sx * sx / m) / (m - 1)));
  }
}

double power_law_logpdf(const PowerLawFit& fit, double v) {
  return std::log((fit.alpha - 1) / fit.xmin) - fit.alpha * std::log(v / fit.xmin);
}

// The tail against an exponential above xmin (maximum likelihood rate 1 / (mean - xmin)).
void compare_exponential(const std::vector<double>& tail, const StatsParams& p, PowerLawFit& fit) {
  double mt = 0;
  for (double v : tail) mt += v;
  mt /= static_cast<double>(tail.size());
  if (!(mt > fit.xmin)) {
    fit.vs_exponential.favours = "neither";
    return;
  }
  fit.exp_lambda = 1.0 / (mt - fit.xmin);
  std::vector<double> l;
  for (double v : tail)
    l.push_back(power_law_logpdf(fit, v) - (std::log(fit.exp_lambda) - fit.exp_lambda * (v - fit.xmin)));
  fit.vs_exponential = vuong(l, p.llr_significance, "exponential");
}

// The tail against a lognormal truncated at xmin (mu, sigma by Nelder-Mead on the likelihood).
void compare_lognormal(const std::vector<double>& tail, const StatsParams& p, PowerLawFit& fit) {
  const double nt = static_cast<double>(tail.size());
  double ml = 0, sl = 0;
  for (double v : tail) ml += std::log(v);
  ml /= nt;
  for (double v : tail) sl += (std::log(v) - ml) * (std::log(v) - ml);
  sl = std::sqrt(sl / nt);
  if (!(sl > 0)) {
    fit.vs_lognormal.favours = "neither";
    return;
  }
  const double lxmin = std::log(fit.xmin);
  auto nll = [&](const std::array<double, 2>& q) {
    const double mu = q[0], s = std::exp(q[1]);
    const double log_q = log_half_erfc((lxmin - mu) / (s * std::sqrt(2.0)));
    double sum = 0;
    for (double v : tail) sum -= lognormal_logpdf(v, mu, s, log_q);
    return std::isfinite(sum) ? sum : 1e300;
  };
  const auto best = nelder_mead(nll, {ml, std::log(sl)}, {0.5 * sl + 0.1, 0.3});
  fit.lognormal_mu = best[0];
  fit.lognormal_sigma = std::exp(best[1]);
  const double log_q = log_half_erfc((lxmin - fit.lognormal_mu) / (fit.lognormal_sigma * std::sqrt(2.0)));
  std::vector<double> l;
  for (double v : tail)
    l.push_back(power_law_logpdf(fit, v) - lognormal_logpdf(v, fit.lognormal_mu, fit.lognormal_sigma, log_q));
  fit.vs_lognormal = vuong(l, p.llr_significance, "lognormal");
}

}  // namespace

PowerLawFit fit_power_law(std::span<const double> values, const StatsParams& p, bool full) {
  p.validate();
  PowerLawFit fit;
  std::vector<double> x;
  for (double v : values)
    if (std::isfinite(v) && v > 0) x.push_back(v);
  fit.n = x.size();
  std::sort(x.begin(), x.end());
  fit.reason = fit_refusal(x, p);
  if (!fit.reason.empty()) return fit;

  const bool bootstrap = full && p.p_precision > 0;
  plfit_result_t res;
  const int rc = run_plfit(x, p, bootstrap, res);
  if (rc != PLFIT_SUCCESS) {
    fit.reason = std::string("plfit failed: ") + plfit_strerror(rc);
    return fit;
  }
  fit.fitted = true;
  fit.xmin = res.xmin;
  fit.alpha = res.alpha;
  fit.D = res.D;
  fit.p_value = bootstrap ? res.p : std::nan("");
  fit.log_likelihood = res.L;
  std::vector<double> tail;
  for (double v : x)
    if (v >= fit.xmin) tail.push_back(v);
  fit.n_tail = tail.size();
  fit.alpha_err = (fit.alpha - 1) / std::sqrt(static_cast<double>(fit.n_tail));
  fit.alpha_err_bootstrap = std::nan("");
  fit.xmin_err_bootstrap = std::nan("");
  if (!full) return fit;
  if (p.error_resamples > 0) bootstrap_errors(x, p, fit);
  compare_exponential(tail, p, fit);
  compare_lognormal(tail, p, fit);
  return fit;
}

BValue b_value(std::span<const double> energies, double energy_c) {
  BValue b;
  b.energy_c = energy_c;
  if (!(energy_c > 0)) {
    b.reason = "energy of completeness must be > 0 (got " + exact_text(energy_c) + ")";
    return b;
  }
  b.m_c = (2.0 / 3.0) * std::log10(energy_c);
  double sum = 0;
  for (double e : energies)
    if (std::isfinite(e) && e >= energy_c) {
      sum += (2.0 / 3.0) * std::log10(e);
      ++b.n;
    }
  if (b.n < 2) {
    b.reason = std::to_string(b.n) + " energy drops at or above the energy of completeness: at least 2 are needed";
    return b;
  }
  const double excess = sum / static_cast<double>(b.n) - b.m_c;
  if (!(excess > 0)) {
    b.reason = "every energy drop equals the energy of completeness";
    return b;
  }
  b.b = std::log10(std::exp(1.0)) / excess;
  b.b_err = b.b / std::sqrt(static_cast<double>(b.n));
  b.fitted = true;
  return b;
}

EventSamples event_samples(const std::vector<Event>& events, double energy_scale) {
  EventSamples s;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const Event& e = events[k];
    s.abs_dn_C.push_back(std::abs(e.dn_C));
    if (e.energy_drop > 0) s.energy_drop.push_back(e.energy_drop * energy_scale);
    s.duration.push_back(e.duration);
    if (k + 1 < events.size()) s.waiting_time.push_back(events[k + 1].t_minus - e.t_minus);
  }
  return s;
}

std::vector<SweepPoint> threshold_sweep(std::span<const double> time, std::span<const double> strain,
                                        std::span<const double> n_C, std::span<const double> rho_EE,
                                        const IncrementParams& inc, const DetectParams& det, const StatsParams& p) {
  p.validate();
  std::vector<SweepPoint> out;
  for (double t : p.sweep) {
    DetectParams d = det;
    d.threshold = t;
    const DetectResult r = detect_events(time, strain, n_C, rho_EE, inc, d);
    SweepPoint sp;
    sp.threshold = t;
    sp.n_events = r.events.size();
    sp.fit = fit_power_law(event_samples(r.events, 1.0).abs_dn_C, p, false);
    out.push_back(sp);
  }
  return out;
}

}  // namespace quakes
