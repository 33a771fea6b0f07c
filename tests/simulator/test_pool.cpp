// The thread pool of the force passes: every task and every per-thread part runs exactly
// once per pass, for any thread count and wait policy, across many passes in a row.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "simulator/parallel/pool.h"

using namespace sim;

TEST(WorkerPool, EveryTaskRunsOncePerPass) {
  for (int nt : {1, 2, 3, 4})
    for (double spin : {0.0, 50.0}) {
      WorkerPool pool(nt, spin);
      pool.set_adaptive(false);
      std::vector<std::atomic<int>> hits(37);
      for (int pass = 0; pass < 500; ++pass) {
        pool.begin_step();
        const std::size_t n = 1 + static_cast<std::size_t>(pass % 37);
        pool.run(n, [&](std::size_t t) { hits[t].fetch_add(1); });
        pool.end_step(true);
      }
      // task t exists in the passes with n > t
      for (std::size_t t = 0; t < hits.size(); ++t) {
        int expected = 0;
        for (int pass = 0; pass < 500; ++pass) expected += (1 + pass % 37) > static_cast<int>(t);
        EXPECT_EQ(hits[t].load(), expected) << nt << " threads, spin " << spin << ", task " << t;
      }
      EXPECT_EQ(pool.steps_serial(), nt == 1 ? 500 : 0);
    }
}

TEST(WorkerPool, EveryPartRunsOncePerPassAndMostlyOnItsOwnThread) {
  for (int nt : {1, 2, 3}) {
    WorkerPool pool(nt, 50.0);
    pool.set_adaptive(false);
    std::vector<std::atomic<int>> hits(static_cast<std::size_t>(nt));
    std::vector<std::thread::id> owner(static_cast<std::size_t>(nt));
    std::atomic<int> same{0};
    for (int pass = 0; pass < 300; ++pass) {
      pool.begin_step();
      pool.run_per_thread([&](std::size_t t) {
        hits[t].fetch_add(1);
        if (pass == 0) owner[t] = std::this_thread::get_id();
        else if (owner[t] == std::this_thread::get_id()) same.fetch_add(1);
      });
      // a dynamic pass in between must not disturb the next per-thread pass
      pool.run(5, [&](std::size_t) {});
      pool.end_step(true);
    }
    for (int t = 0; t < nt; ++t) EXPECT_EQ(hits[static_cast<std::size_t>(t)].load(), 300) << nt << " threads";
    // part 0 always runs on the caller; the others on their own thread unless the caller took over
    EXPECT_GT(same.load(), 0);
  }
}

TEST(WorkerPool, AdaptiveModeProbesBothAndCountsEveryStep) {
  WorkerPool pool(2, 50.0);
  const std::int64_t steps = 3 * WorkerPool::kPeriod;
  std::atomic<long> work{0};
  for (std::int64_t s = 0; s < steps; ++s) {
    pool.begin_step();
    pool.run(4, [&](std::size_t) { work.fetch_add(1); });
    pool.end_step(true);
  }
  EXPECT_EQ(work.load(), 4 * steps);
  EXPECT_EQ(pool.steps_serial() + pool.steps_parallel(), steps);
  // each period starts with kProbe steps on the calling thread and kProbe on all threads; a
  // period is kPeriod steps, or twice the last one after the calling thread alone won, so
  // 3 kPeriod steps hold at least two periods' starts
  EXPECT_GE(pool.steps_serial(), 2 * WorkerPool::kProbe);
  EXPECT_GE(pool.steps_parallel(), 2 * WorkerPool::kProbe);
}

// StepChoice fed made-up step times: a step on all threads takes `par` seconds, one on the
// calling thread alone `ser`, each as a function of the step's index. Returns the choice.
namespace {

template <class Ser, class Par>
StepChoice feed(std::int64_t steps, Ser ser, Par par, bool plain = true) {
  StepChoice c;
  for (std::int64_t s = 0; s < steps; ++s) c.done(c.serial() ? ser(s) : par(s), plain);
  return c;
}

}  // namespace

TEST(StepChoice, AllThreadsWhenFasterAndOneWhenSlower) {
  const std::int64_t steps = 4 * StepChoice::kPeriod;
  const auto one = [](std::int64_t) { return 1.0; };
  const auto faster = [](std::int64_t) { return 0.6; };
  const auto slower = [](std::int64_t) { return 1.8; };
  // faster on all threads: every period starts afresh, so one thread runs the probes only
  const StepChoice a = feed(steps, one, faster);
  EXPECT_EQ(a.steps_serial(), 4 * StepChoice::kProbe);
  EXPECT_EQ(a.steps_serial() + a.steps_parallel(), steps);
  // slower: periods of 2048, 4096, then 8192 (cut short): three probes on all threads
  const StepChoice b = feed(steps, one, slower);
  EXPECT_EQ(b.steps_parallel(), 3 * StepChoice::kProbe);
  // the same without plain steps (statistics every step): compared over all steps
  EXPECT_EQ(feed(steps, one, slower, false).steps_parallel(), 3 * StepChoice::kProbe);
  EXPECT_EQ(feed(steps, one, faster, false).steps_serial(), 4 * StepChoice::kProbe);
}

TEST(StepChoice, SlowFirstStepsDoNotDecide) {
  // a new engine's first 8 steps (here 20 times as slow) fall in the uncounted kWarm steps of
  // the one-thread half; all threads are slower afterwards, so one thread must win the probe
  static_assert(StepChoice::kWarm >= 8);
  const auto ser = [](std::int64_t s) { return s < 8 ? 20.0 : 1.0; };
  const auto par = [](std::int64_t) { return 1.2; };
  const StepChoice c = feed(StepChoice::kPeriod, ser, par);
  EXPECT_EQ(c.steps_parallel(), StepChoice::kProbe);
}

TEST(StepChoice, ContentionAfterAWonProbeEndsTheStepsOnAllThreads) {
  // all threads faster during the probe, then (another process takes a core) twice as slow:
  // two slow windows in a row end them, the rest of the period runs on one thread
  const std::int64_t w = StepChoice::kWindow;
  const std::int64_t slow_from = 2 * StepChoice::kProbe + 2 * w;  // at the start of a window
  const auto par = [&](std::int64_t s) { return s < slow_from ? 0.6 : 2.0; };
  const StepChoice c = feed(StepChoice::kPeriod, [](std::int64_t) { return 1.0; }, par);
  EXPECT_EQ(c.windows_ended(), 1);
  // (the windows are counted from the probe's end)
  const std::int64_t ended_at = slow_from + StepChoice::kSlowWindows * w;
  EXPECT_EQ(c.steps_parallel(), ended_at - StepChoice::kProbe);
  // one slow window alone (a hiccup) does not end them
  const auto hiccup = [&](std::int64_t s) { return s >= slow_from && s < slow_from + 10 ? 20.0 : 0.6; };
  const StepChoice h = feed(StepChoice::kPeriod, [](std::int64_t) { return 1.0; }, hiccup);
  EXPECT_EQ(h.windows_ended(), 0);
  EXPECT_EQ(h.steps_serial(), StepChoice::kProbe);
}
