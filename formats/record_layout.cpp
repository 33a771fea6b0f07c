// formats/record_layout.cpp -- the record's layout on disk: creating it from the schema table,
// and opening an existing record against that table (shared by the writer and the reader).
#include "formats/record_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <utility>

#include "formats/h5.h"
#include "formats/parameters.h"

namespace formats::detail {
// Chunk sizes aim at 32-200 KiB of raw data per chunk.
constexpr hsize_t kSampleChunkRows = 4096;
constexpr hsize_t kFrameChunkRows = 256;
constexpr hsize_t kContactChunkRows = 8192;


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

namespace {

// /flushed_counts, opened into d and validated: the rows every reader may trust.
Counts read_flushed_counts(h5::File& f, h5::Dataset& d) {
  d = f.open_dataset(kRecordDatasets[kDsFlushedCounts].path);
  d.check_type(kRecordDatasets[kDsFlushedCounts].type);
  const std::vector<hsize_t> dims = d.dims();
  if (dims != std::vector<hsize_t>{3}) d.fail("shape " + h5::dims_text(dims) + ", expected (3)");
  const auto c = d.read_all<std::int64_t>();
  if (c[0] < 0 || c[1] < 0 || c[2] < 0)
    d.fail("negative counts {" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + "}");
  return {static_cast<hsize_t>(c[0]), static_cast<hsize_t>(c[1]), static_cast<hsize_t>(c[2])};
}

}  // namespace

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

  // The counts first: a live writer (SWMR) extends the datasets before it writes the counts,
  // so datasets opened after reading them are at least that long (opened before, their
  // cached extents could be older than the counts).
  r.counts = read_flushed_counts(f, r.ds[kDsFlushedCounts]);
  for (std::size_t k = 0; k < kRecordDatasetCount; ++k) {
    if (k == kDsFlushedCounts) continue;
    if (k >= kDsFirstOptional && !f.exists(kRecordDatasets[k].path)) continue;  // an older record
    r.ds[k] = f.open_dataset(kRecordDatasets[k].path);
    r.ds[k].check_type(kRecordDatasets[k].type);
  }
  h.id = r.ds[kDsId].read_all<std::int64_t>();
  const hsize_t n = h.id.size();
  if (n == 0) r.ds[kDsId].fail("no particles");
  if (h.n_mobile < 0 || static_cast<hsize_t>(h.n_mobile) > n)
    f.fail(std::string(kGroupParticles) + " attribute " + kAttrNMobile + ": expected a value in [0, " +
           std::to_string(n) + "], found " + std::to_string(h.n_mobile));


  for (std::size_t k = 0; k < kRecordDatasetCount; ++k)
    if (r.ds[k].valid()) check_rows(r.ds[k], kRecordDatasets[k].shape, n, r.counts);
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
  // Each count is bounded by the rows left, so the running sum stays <= the flushed count and
  // cannot overflow (counts near INT64_MAX did: undefined behaviour, found by review of the
  // fuzz/fuzz_record edits).
  const auto total = static_cast<std::int64_t>(r.counts.contacts);
  std::int64_t expect = 0;
  for (hsize_t k = 0; k < nf; ++k) {
    if (r.contact_offset[k] != expect || r.contact_count[k] < 0 || r.contact_count[k] > total - expect)
      r.ds[kDsContactOffset].fail("snapshot " + std::to_string(k) + ": offset " + std::to_string(r.contact_offset[k]) +
                                  " and count " + std::to_string(r.contact_count[k]) + ", expected offset " +
                                  std::to_string(expect) + " and a count in [0, " + std::to_string(total - expect) +
                                  "] (" + kRecordDatasets[kDsFlushedCounts].path + " says " +
                                  std::to_string(total) + " contact rows)");
    expect += r.contact_count[k];
  }
  if (static_cast<hsize_t>(expect) != r.counts.contacts)
    r.ds[kDsContactCount].fail("the counts add up to " + std::to_string(expect) + " contact rows, " +
                               kRecordDatasets[kDsFlushedCounts].path + " says " + std::to_string(r.counts.contacts));
  return r;
}

void fill_optional(h5::Dataset& d, std::size_t k, hsize_t rows) {
  if (k != kDsSnapWindow) throw std::logic_error("fill_optional: no default for dataset " + std::to_string(k));
  const std::vector<std::int64_t> periodic(rows, -1);
  d.append(periodic.data(), rows);
}

// Length of the prefix of a non-decreasing step sequence with step <= last_step.
hsize_t kept_rows(const std::vector<std::int64_t>& steps, std::int64_t last_step) {
  return static_cast<hsize_t>(std::upper_bound(steps.begin(), steps.end(), last_step) - steps.begin());
}

void sync_parent_dir(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  h5::sync_path(dir.empty() ? "." : dir.string(), "the directory");
}

}  // namespace formats::detail
