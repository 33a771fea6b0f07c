// formats/record_writer.cpp -- RecordWriter: a new record, or one continued after a resume.
#include "formats/record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <map>
#include <utility>

#include "formats/h5.h"
#include "formats/parameters.h"
#include "formats/record_layout.h"

namespace formats {

using namespace detail;

// =======================================================================================
// Writer

struct RecordWriter::Impl {
  std::string path;
  h5::File file;
  std::array<h5::Dataset, kRecordDatasetCount> ds;  // time-dependent ones and the counts
  std::array<h5::Dataset, kObsCount> obs;
  hsize_t n_particles = 0;
  Counts written;  // complete rows in the file (samples: not counting the buffer)
  Counts flushed;  // rows the last flush made durable
  std::vector<std::int64_t> buf_step;
  std::vector<double> buf_time;
  std::vector<std::int32_t> buf_stage;
  std::array<std::vector<double>, kObsCount> buf_obs;
  bool have_sample = false, have_snapshot = false;
  std::int64_t last_sample_step = 0, last_snapshot_step = 0;
  bool failed = false;  // a write failed half-way: refuse further appends
  bool flush_failed = false;  // a flush threw: its error has reached the caller once already
  bool closed = false;

  // Starts SWMR writing on a file whose layout exists, opens the datasets that grow and
  // cuts them to the given counts.
  void attach(const Counts& c) {
    file.start_swmr_write();
    for (std::size_t k = 0; k < kRecordDatasetCount; ++k) {
      const DatasetSpec& s = kRecordDatasets[k];
      if (!is_time_dependent(s.shape) && k != kDsFlushedCounts) continue;
      ds[k] = file.open_dataset(s.path);
      if (is_time_dependent(s.shape) && ds[k].rows() != count_for(s.shape, c)) ds[k].resize_rows(count_for(s.shape, c));
    }
    for (std::size_t k = 0; k < kObsCount; ++k) {
      if (!file.exists(observable_path(k, "value")))
        file.fail(std::string("cannot continue this record: it has no ") + observable_path(k, "value") +
                  " (written by an older shearsim; continue it with that version, or start a new record)");
      obs[k] = file.open_dataset(observable_path(k, "value"));
      if (obs[k].rows() != c.samples) obs[k].resize_rows(c.samples);
    }
    n_particles = file.open_dataset(kRecordDatasets[kDsId].path).rows();
    written = c;
  }

  void check_usable(const char* what) const {
    if (closed) throw FormatError(path + ": " + what + " after close()");
    if (failed) throw FormatError(path + ": " + what + " refused: an earlier write to this record failed");
  }

  void write_block() {
    const hsize_t n = buf_step.size();
    if (n == 0) return;
    failed = true;
    ds[kDsSampleStep].append(buf_step.data(), n);
    ds[kDsSampleTime].append(buf_time.data(), n);
    ds[kDsStage].append(buf_stage.data(), n);
    for (std::size_t k = 0; k < kObsCount; ++k) obs[k].append(buf_obs[k].data(), n);
    failed = false;
    written.samples += n;
    buf_step.clear();
    buf_time.clear();
    buf_stage.clear();
    for (auto& b : buf_obs) b.clear();
  }

  // Data first, then the counts that make it visible to readers: a kill between the two
  // leaves the previous counts, which describe data that is all on disk.
  void flush() {
    try {
      if (!failed) write_block();
      file.flush();
      const std::int64_t c[3] = {static_cast<std::int64_t>(written.samples), static_cast<std::int64_t>(written.frames),
                                 static_cast<std::int64_t>(written.contacts)};
      ds[kDsFlushedCounts].write_all(c, 3);
      file.flush();
      flushed = written;
    } catch (const FormatError&) {
      flush_failed = true;
      throw;
    }
  }

