#include "formats/record.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>

#include "formats/h5.h"
#include "formats/parameters.h"

namespace formats {
namespace {

// Sample rows are buffered and appended this many at a time: every append touches the
// clock's three datasets and one per observable, the cost to amortise. Chunk sizes aim at 32-200 KiB of raw data per chunk.
constexpr std::size_t kSampleBlock = 256;
constexpr hsize_t kSampleChunkRows = 4096;
constexpr hsize_t kFrameChunkRows = 256;
constexpr hsize_t kContactChunkRows = 8192;

struct Counts {
  hsize_t samples = 0;
  hsize_t frames = 0;
  hsize_t contacts = 0;
};

bool is_time_dependent(Shape s) {
  return s == Shape::kS || s == Shape::kF || s == Shape::kFN3 || s == Shape::kC || s == Shape::kC3;
}

hsize_t count_for(Shape s, const Counts& c) {
  switch (s) {
    case Shape::kS: return c.samples;
    case Shape::kF:
    case Shape::kFN3: return c.frames;
    case Shape::kC:
    case Shape::kC3: return c.contacts;
    default: return 0;
  }
}

// Full expected dims of a fixed dataset, or the trailing dims of a time-dependent one.
std::vector<hsize_t> fixed_dims(Shape s, hsize_t n) {
  switch (s) {
    case Shape::kThree: return {3};
    case Shape::kN: return {n};
    case Shape::kN3: return {n, 3};
    default: return {};
  }
}

std::vector<hsize_t> row_shape(Shape s, hsize_t n) {
  switch (s) {
    case Shape::kFN3: return {n, 3};
    case Shape::kC3: return {3};
    default: return {};
  }
}

hsize_t chunk_rows(Shape s) {
  switch (s) {
    case Shape::kS: return kSampleChunkRows;
    case Shape::kFN3: return 1;
    case Shape::kC:
    case Shape::kC3: return kContactChunkRows;
    default: return kFrameChunkRows;
  }
}

void describe(h5::Dataset& d, const char* unit, const char* description) {
  d.set_string_attr(kAttrUnit, unit);
  d.set_string_attr(kAttrDescription, description);
}

[[noreturn]] void header_error(const std::string& path, const std::string& what) {
  throw FormatError(path + ": record header: " + what);
}

void validate_header(const std::string& path, const RecordHeader& h) {
  const std::size_t n = h.id.size();
  if (n == 0) header_error(path, "no particles (id is empty)");
  if (h.type.size() != n)
    header_error(path, "type has " + std::to_string(h.type.size()) + " entries, expected " + std::to_string(n) +
                           " (the size of id)");
  if (h.radius.size() != n)
    header_error(path, "radius has " + std::to_string(h.radius.size()) + " entries, expected " + std::to_string(n) +
                           " (the size of id)");
  if (h.n_mobile < 0 || static_cast<std::size_t>(h.n_mobile) > n)
    header_error(path, "n_mobile must be in [0, " + std::to_string(n) + "] (got " + std::to_string(h.n_mobile) + ")");
  if (!(std::isfinite(h.box_x) && h.box_x > 0) || !(std::isfinite(h.box_y) && h.box_y > 0))
    header_error(path, "box_x and box_y must be finite and > 0 (got " + std::to_string(h.box_x) + ", " +
                           std::to_string(h.box_y) + ")");
  const std::string problem = parameter_problem(h.parameters);
  if (!problem.empty()) header_error(path, problem);
}

// Writes the whole layout of a fresh record: every group, attribute and dataset exists
// afterwards, so that SWMR writing (which forbids creating objects) can start.
void create_layout(h5::File& f, const RecordHeader& h) {
  const hsize_t n = h.id.size();
  f.set_string_attr(kAttrSchemaName, kRecordSchemaName);
  f.set_int_attr(kAttrSchemaVersion, kRecordSchemaVersion, DType::kInt32);
  {
    h5::Group g = f.create_group(kGroupH5md);
    g.set_int_array_attr(kAttrH5mdVersion, {kH5mdVersion[0], kH5mdVersion[1]}, DType::kInt32);
  }
  {
    h5::Group g = f.create_group(kGroupCreator);
    g.set_string_attr(kAttrName, h.creator);
    g.set_string_attr(kAttrVersion, h.creator_version);
  }
  {
    h5::Group g = f.create_group(kGroupAuthor);
    g.set_string_attr(kAttrName, kAuthorName);
  }
  {
    h5::Group params = f.create_group(kGroupParameters, true);
    params.set_string_attr(kAttrConfigText, h.config_text);
    std::map<std::string, h5::Group> sections;
    for (const auto& p : h.parameters) {
      auto it = sections.find(p.section);
      if (it == sections.end()) it = sections.emplace(p.section, params.create_group(p.section, true)).first;
      it->second.set_string_attr(p.key, p.value);
      it->second.set_string_attr(p.key + kUnitSuffix, p.unit);
    }
  }
  {
    h5::Group g = f.create_group(kGroupParticles);
    g.set_int_attr(kAttrNMobile, h.n_mobile, DType::kInt64);
  }
  {
    h5::Group g = f.create_group(kGroupBox);
    g.set_int_attr(kAttrDimension, 3, DType::kInt32);
    g.set_string_array_attr(kAttrBoundary, std::vector<std::string>(kBoxBoundary.begin(), kBoxBoundary.end()));
  }
  for (std::size_t k = 0; k < kRecordDatasetCount; ++k) {
    const DatasetSpec& s = kRecordDatasets[k];
    h5::Dataset d = is_time_dependent(s.shape)
                        ? f.create_extendible(s.path, s.type, row_shape(s.shape, n), chunk_rows(s.shape))
                        : f.create_fixed(s.path, s.type, fixed_dims(s.shape, n));
    describe(d, s.unit, s.description);
    switch (k) {
      case kDsBoxEdges: {
        const double edges[3] = {h.box_x, h.box_y, 0.0};
        d.write_all(edges, 3);
        break;
      }
      case kDsId: d.write_all(h.id.data(), h.id.size()); break;
      case kDsSpecies: d.write_all(h.type.data(), h.type.size()); break;
      case kDsRadius: d.write_all(h.radius.data(), h.radius.size()); break;
      case kDsFlushedCounts: {
        const std::int64_t zero[3] = {0, 0, 0};
        d.write_all(zero, 3);
        break;
      }
      default: break;
    }
  }
  for (std::size_t k = 0; k < kObsCount; ++k) {
    h5::Dataset d = f.create_extendible(observable_path(k, "value"), DType::kFloat64, {}, kSampleChunkRows);
    describe(d, kObservables[k].unit, kObservables[k].description);
    f.link(kRecordDatasets[kDsSampleStep].path, observable_path(k, "step"));
    f.link(kRecordDatasets[kDsSampleTime].path, observable_path(k, "time"));
  }
  for (const LinkSpec& l : kRecordLinks) f.link(kRecordDatasets[l.target].path, l.path);
}

void check_schema(const h5::File& f) {
  if (!f.has_attribute(kAttrSchemaName))
    f.fail(std::string("not a shearsim record: root attribute '") + kAttrSchemaName + "' is missing (expected '" +
           kRecordSchemaName + "')");
  const std::string name = f.string_attr(kAttrSchemaName);
  if (name != kRecordSchemaName) {
    std::string hint;
    if (name == kCheckpointSchemaName) hint = "; this is a checkpoint, read it with read_checkpoint";
    f.fail(std::string(kAttrSchemaName) + ": expected '" + kRecordSchemaName + "', found '" + name + "'" + hint);
  }
  if (!f.has_attribute(kAttrSchemaVersion))
    f.fail(std::string("root attribute '") + kAttrSchemaVersion + "' is missing (expected " +
           std::to_string(kRecordSchemaVersion) + ")");
  const std::int64_t version = f.int_attr(kAttrSchemaVersion);
  if (version != kRecordSchemaVersion)
    f.fail(std::string(kAttrSchemaVersion) + ": expected " + std::to_string(kRecordSchemaVersion) + ", found " +
           std::to_string(version) + " (this build reads " + kRecordSchemaName + " version " +
           std::to_string(kRecordSchemaVersion) + " only)");
}

// A record opened for reading, validated against the schema table. Shared by RecordReader
// and RecordWriter::resume, which copies from it.
struct OpenRecord {
  h5::File file;
  RecordHeader header;
  Counts counts;
  std::array<h5::Dataset, kRecordDatasetCount> ds;
  std::array<h5::Dataset, kObsCount> obs;
  std::vector<std::int64_t> snap_step, contact_offset, contact_count;
};

void read_parameters(const h5::File& f, RecordHeader& h) {
  h5::Group params = f.open_group(kGroupParameters);
  h.config_text = params.string_attr(kAttrConfigText);
  h.parameters = read_parameter_groups(params);
}

void check_rows(const h5::Dataset& d, Shape shape, hsize_t n, const Counts& c) {
  const std::vector<hsize_t> dims = d.dims();
  if (!is_time_dependent(shape)) {
    const std::vector<hsize_t> want = fixed_dims(shape, n);
    if (dims != want) d.fail("shape " + h5::dims_text(dims) + ", expected " + h5::dims_text(want) + " " + shape_name(shape));
    return;
  }
  const std::vector<hsize_t> tail = row_shape(shape, n);
  const hsize_t need = count_for(shape, c);
  if (dims.size() != tail.size() + 1 || !std::equal(tail.begin(), tail.end(), dims.begin() + 1)) {
    std::vector<hsize_t> want{need};
    want.insert(want.end(), tail.begin(), tail.end());
    d.fail("shape " + h5::dims_text(dims) + ", expected " + h5::dims_text(want) + " " + shape_name(shape));
  }
  if (dims[0] < need)
    d.fail("truncated: " + std::to_string(dims[0]) + " rows, but " + kRecordDatasets[kDsFlushedCounts].path +
           " says " + std::to_string(need) + " were flushed");
}

OpenRecord open_record(const std::string& path) {
  OpenRecord r;
  r.file = h5::File::open_read(path);
  check_schema(r.file);
  h5::File& f = r.file;
  RecordHeader& h = r.header;
  {
    h5::Group creator = f.open_group(kGroupCreator);
    h.creator = creator.string_attr(kAttrName);
    h.creator_version = creator.string_attr(kAttrVersion);
  }
  read_parameters(f, h);
  h.n_mobile = f.open_group(kGroupParticles).int_attr(kAttrNMobile);

  for (std::size_t k = 0; k < kRecordDatasetCount; ++k) {
    r.ds[k] = f.open_dataset(kRecordDatasets[k].path);
    r.ds[k].check_type(kRecordDatasets[k].type);
  }
  h.id = r.ds[kDsId].read_all<std::int64_t>();
  const hsize_t n = h.id.size();
  if (n == 0) r.ds[kDsId].fail("no particles");
  if (h.n_mobile < 0 || static_cast<hsize_t>(h.n_mobile) > n)
    f.fail(std::string(kGroupParticles) + " attribute " + kAttrNMobile + ": expected a value in [0, " +
           std::to_string(n) + "], found " + std::to_string(h.n_mobile));

  const std::vector<hsize_t> counts_dims = r.ds[kDsFlushedCounts].dims();
  if (counts_dims != std::vector<hsize_t>{3})
    r.ds[kDsFlushedCounts].fail("shape " + h5::dims_text(counts_dims) + ", expected (3)");
  const auto counts = r.ds[kDsFlushedCounts].read_all<std::int64_t>();
  if (counts[0] < 0 || counts[1] < 0 || counts[2] < 0)
    r.ds[kDsFlushedCounts].fail("negative counts {" + std::to_string(counts[0]) + ", " + std::to_string(counts[1]) +
                                ", " + std::to_string(counts[2]) + "}");
  r.counts = {static_cast<hsize_t>(counts[0]), static_cast<hsize_t>(counts[1]), static_cast<hsize_t>(counts[2])};

  for (std::size_t k = 0; k < kRecordDatasetCount; ++k) check_rows(r.ds[k], kRecordDatasets[k].shape, n, r.counts);
  for (std::size_t k = 0; k < kObsCount; ++k) {
    if (k >= kObsFirstOptional && !f.exists(observable_path(k, "value"))) continue;  // an older record
    r.obs[k] = f.open_dataset(observable_path(k, "value"));
    r.obs[k].check_type(DType::kFloat64);
    check_rows(r.obs[k], Shape::kS, n, r.counts);
    for (const char* field : {"step", "time"}) {
      h5::Dataset clock = f.open_dataset(observable_path(k, field));
      check_rows(clock, Shape::kS, n, r.counts);
    }
  }
  for (const LinkSpec& l : kRecordLinks) check_rows(f.open_dataset(l.path), kRecordDatasets[l.target].shape, n, r.counts);

  h.type = r.ds[kDsSpecies].read_all<std::int32_t>();
  h.radius = r.ds[kDsRadius].read_all<double>();
  const auto edges = r.ds[kDsBoxEdges].read_all<double>();
  h.box_x = edges[0];
  h.box_y = edges[1];

  const hsize_t nf = r.counts.frames;
  r.snap_step = r.ds[kDsSnapStep].read_rows<std::int64_t>(0, nf);
  r.contact_offset = r.ds[kDsContactOffset].read_rows<std::int64_t>(0, nf);
  r.contact_count = r.ds[kDsContactCount].read_rows<std::int64_t>(0, nf);
  std::int64_t expect = 0;
  for (hsize_t k = 0; k < nf; ++k) {
    if (r.contact_offset[k] != expect || r.contact_count[k] < 0)
      r.ds[kDsContactOffset].fail("snapshot " + std::to_string(k) + ": offset " + std::to_string(r.contact_offset[k]) +
                                  " and count " + std::to_string(r.contact_count[k]) + ", expected offset " +
                                  std::to_string(expect) + " and a count >= 0");
    expect += r.contact_count[k];
  }
  if (static_cast<hsize_t>(expect) != r.counts.contacts)
    r.ds[kDsContactCount].fail("the counts add up to " + std::to_string(expect) + " contact rows, " +
                               kRecordDatasets[kDsFlushedCounts].path + " says " + std::to_string(r.counts.contacts));
  return r;
}

// Length of the prefix of a non-decreasing step sequence with step <= last_step.
hsize_t kept_rows(const std::vector<std::int64_t>& steps, std::int64_t last_step) {
  return static_cast<hsize_t>(std::upper_bound(steps.begin(), steps.end(), last_step) - steps.begin());
}

void sync_parent_dir(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  h5::sync_path(dir.empty() ? "." : dir.string(), "the directory");
}

}  // namespace

// =======================================================================================
// Writer

struct RecordWriter::Impl {
  std::string path;
  h5::File file;
  std::array<h5::Dataset, kRecordDatasetCount> ds;  // time-dependent ones and the counts
  std::array<h5::Dataset, kObsCount> obs;
  hsize_t n_particles = 0;
  Counts written;  // complete rows in the file (samples: not counting the buffer)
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

std::unique_ptr<RecordWriter> RecordWriter::resume(const std::string& path, std::int64_t last_step) {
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
    h5::File dst = h5::File::create(tmp);
    create_layout(dst, src.header);
    for (std::size_t k = 0; k < kRecordDatasetCount; ++k) {
      const DatasetSpec& s = kRecordDatasets[k];
      if (!is_time_dependent(s.shape)) continue;
      h5::Dataset d = dst.open_dataset(s.path);
      d.append_rows_from(src.ds[k], count_for(s.shape, keep));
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
  need("position", s.position.size(), 3 * n, "3 N");
  need("velocity", s.velocity.size(), 3 * n, "3 N");
  need("spin", s.spin.size(), 3 * n, "3 N");
  need("cj", s.cj.size(), m, "M = size of ci");
  need("delta", s.delta.size(), m, "M = size of ci");
  need("f_n", s.f_n.size(), m, "M = size of ci");
  need("e_n", s.e_n.size(), m, "M = size of ci");
  need("sliding", s.sliding.size(), m, "M = size of ci");
  need("f_t", s.f_t.size(), 3 * m, "3 M");
  need("xi", s.xi.size(), 3 * m, "3 M");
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
  w.ds[kDsPosition].append(s.position.data(), 1);
  w.ds[kDsVelocity].append(s.velocity.data(), 1);
  w.ds[kDsAngularVelocity].append(s.spin.data(), 1);
  w.ds[kDsContactOffset].append(&offset, 1);
  w.ds[kDsContactCount].append(&count, 1);
  w.ds[kDsContactI].append(s.ci.data(), m);
  w.ds[kDsContactJ].append(s.cj.data(), m);
  w.ds[kDsContactDelta].append(s.delta.data(), m);
  w.ds[kDsContactFN].append(s.f_n.data(), m);
  w.ds[kDsContactFT].append(s.f_t.data(), m);
  w.ds[kDsContactXi].append(s.xi.data(), m);
  w.ds[kDsContactEN].append(s.e_n.data(), m);
  w.ds[kDsContactSliding].append(s.sliding.data(), m);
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

// =======================================================================================
// Reader

struct RecordReader::Impl {
  OpenRecord rec;
  std::map<std::pair<std::string, std::string>, std::size_t> param_index;
};

RecordReader::RecordReader(const std::string& path) : m_impl(std::make_unique<Impl>()) {
  m_impl->rec = open_record(path);
  const auto& params = m_impl->rec.header.parameters;
  for (std::size_t k = 0; k < params.size(); ++k) m_impl->param_index[{params[k].section, params[k].key}] = k;
}

RecordReader::~RecordReader() = default;

const RecordHeader& RecordReader::header() const { return m_impl->rec.header; }

std::size_t RecordReader::n_samples() const { return m_impl->rec.counts.samples; }

Series RecordReader::observable(const std::string& name) const {
  const OpenRecord& r = m_impl->rec;
  std::size_t k = 0;
  while (k < kObsCount && name != kObservables[k].name) ++k;
  if (k == kObsCount) {
    std::string valid;
    for (const auto& o : kObservables) valid += (valid.empty() ? "" : ", ") + std::string(o.name);
    r.file.fail("unknown observable '" + name + "'; valid names: " + valid +
                " (the protocol stage is read with sample_stage())");
  }
  if (!r.obs[k].valid())
    r.file.fail("this record has no observable '" + name + "' (" + observable_path(k, "value") +
                "): it was written by a shearsim older than that observable");
  Series s;
  s.step = r.ds[kDsSampleStep].read_rows<std::int64_t>(0, r.counts.samples);
  s.time = r.ds[kDsSampleTime].read_rows<double>(0, r.counts.samples);
  s.value = r.obs[k].read_rows<double>(0, r.counts.samples);
  return s;
}

std::vector<std::int32_t> RecordReader::sample_stage() const {
  const OpenRecord& r = m_impl->rec;
  return r.ds[kDsStage].read_rows<std::int32_t>(0, r.counts.samples);
}

std::size_t RecordReader::n_snapshots() const { return m_impl->rec.counts.frames; }

std::vector<std::int64_t> RecordReader::snapshot_steps() const { return m_impl->rec.snap_step; }

Snapshot RecordReader::snapshot(std::size_t k) const {
  const OpenRecord& r = m_impl->rec;
  if (k >= r.counts.frames)
    r.file.fail("snapshot index " + std::to_string(k) + " out of range: the file has " +
                std::to_string(r.counts.frames) + " snapshots");
  Snapshot s;
  s.step = r.snap_step[k];
  s.time = r.ds[kDsSnapTime].read_rows<double>(k, 1)[0];
  s.strain = r.ds[kDsSnapStrain].read_rows<double>(k, 1)[0];
  s.position = r.ds[kDsPosition].read_rows<double>(k, 1);
  s.velocity = r.ds[kDsVelocity].read_rows<double>(k, 1);
  s.spin = r.ds[kDsAngularVelocity].read_rows<double>(k, 1);
  const hsize_t first = static_cast<hsize_t>(r.contact_offset[k]), m = static_cast<hsize_t>(r.contact_count[k]);
  s.ci = r.ds[kDsContactI].read_rows<std::int64_t>(first, m);
  s.cj = r.ds[kDsContactJ].read_rows<std::int64_t>(first, m);
  s.delta = r.ds[kDsContactDelta].read_rows<double>(first, m);
  s.f_n = r.ds[kDsContactFN].read_rows<double>(first, m);
  s.f_t = r.ds[kDsContactFT].read_rows<double>(first, m);
  s.xi = r.ds[kDsContactXi].read_rows<double>(first, m);
  s.e_n = r.ds[kDsContactEN].read_rows<double>(first, m);
  s.sliding = r.ds[kDsContactSliding].read_rows<std::uint8_t>(first, m);
  return s;
}

const Parameter& RecordReader::parameter(const std::string& section, const std::string& key) const {
  auto it = m_impl->param_index.find({section, key});
  if (it == m_impl->param_index.end()) {
    std::string sections;
    for (const auto& p : m_impl->rec.header.parameters)
      if (sections.find("[" + p.section + "]") == std::string::npos) sections += " [" + p.section + "]";
    m_impl->rec.file.fail("parameter [" + section + "] " + key + " not found; sections present:" +
                          (sections.empty() ? std::string(" none") : sections));
  }
  return m_impl->rec.header.parameters[it->second];
}

}  // namespace formats
