// simulator/parallel/pool.h -- the threads of the force passes.
//
// A pass is a list of tasks (fixed ranges of pairs or spheres). The calling thread and the
// pool's workers take tasks from a shared counter until none are left, so whichever thread is
// free does the next one. Every task writes its own outputs and its own partial sums, which
// the caller combines in task order: results never depend on how many threads ran or which
// thread took which task.
//
// Waiting. A worker with nothing to do spins for `spin_us` microseconds (the gap between two
// passes of one step is shorter than that), then sleeps in the kernel (futex) until the next
// pass; spin_us = 0 sleeps at once (a condition variable, so the core is free for others).
//
// Contention. When another process holds a core, a worker can be descheduled for a whole
// time slice (milliseconds) in the middle of a task, and the step waits for it. The engine
// therefore brackets each step with begin_step / end_step, the pool times the steps, and
// StepChoice (step_choice.h) decides from those times, step by step, whether the next one runs
// on all threads or on the calling thread alone. Since results do not depend on the thread
// count, switching costs nothing in reproducibility.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "simulator/parallel/step_choice.h"

namespace sim {

// Sleeping until a condition holds, without lost wake-ups: a sleeper registers before it
// checks the condition under the mutex; a waker that changed the condition wakes only when
// someone is registered (both sides sequentially consistent, so one of them sees the other).
class Sleeper {
 public:
  template <class Pred>
  void wait(Pred ready) {
    std::unique_lock<std::mutex> lock(m_mutex);
    m_sleepers.fetch_add(1, std::memory_order_seq_cst);
    m_cv.wait(lock, ready);
    m_sleepers.fetch_sub(1, std::memory_order_seq_cst);
  }
  void wake() {
    if (m_sleepers.load(std::memory_order_seq_cst) == 0) return;
    { std::lock_guard<std::mutex> lock(m_mutex); }
    m_cv.notify_all();
  }

 private:
  std::mutex m_mutex;
  std::condition_variable m_cv;
  std::atomic<int> m_sleepers{0};
};

class WorkerPool {
 public:
  // n_threads >= 1 counts the calling thread. spin_us: see above.
  explicit WorkerPool(int n_threads, double spin_us = 50.0);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int n_threads() const { return m_n_threads; }
  // Runs task(t) for every t in [0, n_tasks) and returns when all are done.
  void run(std::size_t n_tasks, const std::function<void(std::size_t)>& task);
  // Runs part(t) for every thread t in [0, n_threads): part t on thread t (0 is the caller),
  // so that successive passes over the same data stay in the same core's cache. A part whose
  // thread has not started it when the caller is done with its own is done by the caller.
  // slot (0 to kSlots - 1) names the kind of pass whose time the parts add to.
  void run_per_thread(const std::function<void(std::size_t)>& part, int slot = 0);
  static constexpr int kSlots = 2;

  // Seconds each thread spent in its parts of per-thread passes run on all threads, since the
  // last reset (for balancing the parts; see ThreadPlan).
  std::vector<double> part_seconds(int slot) const;
  void reset_part_seconds();

  // A step's passes use all threads or the calling thread alone, as chosen at begin_step.
  void begin_step();
  void end_step(bool plain);
  // Whether this step's passes run on the calling thread alone (always, without workers).
  bool serial_step() const { return m_serial_step; }
  // Steps run with all threads and with the calling thread alone.
  std::int64_t steps_parallel() const { return m_steps_parallel; }
  std::int64_t steps_serial() const { return m_steps_serial; }
  // Turns the contention probe off (always all threads), e.g. to measure raw scaling.
  void set_adaptive(bool on) { m_adaptive = on; }

  static constexpr std::int64_t kPeriod = StepChoice::kPeriod;
  static constexpr std::int64_t kProbe = StepChoice::kProbe;

 private:
  void worker_loop(std::size_t index);
  void take_tasks(std::uint32_t pass);
  // Claims part t of the per-thread pass `pass` (false: already claimed, or a later pass).
  bool claim_part(std::uint32_t pass, std::size_t t);

  int m_n_threads;
  double m_spin_us;
  bool m_adaptive = true;
  std::vector<std::thread> m_workers;
  // The current pass: m_work holds (pass number << 32) | next task, so that a thread still
  // holding an earlier pass number can never take a task of this one.
  std::atomic<const std::function<void(std::size_t)>*> m_task{nullptr};
  std::atomic<std::size_t> m_n_tasks{0};
  std::atomic<std::uint64_t> m_work{0};
  std::atomic<std::size_t> m_done{0};
  std::atomic<std::uint32_t> m_pass_seq{0};  // what sleeping workers wait on
  // Per-thread passes: (pass number << 32) | bit mask of the parts claimed.
  std::atomic<bool> m_per_thread{false};
  std::atomic<std::uint64_t> m_claimed{0};
  struct alignas(64) PartTime {
    double seconds[kSlots] = {};
  };
  std::atomic<int> m_slot{0};
  std::vector<PartTime> m_part_time;  // one cache line per thread
  std::atomic<bool> m_stop{false};
  Sleeper m_idle;     // workers waiting for a pass
  Sleeper m_waiting;  // the caller waiting for the pass to end
  // adaptive choice between all threads and the calling thread alone
  bool m_serial_step = false;  // this step runs on the calling thread alone
  StepChoice m_choice;
  std::int64_t m_steps_parallel = 0, m_steps_serial = 0;
  double m_step_start = 0;
};

}  // namespace sim