  void close() {
    if (closed) return;
    closed = true;
    flush();
    for (auto& d : ds)
      if (d.valid()) d.close();
    for (auto& d : obs)
      if (d.valid()) d.close();
    file.close();
  }
};

RecordWriter::RecordWriter(std::unique_ptr<Impl> impl) : m_impl(std::move(impl)) {}

RecordWriter::RecordWriter(const std::string& path, const RecordHeader& header) : m_impl(std::make_unique<Impl>()) {
  validate_header(path, header);
  m_impl->path = path;
  m_impl->file = h5::File::create(path);
  create_layout(m_impl->file, header);
  m_impl->attach(Counts{});
  m_impl->flush();
}

namespace {

// The rows a checkpoint says its record held: all present, none past the checkpoint's step,
// and the contact rows those of the kept snapshots. Replaces keep by them.
void check_kept(const std::string& path, const OpenRecord& src, const std::vector<std::int64_t>& sample_steps,
                std::int64_t last_step, const RecordCounts& want, Counts& keep) {
  auto refuse = [&](const std::string& why) {
    throw FormatError(path + ": this record does not belong to the checkpoint at step " + std::to_string(last_step) +
                      ": " + why + " (a record of another run, or one cut short after the checkpoint was written)");
  };
  if (want.samples < 0 || want.frames < 0 || want.contacts < 0) refuse("the checkpoint holds negative row counts");
  const Counts w{static_cast<hsize_t>(want.samples), static_cast<hsize_t>(want.frames), static_cast<hsize_t>(want.contacts)};
  if (w.samples > src.counts.samples || w.frames > src.counts.frames || w.contacts > src.counts.contacts)
    refuse("it holds " + std::to_string(src.counts.samples) + " samples, " + std::to_string(src.counts.frames) +
           " snapshots and " + std::to_string(src.counts.contacts) + " contact rows, the checkpoint expects at least " +
           std::to_string(w.samples) + ", " + std::to_string(w.frames) + " and " + std::to_string(w.contacts));
  if (w.samples > 0 && sample_steps[w.samples - 1] > last_step)
    refuse("its sample " + std::to_string(w.samples - 1) + " is at step " + std::to_string(sample_steps[w.samples - 1]));
  if (w.frames > 0 && src.snap_step[w.frames - 1] > last_step)
    refuse("its snapshot " + std::to_string(w.frames - 1) + " is at step " + std::to_string(src.snap_step[w.frames - 1]));
  const hsize_t contacts = w.frames ? static_cast<hsize_t>(src.contact_offset[w.frames - 1] + src.contact_count[w.frames - 1]) : 0;
  if (contacts != w.contacts)
    refuse("its first " + std::to_string(w.frames) + " snapshots hold " + std::to_string(contacts) +
           " contact rows, the checkpoint says " + std::to_string(w.contacts));
  keep = w;
}

}  // namespace

bool extend_cut_record(const std::string& path) {
  try {
    h5::File::open_read(path);
    return false;
  } catch (const FormatError& e) {
    const std::string m = e.what();
    const auto at = m.find("stored_eof = ");
    const auto eof_at = m.find("truncated file: eof = ");
    if (at == std::string::npos || eof_at == std::string::npos) throw;
    const unsigned long long stored = std::strtoull(m.c_str() + at + 13, nullptr, 10);
    const unsigned long long actual = std::strtoull(m.c_str() + eof_at + 22, nullptr, 10);
    if (stored <= actual || stored > actual + (std::uint64_t{1} << 30)) throw;
    std::error_code ec;
    std::filesystem::resize_file(path, stored, ec);
    if (ec) throw;
    std::fprintf(stderr, "shearsim: %s was cut at %llu bytes while being extended (a full disk or a size limit): "
                 "extended to its recorded end, %llu bytes, to keep the rows flushed before\n",
                 path.c_str(), actual, stored);
    return true;
  }
}

std::unique_ptr<RecordWriter> RecordWriter::resume(const std::string& path, std::int64_t last_step,
                                                   const RecordCounts* want) {
  // A record left by a killed SWMR writer cannot be reopened for writing (its superblock
  // still says "open by a writer"), so the kept part is copied into a fresh file that then
  // replaces the old one; the copy is also what shrinks it.
  const std::string tmp = path + ".resume.tmp";
  Counts keep;
  try {
    OpenRecord src = open_record(path);
    const auto sample_steps = src.ds[kDsSampleStep].read_rows<std::int64_t>(0, src.counts.samples);
    keep.samples = kept_rows(sample_steps, last_step);
    keep.frames = kept_rows(src.snap_step, last_step);
    keep.contacts = keep.frames ? static_cast<hsize_t>(src.contact_offset[keep.frames - 1] +
                                                       src.contact_count[keep.frames - 1])
                                : 0;
    if (want) check_kept(path, src, sample_steps, last_step, *want, keep);
    h5::File dst = h5::File::create(tmp);
    create_layout(dst, src.header);
    for (std::size_t k = 0; k < kRecordDatasetCount; ++k) {
      const DatasetSpec& s = kRecordDatasets[k];
      if (!is_time_dependent(s.shape)) continue;
      h5::Dataset d = dst.open_dataset(s.path);
      if (src.ds[k].valid())
        d.append_rows_from(src.ds[k], count_for(s.shape, keep));
      else
        fill_optional(d, k, count_for(s.shape, keep));
    }
    for (std::size_t k = 0; k < kObsCount; ++k) {
      if (!src.obs[k].valid())
        src.file.fail(std::string("cannot continue this record: it has no ") + observable_path(k, "value") +
                      " (written by an older shearsim; continue it with that version, or start a new record)");
      h5::Dataset d = dst.open_dataset(observable_path(k, "value"));
      d.append_rows_from(src.obs[k], keep.samples);
    }
    const std::int64_t c[3] = {static_cast<std::int64_t>(keep.samples), static_cast<std::int64_t>(keep.frames),
                               static_cast<std::int64_t>(keep.contacts)};
    dst.open_dataset(kRecordDatasets[kDsFlushedCounts].path).write_all(c, 3);
    dst.flush();
    dst.close();
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw FormatError(path + ": cannot replace the record by its truncated copy " + tmp);
  }
  sync_parent_dir(path);

  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file = h5::File::open_write(path);
  impl->attach(keep);
  impl->flushed = keep;
  if (keep.samples) {
    impl->have_sample = true;
    impl->last_sample_step = impl->ds[kDsSampleStep].read_rows<std::int64_t>(keep.samples - 1, 1)[0];
  }
  if (keep.frames) {
    impl->have_snapshot = true;
    impl->last_snapshot_step = impl->ds[kDsSnapStep].read_rows<std::int64_t>(keep.frames - 1, 1)[0];
  }
  return std::unique_ptr<RecordWriter>(new RecordWriter(std::move(impl)));
}

RecordWriter::~RecordWriter() {
  if (!m_impl || m_impl->closed) return;
  try {
    m_impl->close();
  } catch (const std::exception& e) {
    // After a failed write or flush the caller has that error already (a full disk fails
    // again here); report only a failure that nothing else has.
    if (!m_impl->failed && !m_impl->flush_failed) std::fprintf(stderr, "formats: closing record failed: %s\n", e.what());
  }
}

void RecordWriter::close() { m_impl->close(); }

RecordCounts RecordWriter::flushed_counts() const {
  const Counts& c = m_impl->flushed;
  return {static_cast<std::int64_t>(c.samples), static_cast<std::int64_t>(c.frames), static_cast<std::int64_t>(c.contacts)};
}

const std::string& RecordWriter::path() const { return m_impl->path; }

void RecordWriter::append_sample(std::int64_t step, double time, const double* values, std::int32_t stage) {
  Impl& w = *m_impl;
  w.check_usable("append_sample");
  if (!values) throw FormatError(w.path + ": append_sample: values is null (expected " + std::to_string(kObsCount) + " values)");
  if (w.have_sample && step < w.last_sample_step)
    throw FormatError(w.path + ": append_sample: step " + std::to_string(step) + " precedes the previous sample's step " +
                      std::to_string(w.last_sample_step) + " (steps must not decrease)");
  w.buf_step.push_back(step);
  w.buf_time.push_back(time);
  w.buf_stage.push_back(stage);
  for (std::size_t k = 0; k < kObsCount; ++k) w.buf_obs[k].push_back(values[k]);
  w.have_sample = true;
  w.last_sample_step = step;
  if (w.buf_step.size() >= kSampleBlock) w.write_block();
}

void RecordWriter::append_snapshot(const Snapshot& s) {
  Impl& w = *m_impl;
  w.check_usable("append_snapshot");
  const std::size_t n = w.n_particles, m = s.ci.size();
  auto bad = [&](const std::string& what) {
    throw FormatError(w.path + ": snapshot at step " + std::to_string(s.step) + ": " + what);
  };
  auto need = [&](const char* name, std::size_t got, std::size_t want, const char* of) {
    if (got != want)
      bad(std::string(name) + " has " + std::to_string(got) + " values, expected " + std::to_string(want) + " (" + of + ")");
  };
  for_each_particle_field(s, [&](RecordDataset, const char* name, const auto& v) { need(name, v.size(), 3 * n, "3 N"); });
  for_each_contact_field(s, [&](RecordDataset d, const char* name, const auto& v) {
    if (kRecordDatasets[d].shape == Shape::kC3)
      need(name, v.size(), 3 * m, "3 M");
    else
      need(name, v.size(), m, "M = size of ci");
  });
  for (std::size_t c = 0; c < m; ++c) {
    if (!(0 <= s.ci[c] && s.ci[c] < s.cj[c] && static_cast<std::size_t>(s.cj[c]) < n))
      bad("contact " + std::to_string(c) + " is (" + std::to_string(s.ci[c]) + ", " + std::to_string(s.cj[c]) +
          "), expected 0 <= i < j < " + std::to_string(n));
  }
  if (w.have_snapshot && s.step < w.last_snapshot_step)
    bad("step precedes the previous snapshot's step " + std::to_string(w.last_snapshot_step) + " (steps must not decrease)");

  const std::int64_t offset = static_cast<std::int64_t>(w.written.contacts), count = static_cast<std::int64_t>(m);
  w.failed = true;
  w.ds[kDsSnapStep].append(&s.step, 1);
  w.ds[kDsSnapTime].append(&s.time, 1);
  w.ds[kDsSnapStrain].append(&s.strain, 1);
  w.ds[kDsSnapWindow].append(&s.window, 1);
  for_each_particle_field(s, [&](RecordDataset d, const char*, const auto& v) { w.ds[d].append(v.data(), 1); });
  w.ds[kDsContactOffset].append(&offset, 1);
  w.ds[kDsContactCount].append(&count, 1);
  for_each_contact_field(s, [&](RecordDataset d, const char*, const auto& v) { w.ds[d].append(v.data(), m); });
  w.failed = false;
  w.written.frames += 1;
  w.written.contacts += m;
  w.have_snapshot = true;
  w.last_snapshot_step = s.step;
}

void RecordWriter::flush() {
  // Allowed after a failed append: the counts only ever cover complete rows.
  if (m_impl->closed) throw FormatError(m_impl->path + ": flush after close()");
  m_impl->flush();
}

}  // namespace formats
