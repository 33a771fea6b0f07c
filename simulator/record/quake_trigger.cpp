#include "simulator/record/quake_trigger.h"

#include <algorithm>
#include <cmath>

namespace sim {
namespace {

double median_of(std::vector<double>& v) {
  const std::size_t n = v.size(), h = n / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h), v.end());
  const double hi = v[h];
  if (n % 2) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(h));
  return 0.5 * (lo + hi);
}

}  // namespace

int QuakeTrigger::feed(double strain, double n_C) {
  if (m_samples == 0) m_first_strain = strain;
  ++m_samples;
  if (m_lag == 0 && m_samples == 2) {
    const double dgamma = strain - m_first_strain;
    m_lag = dgamma > 0 ? std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(m_p.dt_q / dgamma))) : 1;
  }
  m_nc.push_back(n_C);
  if (m_lag == 0 || m_nc.size() <= m_lag) return 0;
  while (m_nc.size() > m_lag + 1) m_nc.pop_front();
  const double dn = m_nc.back() - m_nc.front();
  int fired = 0;
  if (static_cast<std::int64_t>(m_dn.size()) >= m_p.warmup) {
    std::vector<double> v(m_dn.begin(), m_dn.end());
    m_median = median_of(v);
    for (double& x : v) x = std::abs(x - m_median);
    m_sigma = 1.4826 * median_of(v);
    const double dev = dn - m_median;
    if (m_sigma > 0 && std::abs(dev) > m_p.threshold * m_sigma) {
      const int sign = dev > 0 ? 1 : -1;
      const bool continues = sign == m_last_sign && strain - m_last_flag_strain <= m_p.merge_gap + m_p.dt_q;
      if (!continues) {
        fired = sign;
        ++m_events;
      }
      m_last_sign = sign;
      m_last_flag_strain = strain;
    }
  }
  m_dn.push_back(dn);
  while (static_cast<std::int64_t>(m_dn.size()) > m_p.history) m_dn.pop_front();
  return fired;
}

}  // namespace sim
