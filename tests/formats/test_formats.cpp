// tests/formats/test_formats.cpp -- record files: round trips, layout against the schema
// table and document, resume, refusal of wrong or damaged files, durability of a killed
// writer. Checkpoint files: test_checkpoint.cpp.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "formats/checkpoint.h"
#include "formats/h5.h"
#include "formats/record.h"
#include "formats_test_util.h"
#include "record_test_data.h"

namespace fs = std::filesystem;
using namespace formats;
using formatstest::expect_format_error;
using formatstest::TempDir;
using namespace formatstest::data;

namespace {

// Every dataset the schema names, with its full extent, as raw bytes of its native type.
std::map<std::string, std::vector<unsigned char>> dump_datasets(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  std::vector<std::string> paths;
  for (const auto& s : kRecordDatasets) paths.push_back(s.path);
  for (std::size_t k = 0; k < kObsCount; ++k)
    for (const char* field : {"step", "time", "value"}) paths.push_back(observable_path(k, field));
  for (const auto& l : kRecordLinks) paths.push_back(l.path);
  std::map<std::string, std::vector<unsigned char>> out;
  for (const auto& p : paths) {
    h5::Dataset d = f.open_dataset(p);
    std::vector<unsigned char> bytes;
    for (hsize_t x : d.dims()) {
      const auto* b = reinterpret_cast<const unsigned char*>(&x);
      bytes.insert(bytes.end(), b, b + sizeof x);
    }
    hid_t t = H5Dget_type(d.id());
    hid_t nt = H5Tget_native_type(t, H5T_DIR_ASCEND);
    hid_t sp = H5Dget_space(d.id());
    const std::size_t n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp));
    std::vector<unsigned char> data(n * H5Tget_size(nt));
    if (n) {
      EXPECT_GE(H5Dread(d.id(), nt, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0) << p;
    }
    H5Sclose(sp);
    H5Tclose(nt);
    H5Tclose(t);
    bytes.insert(bytes.end(), data.begin(), data.end());
    out[p] = std::move(bytes);
  }
  return out;
}

void write_straight(const std::string& path, std::int64_t last) {
  RecordWriter w(path, make_header());
  for (std::int64_t s = 0; s <= last; ++s) write_step(w, s);
}

}  // namespace

// ---------------------------------------------------------------------------------------

TEST(Record, RoundTrip) {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  const RecordHeader h = make_header();
  {
    RecordWriter w(path, h);
    for (std::int64_t s = 0; s < 600; ++s) write_step(w, s);  // crosses several sample blocks
    w.flush();
    write_step(w, 600);  // after the last explicit flush: the destructor flushes it
  }
  RecordReader r(path);
  const RecordHeader& g = r.header();
  EXPECT_EQ(g.creator, h.creator);
  EXPECT_EQ(g.creator_version, h.creator_version);
  EXPECT_EQ(g.config_text, h.config_text);
  ASSERT_EQ(g.parameters.size(), h.parameters.size());
  for (std::size_t k = 0; k < h.parameters.size(); ++k) {
    EXPECT_EQ(g.parameters[k].section, h.parameters[k].section);
    EXPECT_EQ(g.parameters[k].key, h.parameters[k].key);
    EXPECT_EQ(g.parameters[k].value, h.parameters[k].value);
    EXPECT_EQ(g.parameters[k].unit, h.parameters[k].unit);
  }
  EXPECT_EQ(g.id, h.id);
  EXPECT_EQ(g.type, h.type);
  EXPECT_EQ(g.radius, h.radius);
  EXPECT_EQ(g.n_mobile, h.n_mobile);
  EXPECT_EQ(g.box_x, h.box_x);
  EXPECT_EQ(g.box_y, h.box_y);

  EXPECT_EQ(r.parameter("contact", "K_N").value, "1.5e6");
  EXPECT_EQ(r.parameter("contact", "K_N").unit, "Pa");
  EXPECT_EQ(r.parameter("contact", "friction").unit, "");
  expect_format_error([&] { r.parameter("shear", "U"); }, {"[shear] U", "not found", "[scene]", "[contact]"});

  ASSERT_EQ(r.n_samples(), 601u);
  for (std::size_t k = 0; k < kObsCount; ++k) {
    const Series s = r.observable(kObservables[k].name);
    ASSERT_EQ(s.value.size(), 601u);
    for (std::int64_t i = 0; i <= 600; ++i) {
      ASSERT_EQ(s.step[i], i);
      ASSERT_EQ(s.time[i], 1e-5 * i);
      ASSERT_EQ(s.value[i], obs_value(i, k)) << kObservables[k].name << " row " << i;
    }
  }
  const auto stage = r.sample_stage();
  ASSERT_EQ(stage.size(), 601u);
  EXPECT_EQ(stage[29], 0);
  EXPECT_EQ(stage[30], 1);
  expect_format_error([&] { r.observable("n_c"); }, {"run.h5", "'n_c'", "valid names", "n_C", "rho_EE"});

  ASSERT_EQ(r.n_snapshots(), 61u);
  const auto steps = r.snapshot_steps();
  for (std::size_t k = 0; k < steps.size(); ++k) EXPECT_EQ(steps[k], static_cast<std::int64_t>(10 * k));
  bool saw_empty = false, saw_full = false;
  for (std::size_t k = 0; k < r.n_snapshots(); ++k) {
    const Snapshot got = r.snapshot(k), want = make_snapshot(10 * static_cast<std::int64_t>(k));
    expect_snapshot_eq(got, want);
    saw_empty |= want.ci.empty();
    saw_full |= want.ci.size() == 3;
  }
  EXPECT_TRUE(saw_empty && saw_full);
  expect_format_error([&] { r.snapshot(61); }, {"snapshot index 61", "61 snapshots"});
}

