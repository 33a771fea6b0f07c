#include "simulator/parallel/pool.h"

#include <algorithm>
#include <chrono>

namespace sim {

namespace {

constexpr std::uint64_t kExhausted = 0xffffffffu;  // next-task value of a closed pass

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Spins until pred() holds or spin_us have passed; returns pred().
template <class Pred>
bool spin_until(Pred pred, double spin_us) {
  if (spin_us <= 0) return pred();
  const double t_end = now_seconds() + 1e-6 * spin_us;
  for (unsigned it = 1;; ++it) {
    if (pred()) return true;
    if ((it & 63) == 0 && now_seconds() > t_end) return pred();
    cpu_relax();
  }
}

}  // namespace

WorkerPool::WorkerPool(int n_threads, double spin_us) : m_n_threads(n_threads < 1 ? 1 : n_threads), m_spin_us(spin_us) {
  if (m_n_threads > 32) m_n_threads = 32;  // the claim mask of per-thread passes
  m_part_time.resize(static_cast<std::size_t>(m_n_threads));
  for (int k = 1; k < m_n_threads; ++k) m_workers.emplace_back([this, k] { worker_loop(static_cast<std::size_t>(k)); });
}

WorkerPool::~WorkerPool() {
  m_stop.store(true, std::memory_order_seq_cst);
  m_pass_seq.fetch_add(1, std::memory_order_seq_cst);
  m_idle.wake();
  for (auto& t : m_workers) t.join();
}

void WorkerPool::worker_loop(std::size_t index) {
  std::uint32_t seen = m_pass_seq.load(std::memory_order_acquire);
  for (;;) {
    // (m_stop too: a worker that starts only after the pool is being destroyed must not sleep)
    auto changed = [&] {
      return m_pass_seq.load(std::memory_order_seq_cst) != seen || m_stop.load(std::memory_order_seq_cst);
    };
    if (!spin_until(changed, m_spin_us)) m_idle.wait(changed);
    if (m_stop.load(std::memory_order_acquire)) return;
    seen = m_pass_seq.load(std::memory_order_acquire);
    if (!m_per_thread.load(std::memory_order_acquire)) {
      take_tasks(seen);
    } else if (claim_part(seen, index)) {
      const double t0 = now_seconds();
      (*m_task.load(std::memory_order_relaxed))(index);
      m_part_time[index].seconds[m_slot.load(std::memory_order_relaxed)] += now_seconds() - t0;
      if (m_done.fetch_add(1, std::memory_order_seq_cst) + 1 == static_cast<std::size_t>(m_n_threads))
        m_waiting.wake();
    }
  }
}

bool WorkerPool::claim_part(std::uint32_t pass, std::size_t t) {
  std::uint64_t v = m_claimed.load(std::memory_order_acquire);
  const std::uint64_t bit = std::uint64_t{1} << t;
  for (;;) {
    if (static_cast<std::uint32_t>(v >> 32) != pass || (v & bit)) return false;
    if (m_claimed.compare_exchange_weak(v, v | bit, std::memory_order_acq_rel, std::memory_order_acquire)) return true;
  }
}

void WorkerPool::run_per_thread(const std::function<void(std::size_t)>& part, int slot) {
  const auto nt = static_cast<std::size_t>(m_n_threads);
  if (m_workers.empty() || m_serial_step) {
    for (std::size_t t = 0; t < nt; ++t) part(t);
    return;
  }
  const std::uint32_t pass = m_pass_seq.load(std::memory_order_relaxed) + 1;
  m_task.store(&part, std::memory_order_relaxed);
  m_done.store(0, std::memory_order_relaxed);
  m_per_thread.store(true, std::memory_order_relaxed);
  m_slot.store(slot, std::memory_order_relaxed);
  m_claimed.store(static_cast<std::uint64_t>(pass) << 32, std::memory_order_release);
  m_pass_seq.store(pass, std::memory_order_seq_cst);
  m_idle.wake();
  std::size_t mine = 0;
  for (std::size_t t = 0; t < nt; ++t)
    if (claim_part(pass, t)) {
      const double t0 = now_seconds();
      part(t);
      // a part taken over from a late thread counts as that thread's (it was its share)
      m_part_time[t].seconds[slot] += now_seconds() - t0;
      ++mine;
    }
  const std::size_t all = nt;
  m_done.fetch_add(mine, std::memory_order_seq_cst);
  auto all_done = [&] { return m_done.load(std::memory_order_seq_cst) == all; };
  if (!spin_until(all_done, m_spin_us)) m_waiting.wait(all_done);
}

void WorkerPool::take_tasks(std::uint32_t pass) {
  std::uint64_t v = m_work.load(std::memory_order_acquire);
  for (;;) {
    if (static_cast<std::uint32_t>(v >> 32) != pass) return;  // a later pass has begun
    const std::uint64_t t = v & 0xffffffffu;
    if (t >= m_n_tasks.load(std::memory_order_relaxed)) return;
    if (!m_work.compare_exchange_weak(v, v + 1, std::memory_order_acq_rel, std::memory_order_acquire)) continue;
    (*m_task.load(std::memory_order_relaxed))(static_cast<std::size_t>(t));
    if (m_done.fetch_add(1, std::memory_order_seq_cst) + 1 == m_n_tasks.load(std::memory_order_relaxed))
      m_waiting.wake();
    v = m_work.load(std::memory_order_acquire);
  }
}

void WorkerPool::run(std::size_t n_tasks, const std::function<void(std::size_t)>& task) {
  if (m_workers.empty() || m_serial_step || n_tasks <= 1) {
    for (std::size_t t = 0; t < n_tasks; ++t) task(t);
    return;
  }
  const std::uint32_t pass = m_pass_seq.load(std::memory_order_relaxed) + 1;
  // Close the previous pass first: a thread still holding its last counter value must fail
  // to claim once the task count below changes (see take_tasks).
  m_work.store((static_cast<std::uint64_t>(pass - 1) << 32) | kExhausted, std::memory_order_seq_cst);
  m_task.store(&task, std::memory_order_relaxed);
  m_n_tasks.store(n_tasks, std::memory_order_relaxed);
  m_done.store(0, std::memory_order_relaxed);
  m_per_thread.store(false, std::memory_order_relaxed);
  m_work.store(static_cast<std::uint64_t>(pass) << 32, std::memory_order_release);
  m_pass_seq.store(pass, std::memory_order_seq_cst);
  m_idle.wake();
  take_tasks(pass);
  auto all_done = [&] { return m_done.load(std::memory_order_seq_cst) == n_tasks; };
  if (!spin_until(all_done, m_spin_us)) m_waiting.wait(all_done);
  m_work.store((static_cast<std::uint64_t>(pass) << 32) | kExhausted, std::memory_order_seq_cst);
}

std::vector<double> WorkerPool::part_seconds(int slot) const {
  std::vector<double> s;
  for (const PartTime& p : m_part_time) s.push_back(p.seconds[slot]);
  return s;
}

void WorkerPool::reset_part_seconds() {
  for (PartTime& p : m_part_time)
    for (double& x : p.seconds) x = 0;
}

void WorkerPool::begin_step() {
  if (m_workers.empty())
    m_serial_step = true;
  else
    m_serial_step = m_adaptive && m_choice.serial();
  m_step_start = now_seconds();
}

void WorkerPool::end_step(bool plain) {
  if (!m_workers.empty() && m_adaptive) m_choice.done(now_seconds() - m_step_start, plain);
  (m_serial_step ? m_steps_serial : m_steps_parallel)++;
}

}  // namespace sim
