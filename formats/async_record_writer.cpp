// formats/async_record_writer.cpp -- AsyncRecordWriter: the queue, its worker, and the
// synchronous pass-through.
#include "formats/async_record_writer.h"

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <variant>

#include "formats/h5.h"

namespace formats {

namespace {

struct Sample {
  std::int64_t step = 0;
  double time = 0;
  std::int32_t stage = 0;
  std::array<double, kObsCount> values{};
};
struct Flush {};
struct Close {
  bool report = false;  // close(): RecordWriter::close, its error rethrown; else ~RecordWriter reports
};
using Item = std::variant<Flush, Sample, Snapshot, Close>;

struct Queued {
  Item item;
  std::size_t bytes = 0;  // counted against the budget until the item is written
};

// The memory a queued snapshot holds.
std::size_t bytes_of(const Snapshot& s) {
  std::size_t n = sizeof(Queued);
  const auto add = [&](RecordDataset, const char*, const auto& v) { n += v.capacity() * sizeof(v[0]); };
  for_each_particle_field(s, add);
  for_each_contact_field(s, add);
  return n;
}

}  // namespace

struct AsyncRecordWriter::Impl {
  std::unique_ptr<RecordWriter> writer;  // once the worker runs: touched by the worker only
  std::string path;
  Mode mode = Mode::kThreaded;
  std::size_t budget = kDefaultQueueBytes;
  bool closed = false;  // close() or the destructor has begun (producer side)

  std::mutex m;  // guards the members below
  std::condition_variable work_cv;  // the worker waits for an item
  std::condition_variable done_cv;  // the producer waits for room or for an item to be done
  std::deque<Queued> queue;
  std::size_t queued_bytes = 0;  // of the items queued or being written
  std::size_t peak_bytes = 0;
  std::uint64_t pushed = 0, finished = 0;  // items queued, items done (written or skipped)
  std::exception_ptr error;  // the worker's first failure
  bool error_seen = false;   // rethrown to the producer at least once
  std::thread worker;

  [[noreturn]] void rethrow() {
    error_seen = true;
    std::rethrow_exception(error);
  }

  void check_open(const char* what) const {
    if (closed) throw FormatError(path + ": " + what + " after close()");
  }

  // Queues item once there is room; returns its number. refuse: rethrow an earlier failure
  // instead (every call but the final Close).
  std::uint64_t push(Item item, std::size_t bytes, bool refuse = true) {
    std::unique_lock lk(m);
    done_cv.wait(lk, [&] { return error || queued_bytes == 0 || queued_bytes + bytes <= budget; });
    if (error && refuse) rethrow();
    queue.push_back({std::move(item), bytes});
    queued_bytes += bytes;
    peak_bytes = std::max(peak_bytes, queued_bytes);
    const std::uint64_t seq = ++pushed;
    lk.unlock();
    work_cv.notify_one();
    return seq;
  }

  // Waits until item seq is done; rethrows a failure of it or of an item before it.
  void wait_done(std::uint64_t seq) {
    std::unique_lock lk(m);
    done_cv.wait(lk, [&] { return finished >= seq; });
    if (error) rethrow();
  }

  void write(Item& item) {
    std::visit(
        [&](auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, Sample>)
            writer->append_sample(x.step, x.time, x.values.data(), x.stage);
          else if constexpr (std::is_same_v<T, Snapshot>)
            writer->append_snapshot(x);
          else if constexpr (std::is_same_v<T, Flush>)
            writer->flush();
          else if (x.report)
            writer->close();
        },
        item);
  }

