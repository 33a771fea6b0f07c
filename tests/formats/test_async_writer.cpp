// tests/formats/test_async_writer.cpp -- AsyncRecordWriter: the same file as RecordWriter
// byte for byte, durable at flush(), a worker's error reported to the producer, and a tiny
// queue budget that still lands every item in order.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>

#include "formats/async_record_writer.h"
#include "formats/record.h"
#include "formats_test_util.h"
#include "record_test_data.h"

using namespace formats;
using namespace formatstest::data;
using formatstest::expect_format_error;
using formatstest::TempDir;
using Mode = AsyncRecordWriter::Mode;

namespace {

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Steps 0..last of the synthetic run with a flush every 150 steps, then close.
template <class Writer>
void write_run(Writer& w, std::int64_t last) {
  for (std::int64_t s = 0; s <= last; ++s) {
    write_step(w, s);
    if (s % 150 == 149) w.flush();
  }
  w.close();
}

// Runs f from the start of a clock second until one run ends within that second (at most 5
// tries); false if none did.
template <class F>
bool within_one_second(F&& f) {
  for (int attempt = 0; attempt < 5; ++attempt) {
    const std::time_t t = std::time(nullptr);
    while (std::time(nullptr) == t) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    f();
    if (std::time(nullptr) == t + 1) return true;
  }
  return false;
}

// Snapshot steps of the synthetic run 0..last (write_step: every 10 steps).
std::vector<std::int64_t> snapshot_steps(std::int64_t last) {
  std::vector<std::int64_t> v;
  for (std::int64_t s = 0; s <= last; s += 10) v.push_back(s);
  return v;
}

}  // namespace

// HDF5 stamps objects with the time in seconds (records keep object time tracking on: two
// records written a second apart differ in about 800 bytes), so each pair of files is written
// within one clock second (skipped where the build is too slow for that).
TEST(AsyncRecordWriter, WritesTheSameBytesAsTheSynchronousWriter) {
  TempDir dir;
  const std::string sync = dir.file("sync.h5");
  auto write_sync = [&] {
    RecordWriter w(sync, make_header());
    write_run(w, 299);  // more than one sample block (256 rows)
  };
  for (const Mode mode : {Mode::kThreaded, Mode::kSynchronous}) {
    const std::string other = dir.file(mode == Mode::kThreaded ? "threaded.h5" : "pass.h5");
    const bool same_second = within_one_second([&] {
      write_sync();
      AsyncRecordWriter w(std::make_unique<RecordWriter>(other, make_header()), mode);
      EXPECT_EQ(w.mode(), mode);
      write_run(w, 299);
    });
    if (!same_second) GTEST_SKIP() << "could not write two records within one clock second";
    const std::string a = file_bytes(sync);
    ASSERT_FALSE(a.empty());
    EXPECT_TRUE(a == file_bytes(other)) << other << ": other bytes than " << sync;
  }
}

// A resumed record continued through the worker reads back as the straight run.
TEST(AsyncRecordWriter, ContinuesAResumedRecord) {
  TempDir dir;
  const std::string path = dir.file("resumed.h5");
  {
    AsyncRecordWriter w(std::make_unique<RecordWriter>(path, make_header()));
    for (std::int64_t s = 0; s <= 340; ++s) write_step(w, s);
  }
  {
    AsyncRecordWriter w(RecordWriter::resume(path, 300));
    for (std::int64_t s = 301; s <= 400; ++s) write_step(w, s);
  }
  RecordReader r(path);
  ASSERT_EQ(r.n_samples(), 401u);
  EXPECT_EQ(r.snapshot_steps(), snapshot_steps(400));
  const Series nc = r.observable(kObservables[kNC].name);
  for (std::int64_t s = 0; s <= 400; ++s) {
    EXPECT_EQ(nc.step[static_cast<std::size_t>(s)], s);
    EXPECT_EQ(nc.value[static_cast<std::size_t>(s)], sample_row(s)[kNC]);
  }
  expect_snapshot_eq(r.snapshot(40), make_snapshot(400));
}