TEST(Record, LayoutFollowsSchemaTable) {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_straight(path, 20);
  h5::File f = h5::File::open_read(path);
  EXPECT_EQ(f.string_attr(kAttrSchemaName), kRecordSchemaName);
  EXPECT_EQ(f.int_attr(kAttrSchemaVersion), kRecordSchemaVersion);
  EXPECT_EQ(f.open_group(kGroupH5md).int_array_attr(kAttrH5mdVersion), (std::vector<std::int64_t>{1, 1}));
  EXPECT_EQ(f.open_group(kGroupAuthor).string_attr(kAttrName), kAuthorName);
  EXPECT_EQ(f.open_group(kGroupCreator).string_attr(kAttrName), "shearsim");
  h5::Group box = f.open_group(kGroupBox);
  EXPECT_EQ(box.int_attr(kAttrDimension), 3);
  EXPECT_EQ(box.string_array_attr(kAttrBoundary), (std::vector<std::string>{"periodic", "periodic", "none"}));
  EXPECT_EQ(f.open_dataset(kRecordDatasets[kDsBoxEdges].path).read_all<double>(), (std::vector<double>{0.12, 0.08, 0}));
  EXPECT_EQ(f.open_group("/parameters/scene").string_attr(std::string("phi") + kUnitSuffix), "1");
  for (const auto& s : kRecordDatasets) {
    h5::Dataset d = f.open_dataset(s.path);
    EXPECT_EQ(d.string_attr(kAttrUnit), s.unit) << s.path;
    EXPECT_EQ(d.string_attr(kAttrDescription), s.description) << s.path;
    d.check_type(s.type);
  }
  for (std::size_t k = 0; k < kObsCount; ++k)
    EXPECT_EQ(f.open_dataset(observable_path(k, "value")).string_attr(kAttrUnit), kObservables[k].unit);
  EXPECT_EQ(f.open_dataset(kRecordDatasets[kDsPosition].path).dims(), (std::vector<hsize_t>{3, kN, 3}));
  EXPECT_EQ(f.open_dataset(kRecordDatasets[kDsContactFT].path).dims(), (std::vector<hsize_t>{0 + 1 + 2, 3}));
}

TEST(Record, SchemaDocumentListsEveryPath) {
  std::ifstream in(FORMATS_SCHEMA_MD);
  ASSERT_TRUE(in) << FORMATS_SCHEMA_MD;
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& s : kRecordDatasets) EXPECT_NE(doc.find(std::string("`") + s.path + "`"), std::string::npos) << s.path;
  for (const auto& l : kRecordLinks) EXPECT_NE(doc.find(l.path), std::string::npos) << l.path;
  for (const auto& o : kObservables) EXPECT_NE(doc.find(std::string("`") + o.name + "`"), std::string::npos) << o.name;
  for (const auto& s : kCheckpointDatasets) EXPECT_NE(doc.find(std::string("`") + s.path + "`"), std::string::npos) << s.path;
  for (const auto& a : kCheckpointScalars) EXPECT_NE(doc.find(std::string("`") + a.name + "`"), std::string::npos) << a.name;
  for (const auto& a : kCheckpointOptionalScalars)
    EXPECT_NE(doc.find(std::string("`") + a.name + "`"), std::string::npos) << a.name;
}