  // The worker: items in order until a Close, after which the RecordWriter is destroyed here.
  void run() {
    h5::quiet_errors();  // per thread where HDF5 is thread-safe
    for (bool last = false; !last;) {
      std::unique_lock lk(m);
      work_cv.wait(lk, [&] { return !queue.empty(); });
      Queued q = std::move(queue.front());
      queue.pop_front();
      const bool skip = error != nullptr;  // nothing more is written after a failure
      lk.unlock();
      std::exception_ptr failure;
      if (!skip) {
        try {
          write(q.item);
        } catch (...) {
          failure = std::current_exception();
        }
      }
      last = std::holds_alternative<Close>(q.item);
      if (last) writer.reset();  // closes quietly after a failure, as RecordWriter's destructor does
      q.item = Flush{};          // frees a snapshot's arrays before its bytes are given back
      lk.lock();
      if (failure && !error) error = failure;
      queued_bytes -= q.bytes;
      ++finished;
      lk.unlock();
      done_cv.notify_all();
    }
  }

  // Everything queued is written, the record closed and the worker joined.
  void stop(bool report) {
    closed = true;
    push(Close{report}, sizeof(Queued), false);
    worker.join();
  }
};

AsyncRecordWriter::AsyncRecordWriter(std::unique_ptr<RecordWriter> w, Mode mode, std::size_t max_queued_bytes)
    : m_impl(std::make_unique<Impl>()) {
  if (!w) throw FormatError("AsyncRecordWriter: no RecordWriter given");
  Impl& a = *m_impl;
  a.path = w->path();
  a.writer = std::move(w);
  a.mode = mode;
  a.budget = max_queued_bytes;
  if (mode == Mode::kThreaded) a.worker = std::thread([&a] { a.run(); });
}

AsyncRecordWriter::~AsyncRecordWriter() {
  Impl& a = *m_impl;
  if (a.mode == Mode::kSynchronous || !a.worker.joinable()) return;  // ~RecordWriter closes and reports
  a.stop(false);
  if (!a.error || a.error_seen) return;
  try {
    std::rethrow_exception(a.error);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "formats: writing record failed: %s\n", e.what());
  } catch (...) {
    std::fprintf(stderr, "formats: writing record %s failed\n", a.path.c_str());
  }
}

void AsyncRecordWriter::append_sample(std::int64_t step, double time, const double* values, std::int32_t stage) {
  Impl& a = *m_impl;
  if (a.mode == Mode::kSynchronous) return a.writer->append_sample(step, time, values, stage);
  a.check_open("append_sample");
  if (!values)  // checked here: the copy below needs them
    throw FormatError(a.path + ": append_sample: values is null (expected " + std::to_string(kObsCount) + " values)");
  Sample s{step, time, stage, {}};
  std::copy(values, values + kObsCount, s.values.begin());
  a.push(s, sizeof(Queued));
}

void AsyncRecordWriter::append_snapshot(const Snapshot& s) { append_snapshot(Snapshot(s)); }

void AsyncRecordWriter::append_snapshot(Snapshot&& s) {
  Impl& a = *m_impl;
  if (a.mode == Mode::kSynchronous) return a.writer->append_snapshot(s);
  a.check_open("append_snapshot");
  const std::size_t bytes = bytes_of(s);
  a.push(std::move(s), bytes);
}

void AsyncRecordWriter::flush() {
  Impl& a = *m_impl;
  if (a.mode == Mode::kSynchronous) return a.writer->flush();
  a.check_open("flush");
  a.wait_done(a.push(Flush{}, sizeof(Queued)));
}

void AsyncRecordWriter::close() {
  Impl& a = *m_impl;
  if (a.mode == Mode::kSynchronous) return a.writer->close();
  if (a.closed) return;
  a.stop(true);
  if (a.error) a.rethrow();
}

AsyncRecordWriter::Mode AsyncRecordWriter::mode() const { return m_impl->mode; }

RecordCounts AsyncRecordWriter::flushed_counts() const {
  std::lock_guard lk(m_impl->m);  // the worker is idle after flush(); the lock orders its writes before this read
  return m_impl->writer->flushed_counts();
}

std::size_t AsyncRecordWriter::peak_queued_bytes() const {
  std::lock_guard lk(m_impl->m);
  return m_impl->peak_bytes;
}

}  // namespace formats
