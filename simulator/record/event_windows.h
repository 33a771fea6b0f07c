// simulator/record/event_windows.h -- full snapshots kept only around the quakes.
//
// With output.event_snapshot_every > 0 a snapshot is taken at that dense cadence during the
// shear stage, but held in memory: a ring of the snapshots of the last event_window_before
// strain. When the online trigger (quake_trigger.h) fires, the held snapshots go to the record
// tagged with a new window id, and every dense snapshot after them too, until the strain has
// passed the trigger's by event_window_after (a trigger inside an open window extends it).
// Held snapshots older than the ring's span are dropped, unless they are also periodic ones
// (output.snapshot_every): those are written, untagged (-1), when they leave the ring, so that
// the record's snapshots stay in step order.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <utility>
#include <vector>

#include "formats/record.h"
#include "simulator/record/quake_trigger.h"

namespace sim {

struct EventWindowParams {
  std::int64_t every = 0;  // steps between held snapshots; 0 = no event windows
  double before = 0.006;   // strain kept before a trigger
  double after = 0.004;    // strain written after it
};

class EventWindows {
 public:
  EventWindows(const EventWindowParams& w, const TriggerParams& t) : m_w(w), m_trigger(t) {}

  bool active() const { return m_w.every > 0; }
  bool wants_snapshot(std::int64_t step) const { return m_w.every > 0 && step % m_w.every == 0; }
  // Out is formats::RecordWriter or formats::AsyncRecordWriter (append_snapshot).
  // A shear-stage sample: the trigger's test, and a window opened or extended when it fires.
  template <class Out>
  void on_sample(double strain, double n_C, Out& out) {
    if (!fire(strain, n_C)) return;
    for (Held& h : m_ring) {
      h.s.window = m_current;
      out.append_snapshot(std::move(h.s));
    }
    m_ring.clear();
  }
  // A snapshot of the shear stage (dense, periodic or both): written into an open window, or held.
  template <class Out>
  void on_snapshot(formats::Snapshot&& s, bool periodic, Out& out) {
    if (m_current >= 0 && s.strain <= m_open_until) {
      s.window = m_current;
      out.append_snapshot(std::move(s));
      return;
    }
    m_current = -1;
    m_ring.push_back({std::move(s), periodic});
    const double oldest = m_ring.back().s.strain - m_w.before;
    while (!m_ring.empty() && m_ring.front().s.strain < oldest) {
      if (m_ring.front().periodic)
        out.append_snapshot(std::move(m_ring.front().s));  // window -1
      else if (m_spare.size() < kSpares)
        m_spare.push_back(std::move(m_ring.front().s));
      m_ring.pop_front();
    }
  }
  // A snapshot dropped from the ring, for the next one to be filled into: in a steady run the
  // held snapshots then cost no allocation (fresh pages of a megabyte each, otherwise). Empty
  // when there is none.
  formats::Snapshot reuse() {
    if (m_spare.empty()) return {};
    formats::Snapshot s = std::move(m_spare.back());
    m_spare.pop_back();
    return s;
  }
  // The end of the run: periodic snapshots still held are written.
  template <class Out>
  void finish(Out& out) {
    for (Held& h : m_ring)
      if (h.periodic) out.append_snapshot(std::move(h.s));
    m_ring.clear();
  }

  // For a checkpoint: copies of the held snapshots, window -1 for periodic ones, -2 for the others.
  std::vector<formats::Snapshot> held() const;
  // For a resume: the trigger and the windows brought to the checkpoint's state by the shear
  // samples up to it (the same decisions as the run made), then the held snapshots put back.
  void replay(const std::vector<double>& strain, const std::vector<double>& n_C);
  void restore_held(std::vector<formats::Snapshot>&& held);

  std::int64_t windows() const { return m_next; }
  const QuakeTrigger& trigger() const { return m_trigger; }

 private:
  // The trigger's test of a sample; true when it opens a new window.
  bool fire(double strain, double n_C);
  struct Held {
    formats::Snapshot s;
    bool periodic;
  };
  EventWindowParams m_w;
  QuakeTrigger m_trigger;
  std::deque<Held> m_ring;
  static constexpr std::size_t kSpares = 2;
  std::vector<formats::Snapshot> m_spare;
  std::int64_t m_current = -1, m_next = 0;
  double m_open_until = -std::numeric_limits<double>::infinity();
};

}  // namespace sim