TEST(Record, WriterValidatesInput) {
  TempDir dir;
  RecordHeader bad = make_header();
  bad.radius.pop_back();
  expect_format_error([&] { RecordWriter w(dir.file("a.h5"), bad); }, {"a.h5", "radius has 6", "expected 7"});
  bad = make_header();
  bad.parameters.push_back({"scene", "phi", "0.7", "1"});
  expect_format_error([&] { RecordWriter w(dir.file("b.h5"), bad); }, {"[scene] phi given twice"});

  RecordWriter w(dir.file("c.h5"), make_header());
  Snapshot s = make_snapshot(30);
  s.xi.pop_back();
  expect_format_error([&] { w.append_snapshot(s); }, {"c.h5", "step 30", "xi has 8 values, expected 9"});
  s = make_snapshot(30);
  s.cj[0] = static_cast<std::int64_t>(kN);
  expect_format_error([&] { w.append_snapshot(s); }, {"contact 0", "expected 0 <= i < j < 7"});
  write_step(w, 40);
  const auto row = sample_row(0);
  expect_format_error([&] { w.append_sample(39, 0, row.data(), 1); }, {"step 39 precedes", "40"});
  w.close();
  RecordReader r(dir.file("c.h5"));
  EXPECT_EQ(r.n_samples(), 1u);
  EXPECT_EQ(r.n_snapshots(), 1u);
}

TEST(Record, ResumeEqualsStraightRun) {
  TempDir dir;
  const std::string straight = dir.file("straight.h5"), resumed = dir.file("resumed.h5");
  write_straight(straight, 99);
  write_straight(resumed, 99);
  {
    auto w = RecordWriter::resume(resumed, 49);
    for (std::int64_t s = 50; s <= 99; ++s) write_step(*w, s);
  }
  EXPECT_FALSE(fs::exists(resumed + ".resume.tmp"));
  const auto a = dump_datasets(straight), b = dump_datasets(resumed);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [p, bytes] : a) EXPECT_TRUE(bytes == b.at(p)) << p << " differs";

  // Resuming before the first row keeps the header and nothing else.
  auto w = RecordWriter::resume(resumed, -1);
  w->close();
  RecordReader r(resumed);
  EXPECT_EQ(r.n_samples(), 0u);
  EXPECT_EQ(r.n_snapshots(), 0u);
  EXPECT_EQ(r.header().config_text, make_header().config_text);
}

TEST(Record, WrongSchemaVersionRefused) {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_straight(path, 5);
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t a = H5Aopen(f, kAttrSchemaVersion, H5P_DEFAULT);
    ASSERT_GE(a, 0);
    const int v = kRecordSchemaVersion + 1;
    ASSERT_GE(H5Awrite(a, H5T_NATIVE_INT, &v), 0);
    H5Aclose(a);
    H5Fclose(f);
  }
  expect_format_error([&] { RecordReader r(path); }, {"run.h5", "schema_version", "expected 1", "found 2"});
  expect_format_error([&] { RecordWriter::resume(path, 3); }, {"schema_version", "found 2"});
}

TEST(Record, WrongSchemaNameRefused) {
  TempDir dir;
  const std::string path = dir.file("ck.h5");
  CheckpointData c;
  write_checkpoint(path, c);
  expect_format_error([&] { RecordReader r(path); }, {"schema_name", "expected 'shearsim-record'", "found 'shearsim-checkpoint'"});
  const std::string rec = dir.file("run.h5");
  write_straight(rec, 3);
  expect_format_error([&] { read_checkpoint(rec); }, {"expected 'shearsim-checkpoint'", "found 'shearsim-record'"});
}

TEST(Record, DamagedFilesRefused) {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_straight(path, 300);
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  for (std::size_t len : {bytes.size() / 2, bytes.size() - 1, std::size_t{100}, std::size_t{0}}) {
    const std::string cut = dir.file("cut.h5");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(len));
    expect_format_error([&] { RecordReader r(cut); }, {"cut.h5"});
  }
  const std::string text = dir.file("text.h5");
  std::ofstream(text) << "not an HDF5 file\n";
  expect_format_error([&] { RecordReader r(text); }, {"text.h5", "cannot open as an HDF5 file"});
  expect_format_error([&] { RecordReader r(dir.file("missing.h5")); }, {"missing.h5", "No such file"});
}

