// simulator/parallel/step_choice.h -- whether a step runs on all threads or on the calling
// thread alone: the pool's answer to another process holding a core, as a function of the
// step times it is fed (no clock here, so that tests can feed it any pattern).
//
// When another process holds a core, a worker can lose its core for a whole time slice
// (milliseconds, some tens of steps) in the middle of a pass, and the step waits for it. So
// the steps come in periods. A period starts with kProbe steps on the calling thread alone
// and kProbe with all threads. The first kWarm of each half are not counted: their data is
// still in the other core's cache, and a new engine's first steps are slow anyway. (Counted,
// they made the probe choose all threads under contention in 5 of the 15 periods of a bench
// run.) The rest of the period keeps the one with the smaller mean time per step, of the
// steps the caller calls plain (no list build, no statistics) when both halves had some, else
// of all steps.
//
// A probe of some 5 ms can fall inside one time slice in which the other process waits, and
// then all threads look as fast as one. So the steps on all threads after the probe are
// watched in windows of kWindow (plain ones, or all as the probe compared), and kSlowWindows
// windows in a row whose means are more than kSlack times the probe's one-thread mean end
// them for the rest of the period. On this project's 2-core VM without contention, single
// windows reached 1.2-1.9 times the one-thread mean now and then, never two in a row; under a
// spinning process, the probes' steps on two threads took 1.5 to 2 times those on one.
//
// Each period that ends on one thread is followed by one twice as long (up to kMaxPeriod), so
// that sustained contention costs little probing; one that ends on all threads by one of
// kPeriod.
#pragma once

#include <algorithm>
#include <cstdint>

namespace sim {

class StepChoice {
 public:
  static constexpr std::int64_t kPeriod = 2048;     // steps of a period after all threads won
  static constexpr std::int64_t kMaxPeriod = 32768;  // the longest, after one thread kept winning
  static constexpr std::int64_t kProbe = 64;       // steps of each probe half
  static constexpr std::int64_t kWarm = 8;         // of them not counted
  static constexpr std::int64_t kWindow = 64;      // steps of a watched window
  static constexpr double kSlack = 1.25;           // a window slower than this, times one thread's mean, is slow
  static constexpr int kSlowWindows = 2;           // slow windows in a row that end all threads' steps

  // Whether the step about to begin runs on the calling thread alone.
  bool serial() const {
    if (m_step < kProbe) return true;
    if (m_step < 2 * kProbe) return false;
    return m_prefer_serial;
  }

  // The step that ran as serial() said took `seconds`; plain: no list build, no statistics.
  void done(double seconds, bool plain) {
    const bool serial_step = serial();
    (serial_step ? m_steps_serial : m_steps_parallel)++;
    if (m_step < 2 * kProbe) {
      if (m_step % kProbe >= kWarm) {
        Probe& h = serial_step ? m_serial : m_parallel;
        h.add(seconds, plain);
      }
      if (m_step == 2 * kProbe - 1) decide();
    } else if (!serial_step && m_watch) {
      watch(seconds, plain);
    }
    if (++m_step >= m_period) {
      m_step = 0;
      m_period = m_next_period;
    }
  }

  std::int64_t steps_serial() const { return m_steps_serial; }
  std::int64_t steps_parallel() const { return m_steps_parallel; }
  // Windows of steps on all threads that were ended for being slower than one thread.
  std::int64_t windows_ended() const { return m_windows_ended; }

 private:
  // Seconds and counts of one probe half: [0] plain steps, [1] all steps.
  struct Probe {
    double seconds[2] = {0, 0};
    std::int64_t count[2] = {0, 0};
    void add(double s, bool plain) {
      for (int k = plain ? 0 : 1; k < 2; ++k) {
        seconds[k] += s;
        ++count[k];
      }
    }
    double mean(int k) const { return seconds[k] / static_cast<double>(count[k]); }
  };

  void decide() {
    const int k = (m_serial.count[0] > 0 && m_parallel.count[0] > 0) ? 0 : 1;
    m_watch = false;
    if (m_serial.count[k] > 0 && m_parallel.count[k] > 0) {
      m_prefer_serial = m_serial.mean(k) < m_parallel.mean(k);
      m_next_period = m_prefer_serial ? std::min(2 * m_period, kMaxPeriod) : kPeriod;
      m_watch = !m_prefer_serial;
      m_watch_plain = k == 0;
      m_serial_mean = m_serial.mean(k);
      m_window_seconds = 0;
      m_window_count = 0;
      m_slow_windows = 0;
    }
    m_serial = Probe{};
    m_parallel = Probe{};
  }

  void watch(double seconds, bool plain) {
    if (m_watch_plain && !plain) return;
    m_window_seconds += seconds;
    if (++m_window_count < kWindow) return;
    const bool slow = m_window_seconds > kSlack * m_serial_mean * static_cast<double>(m_window_count);
    m_slow_windows = slow ? m_slow_windows + 1 : 0;
    if (m_slow_windows == kSlowWindows) {
      m_prefer_serial = true;
      m_next_period = std::min(2 * m_period, kMaxPeriod);
      m_watch = false;
      ++m_windows_ended;
    }
    m_window_seconds = 0;
    m_window_count = 0;
  }

  std::int64_t m_step = 0;  // steps done in the current period
  std::int64_t m_period = kPeriod, m_next_period = kPeriod;
  bool m_prefer_serial = false;
  Probe m_serial, m_parallel;
  // watching the steps on all threads after a probe they won
  bool m_watch = false, m_watch_plain = true;
  double m_serial_mean = 0, m_window_seconds = 0;
  std::int64_t m_window_count = 0;
  int m_slow_windows = 0;  // consecutive windows slower than kSlack times one thread
  std::int64_t m_steps_serial = 0, m_steps_parallel = 0, m_windows_ended = 0;
};

}  // namespace sim
