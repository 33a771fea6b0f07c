#include "simulator/record/event_windows.h"

#include <algorithm>
#include <utility>

namespace sim {

void EventWindows::on_sample(double strain, double n_C, formats::RecordWriter& out) {
  if (m_trigger.feed(strain, n_C) == 0) return;
  if (m_current >= 0 && strain <= m_open_until) {
    m_open_until = std::max(m_open_until, strain + m_w.after);
    return;
  }
  m_current = m_next++;
  m_open_until = strain + m_w.after;
  for (Held& h : m_ring) {
    h.s.window = m_current;
    out.append_snapshot(h.s);
  }
  m_ring.clear();
}

void EventWindows::on_snapshot(formats::Snapshot&& s, bool periodic, formats::RecordWriter& out) {
  if (m_current >= 0 && s.strain <= m_open_until) {
    s.window = m_current;
    out.append_snapshot(s);
    return;
  }
  m_current = -1;
  m_ring.push_back({std::move(s), periodic});
  const double oldest = m_ring.back().s.strain - m_w.before;
  while (!m_ring.empty() && m_ring.front().s.strain < oldest) {
    if (m_ring.front().periodic) out.append_snapshot(m_ring.front().s);  // window -1
    m_ring.pop_front();
  }
}

void EventWindows::finish(formats::RecordWriter& out) {
  for (const Held& h : m_ring)
    if (h.periodic) out.append_snapshot(h.s);
  m_ring.clear();
}

}  // namespace sim