// Found while writing fuzz/fuzz_record (fuzz/README.md): contact counts near INT64_MAX made
// the reader's running sum of the counts overflow (undefined behaviour) instead of being
// refused; a count past the flushed contact rows is refused naming the snapshot.
TEST(Record, ContactCountsPastTheFlushedRowsRefused) {
  TempDir dir;
  const std::string path = dir.file("run.h5");
  write_straight(path, 300);
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    for (const auto& [name, row, value] : std::vector<std::tuple<const char*, std::size_t, std::int64_t>>{
             {"/contacts/count", 0, std::numeric_limits<std::int64_t>::max()},
             {"/contacts/offset", 1, std::numeric_limits<std::int64_t>::max()},
             {"/contacts/count", 1, 1}}) {
      const hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
      ASSERT_GE(d, 0);
      const hid_t space = H5Dget_space(d);
      std::vector<std::int64_t> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
      ASSERT_GT(v.size(), row);
      ASSERT_GE(H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
      v[row] = value;
      ASSERT_GE(H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
      H5Sclose(space);
      H5Dclose(d);
    }
    H5Fclose(f);
  }
  expect_format_error([&] { RecordReader r(path); },
                      {"run.h5", "/contacts/offset", "snapshot 0: offset 0 and count 9223372036854775807",
                       "expected offset 0 and a count in [0, "});
}

// A child process writes and flushes, goes on writing without flushing and is killed.
// The parent reads the file while the child is alive (SWMR) and after the kill, then
// resumes it and checks the result equals a run written straight through.
TEST(Record, KilledWriterLeavesFlushedData) {
  TempDir dir;
  const std::string path = dir.file("killed.h5");
  int ready[2], go[2];
  ASSERT_EQ(::pipe(ready), 0);
  ASSERT_EQ(::pipe(go), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      RecordWriter w(path, make_header());
      for (std::int64_t s = 0; s <= 300; ++s) write_step(w, s);
      w.flush();
      char c = 1;
      if (::write(ready[1], &c, 1) != 1 || ::read(go[0], &c, 1) != 1) ::_exit(3);
      for (std::int64_t s = 301; s <= 1200; ++s) write_step(w, s);  // several blocks, no flush
      // Contact lists larger than HDF5's chunk caches, so that data reaches the file
      // after the flush: the reader must cope with a file that is partly newer.
      for (std::int64_t s = 1210; s <= 1300; s += 10) {
        Snapshot big = make_snapshot(s);
        const std::size_t m = 30000;
        big.ci.assign(m, 0);
        big.cj.assign(m, 1);
        big.delta.assign(m, 1e-6);
        big.f_n.assign(m, 0.5);
        big.e_n.assign(m, 1e-9);
        big.sliding.assign(m, 1);
        big.f_t.assign(3 * m, 0.25);
        big.xi.assign(3 * m, 1e-7);
        w.append_snapshot(big);
      }
      ::raise(SIGKILL);
    } catch (...) {
    }
    ::_exit(2);
  }
  char c = 0;
  ASSERT_EQ(::read(ready[0], &c, 1), 1);
  const auto size_at_flush = fs::file_size(path);
  {
    RecordReader live(path);
    EXPECT_EQ(live.n_samples(), 301u);
    EXPECT_EQ(live.n_snapshots(), 31u);
  }
  ASSERT_EQ(::write(go[1], &c, 1), 1);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exit status " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  for (int fd : {ready[0], ready[1], go[0], go[1]}) ::close(fd);
  // The child did write past its flush (HDF5 evicts chunks and metadata on its own), so the
  // reader below faces a file with unflushed parts, not just the flushed state.
  EXPECT_GT(fs::file_size(path), size_at_flush);
  {
    h5::File raw = h5::File::open_read(path);
    std::printf("[ info ] killed file: %llu sample rows on disk, %llu flushed; %llu -> %llu bytes\n",
                static_cast<unsigned long long>(raw.open_dataset(kRecordDatasets[kDsSampleStep].path).rows()), 301ull,
                static_cast<unsigned long long>(size_at_flush), static_cast<unsigned long long>(fs::file_size(path)));
  }

  {
    RecordReader r(path);
    ASSERT_EQ(r.n_samples(), 301u);
    const Series s = r.observable("rho_EE");
    for (std::int64_t i = 0; i <= 300; ++i) ASSERT_EQ(s.value[i], obs_value(i, kRhoEE));
    ASSERT_EQ(r.n_snapshots(), 31u);
    expect_snapshot_eq(r.snapshot(30), make_snapshot(300));
  }
  {
    auto w = RecordWriter::resume(path, 300);
    for (std::int64_t s = 301; s <= 400; ++s) write_step(*w, s);
  }
  const std::string straight = dir.file("straight.h5");
  write_straight(straight, 400);
  const auto a = dump_datasets(straight), b = dump_datasets(path);
  for (const auto& [p, bytes] : a) EXPECT_TRUE(bytes == b.at(p)) << p << " differs";
}