// flush() returns once the data is on disk: a writer killed right after it leaves a record
// that holds everything up to the flush (what a checkpoint taken then relies on).
TEST(AsyncRecordWriter, FlushedDataSurvivesAKill) {
  TempDir dir;
  const std::string path = dir.file("killed.h5");
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      AsyncRecordWriter w(std::make_unique<RecordWriter>(path, make_header()));
      for (std::int64_t s = 0; s <= 300; ++s) write_step(w, s);
      w.flush();
      for (std::int64_t s = 301; s <= 900; ++s) write_step(w, s);  // queued, never flushed
      ::raise(SIGKILL);
    } catch (...) {
    }
    ::_exit(2);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exit status " << WEXITSTATUS(status);
  RecordReader r(path);
  EXPECT_EQ(r.n_samples(), 301u);
  EXPECT_EQ(r.snapshot_steps(), snapshot_steps(300));
}

// A snapshot of the wrong size fails in the worker; the producer's next call throws that
// error, every call after it too, and nothing queued after the bad snapshot is written.
TEST(AsyncRecordWriter, WorkerErrorReachesTheProducerAndStopsTheWriting) {
  TempDir dir;
  const std::string path = dir.file("bad.h5");
  {
    AsyncRecordWriter w(std::make_unique<RecordWriter>(path, make_header()));
    for (std::int64_t s = 0; s <= 20; ++s) write_step(w, s);
    Snapshot bad = make_snapshot(30);
    bad.position.pop_back();
    w.append_snapshot(bad);
    // these may go into the queue before the worker meets the bad snapshot; none is written
    for (std::int64_t s = 21; s <= 40; ++s) {
      const auto row = sample_row(s);
      try {
        w.append_sample(s, 1e-5 * s, row.data(), 0);
      } catch (const FormatError&) {
        break;
      }
    }
    const std::initializer_list<const char*> msg = {"bad.h5", "snapshot at step 30", "position has 20 values, expected 21"};
    expect_format_error([&] { w.flush(); }, msg);
    expect_format_error([&] { w.append_snapshot(make_snapshot(40)); }, msg);
    expect_format_error([&] { w.close(); }, msg);
    expect_format_error([&] { w.flush(); }, {"bad.h5", "flush after close()"});
  }
  RecordReader r(path);  // closed as RecordWriter closes after a refused snapshot
  EXPECT_EQ(r.n_samples(), 21u);
  EXPECT_EQ(r.snapshot_steps(), snapshot_steps(20));
}

// An error no call rethrew is printed by the destructor, once.
TEST(AsyncRecordWriter, DestructorReportsAnErrorNoCallSaw) {
  TempDir dir;
  testing::internal::CaptureStderr();
  {
    AsyncRecordWriter w(std::make_unique<RecordWriter>(dir.file("late.h5"), make_header()));
    w.append_snapshot(make_snapshot(10));
    w.append_snapshot(make_snapshot(0));  // steps must not decrease
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("formats: writing record failed: "), std::string::npos) << err;
  EXPECT_NE(err.find("step 0: step precedes the previous snapshot's step 10"), std::string::npos) << err;
  EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line expected: " << err;
  EXPECT_EQ(RecordReader(dir.file("late.h5")).n_snapshots(), 1u);
}

// With a budget of one byte the queue holds one item at a time (an item larger than the
// budget goes in alone); with three snapshots' worth, never more than that. Every sample and
// snapshot lands, in order.
TEST(AsyncRecordWriter, SmallBudgetBlocksTheProducerAndLosesNothing) {
  TempDir dir;
  const Snapshot big = make_snapshot(1000);
  for (const std::size_t budget : {std::size_t{1}, std::size_t{3 * 2048}}) {
    const std::string path = dir.file("budget" + std::to_string(budget) + ".h5");
    std::size_t peak = 0;
    {
      AsyncRecordWriter w(std::make_unique<RecordWriter>(path, make_header()), Mode::kThreaded, budget);
      for (std::int64_t s = 0; s <= 1500; ++s) write_step(w, s);
      w.flush();
      peak = w.peak_queued_bytes();
    }
    EXPECT_GT(peak, 0u);
    EXPECT_LE(peak, std::max<std::size_t>(budget, 2048)) << "budget " << budget;  // a snapshot here is < 2 kB
    RecordReader r(path);
    ASSERT_EQ(r.n_samples(), 1501u);
    const Series nc = r.observable(kObservables[kNC].name);
    for (std::int64_t s = 0; s <= 1500; ++s) ASSERT_EQ(nc.step[static_cast<std::size_t>(s)], s);
    EXPECT_EQ(r.snapshot_steps(), snapshot_steps(1500));
    expect_snapshot_eq(r.snapshot(100), big);
  }
}
