#include "simulator/record/event_windows.h"

#include <algorithm>
#include <utility>

namespace sim {

bool EventWindows::fire(double strain, double n_C) {
  if (m_trigger.feed(strain, n_C) == 0) return false;
  if (m_current >= 0 && strain <= m_open_until) {
    m_open_until = std::max(m_open_until, strain + m_w.after);
    return false;
  }
  m_current = m_next++;
  m_open_until = strain + m_w.after;
  return true;
}

std::vector<formats::Snapshot> EventWindows::held() const {
  std::vector<formats::Snapshot> v;
  for (const Held& h : m_ring) {
    v.push_back(h.s);
    v.back().window = h.periodic ? -1 : -2;
  }
  return v;
}

void EventWindows::replay(const std::vector<double>& strain, const std::vector<double>& n_C) {
  for (std::size_t k = 0; k < strain.size() && k < n_C.size(); ++k) fire(strain[k], n_C[k]);
}

void EventWindows::restore_held(std::vector<formats::Snapshot>&& held) {
  m_ring.clear();
  for (formats::Snapshot& s : held) {
    const bool periodic = s.window == -1;
    s.window = -1;
    m_ring.push_back({std::move(s), periodic});
  }
}

}  // namespace sim
