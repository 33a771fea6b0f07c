// formats/async_record_writer.h -- a RecordWriter driven by a worker thread of its own, so
// that the caller (the stepping thread) only hands over copies of its data.
//
// Every call becomes an item of a FIFO queue; the one worker takes them in order and makes
// the same RecordWriter calls, in the same order, as a caller of RecordWriter would, so the
// file is the same byte for byte (HDF5's object timestamps aside). The queue is bounded by a
// byte budget: a call that would go past it waits until the worker has written enough (one
// item larger than the whole budget still goes in when the queue is empty). The worker
// sleeps on a condition variable when there is nothing to do; it never spins.
//
// HDF5 is called by one thread at a time: the RecordWriter is made by the caller before the
// worker starts, after that only the worker calls it. flush() returns when the worker has
// written and flushed everything queued and waits with an empty queue, so the caller may then
// use HDF5 itself (a checkpoint) until its next call here. (HDF5's error printing is per
// thread in a thread-safe build: the worker switches it off for itself.)
//
// Errors: an exception in the worker (FormatError: disk full, a snapshot of the wrong size)
// is kept; the worker writes nothing more (the RecordWriter is still closed, as its destructor
// would close it after such a failure), and every later call rethrows it. An error that no
// call rethrew is printed on stderr by the destructor, as RecordWriter's destructor does.
//
// Mode::kSynchronous has no thread: every call goes straight to the RecordWriter.
// One producer thread; the class is not meant to be called from several.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "formats/record.h"

namespace formats {

class AsyncRecordWriter {
 public:
  enum class Mode { kThreaded, kSynchronous };
  static constexpr std::size_t kDefaultQueueBytes = std::size_t{256} << 20;  // 256 MiB

  // Takes over w. max_queued_bytes bounds the data queued and being written (kThreaded).
  explicit AsyncRecordWriter(std::unique_ptr<RecordWriter> w, Mode mode = Mode::kThreaded,
                             std::size_t max_queued_bytes = kDefaultQueueBytes);
  // Writes what is queued, closes the record on the worker and joins it.
  ~AsyncRecordWriter();
  AsyncRecordWriter(const AsyncRecordWriter&) = delete;
  AsyncRecordWriter& operator=(const AsyncRecordWriter&) = delete;

  // As RecordWriter's; values (kObsCount of them) are copied before the call returns.
  void append_sample(std::int64_t step, double time, const double* values, std::int32_t stage);
  void append_snapshot(const Snapshot& s);  // queues a copy of s
  void append_snapshot(Snapshot&& s);       // queues s itself
  // Returns when everything queued before it is written and flushed (durable).
  void flush();
  // The rows the last flush() made durable; call it after flush(), while nothing is queued.
  RecordCounts flushed_counts() const;
  // Writes what is queued, then closes the record, throwing what failed. Later calls throw.
  void close();

  Mode mode() const;
  // The largest amount of queued data seen, bytes (for tests and measurements).
  std::size_t peak_queued_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace formats
