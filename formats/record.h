// formats/record.h -- writer and reader of a run record (HDF5, layout in schema.h).
//
// The writer streams: sample rows are buffered and appended to chunked, compressed,
// extendible datasets; flush() makes everything so far durable, so the file of a run
// killed mid-way reads back up to its last flush. The reader checks the schema name and
// version before anything else.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "formats/schema.h"

namespace formats {

// Thrown for every file-level failure (cannot open, wrong schema, missing dataset, truncated).
struct FormatError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One run parameter, stored as an attribute of /parameters/<section> with its unit.
struct Parameter {
  std::string section;  // e.g. "scene", "contact", "shear"
  std::string key;      // e.g. "phi"
  std::string value;    // textual value as given/derived ("0.671", "stribeck")
  std::string unit;     // "1", "m", "Pa", "s", "" for text
};

// Everything written once when a record is created.
struct RecordHeader {
  std::string creator = "shearsim";
  std::string creator_version;  // code version (git describe)
  std::string config_text;      // the full resolved configuration (INI) for re-running
  std::vector<Parameter> parameters;  // read back grouped by section, sections in order of first appearance
  // Time-independent particle data of /particles/all (mobile spheres first, then walls).
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> type;   // 1 = small (A), 2 = large (B), 3 = bottom wall, 4 = top wall
  std::vector<double> radius;       // m
  std::int64_t n_mobile = 0;
  double box_x = 0, box_y = 0;      // periodic spans X0, Y0 (m)
};

// The contacts of one snapshot, a row per touching pair, in the order of the /contacts
// datasets: the in-memory form of those datasets. The simulator's contact sink is this type,
// so a field is declared here once and the sink, the snapshot, the writer and the reader all
// go through for_each_contact_field. i < j index into the particle arrays.
struct ContactRows {
  std::vector<std::int64_t> ci, cj;
  std::vector<double> delta;     // M, m
  std::vector<double> f_n;       // M, N, signed normal force magnitude on i along n (>0 repulsive)
  std::vector<double> f_t;       // M*3, N, tangential force on i
  std::vector<double> xi;        // M*3, m, tangential spring (history)
  std::vector<double> e_n;       // M, J
  std::vector<std::uint8_t> sliding;  // M, 1 if the Coulomb cap was active

  std::size_t size() const { return ci.size(); }
  void clear();
  // One row; f_t and xi point to 3 values each.
  void add(std::int64_t i, std::int64_t j, double delta_, double f_n_, const double* f_t_, const double* xi_,
           double e_n_, bool sliding_) {
    ci.push_back(i);
    cj.push_back(j);
    delta.push_back(delta_);
    f_n.push_back(f_n_);
    f_t.insert(f_t.end(), f_t_, f_t_ + 3);
    xi.insert(xi.end(), xi_, xi_ + 3);
    e_n.push_back(e_n_);
    sliding.push_back(sliding_ ? 1 : 0);
  }
};

// One field of ContactRows: its dataset (kRecordDatasets entry; Shape::kC3 for 3 values a row),
// its member name and the member.
template <class V>
struct ContactField {
  RecordDataset dataset;
  const char* name;
  V ContactRows::*member;
};

// The fields, in the order of the /contacts datasets: the one list the visitors below walk.
inline constexpr std::tuple kContactFields{
    ContactField<std::vector<std::int64_t>>{kDsContactI, "ci", &ContactRows::ci},
    ContactField<std::vector<std::int64_t>>{kDsContactJ, "cj", &ContactRows::cj},
    ContactField<std::vector<double>>{kDsContactDelta, "delta", &ContactRows::delta},
    ContactField<std::vector<double>>{kDsContactFN, "f_n", &ContactRows::f_n},
    ContactField<std::vector<double>>{kDsContactFT, "f_t", &ContactRows::f_t},
    ContactField<std::vector<double>>{kDsContactXi, "xi", &ContactRows::xi},
    ContactField<std::vector<double>>{kDsContactEN, "e_n", &ContactRows::e_n},
    ContactField<std::vector<std::uint8_t>>{kDsContactSliding, "sliding", &ContactRows::sliding},
};

// Calls f(dataset, name, field) for each field of r (ContactRows or const ContactRows).
template <class Rows, class F>
void for_each_contact_field(Rows& r, F&& f) {
  std::apply([&](const auto&... c) { (f(c.dataset, c.name, r.*(c.member)), ...); }, kContactFields);
}
// Calls f(dataset, name, field of a, field of b) for each field: comparing two row sets.
template <class F>
void for_each_contact_field(const ContactRows& a, const ContactRows& b, F&& f) {
  std::apply([&](const auto&... c) { (f(c.dataset, c.name, a.*(c.member), b.*(c.member)), ...); }, kContactFields);
}

inline void ContactRows::clear() {
  for_each_contact_field(*this, [](RecordDataset, const char*, auto& v) { v.clear(); });
}

// One full snapshot: particles (all spheres, unwrapped positions) and the contact list.
// Arrays of 3-vectors are flat, row-major (x0 y0 z0 x1 ...).
struct Snapshot : ContactRows {
  std::int64_t step = 0;
  double time = 0;    // s
  double strain = 0;  // 1
  std::vector<double> position;  // N*3, m, unwrapped
  std::vector<double> velocity;  // N*3, m/s
  std::vector<double> spin;      // N*3, rad/s (angular velocity)
  std::int64_t window = -1;      // event window id (from 0), -1 for a periodic snapshot
};

// Calls f(dataset, name, field) for the per-particle arrays of a snapshot (each 3 N values).
template <class Snap, class F>
void for_each_particle_field(Snap& s, F&& f) {
  f(kDsPosition, "position", s.position);
  f(kDsVelocity, "velocity", s.velocity);
  f(kDsAngularVelocity, "spin", s.spin);
}

// Rows of a record: samples, snapshots (frames) and contact rows of all snapshots.
struct RecordCounts {
  std::int64_t samples = 0, frames = 0, contacts = 0;
};

class RecordWriter {
 public:
  // Creates (truncates) path and writes the header. Throws FormatError.
  RecordWriter(const std::string& path, const RecordHeader& header);
  // Reopens an existing record to continue a resumed run: checks the schema, then keeps
  // exactly the rows `keep` says (what the record held when the checkpoint at last_step was
  // written) and drops the rest, so that the continued file equals the file of an
  // uninterrupted run. Throws FormatError when the record holds fewer rows than that, or
  // when its last kept sample or snapshot lies past last_step (not this checkpoint's record).
  // Without keep (checkpoints of version 1) it keeps the rows with step <= last_step.
  static std::unique_ptr<RecordWriter> resume(const std::string& path, std::int64_t last_step,
                                              const RecordCounts* keep = nullptr);
  ~RecordWriter();  // flushes and closes
  RecordWriter(const RecordWriter&) = delete;
  RecordWriter& operator=(const RecordWriter&) = delete;

  // One sample row in kObservables order (kObsCount values), `stage` names the protocol stage.
  void append_sample(std::int64_t step, double time, const double* values, std::int32_t stage);
  void append_snapshot(const Snapshot& s);
  void flush();
  // The rows made durable by the last flush (or the creation, or the resume).
  RecordCounts flushed_counts() const;
  // Flushes and closes, throwing FormatError on failure (added: the destructor does the
  // same but can only report a failure on stderr). Further calls other than close() throw.
  void close();
  const std::string& path() const;

 private:
  struct Impl;
  explicit RecordWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> m_impl;
};

// A record whose writer hit a file size limit (ulimit -f) or a full disk while extending it
// is shorter than the end its superblock records, and HDF5 refuses to open it, although the
// rows flushed before lie inside it. This extends such a file with zeros to its recorded end
// (saying so on stderr) and returns true; false for a record that opens. Throws FormatError
// for a file that is damaged otherwise. A resume calls it before it reads the record.
bool extend_cut_record(const std::string& path);

struct Series {
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<double> value;
};

class RecordReader {
 public:
  explicit RecordReader(const std::string& path);  // throws FormatError (schema checked first)
  ~RecordReader();
  RecordReader(const RecordReader&) = delete;
  RecordReader& operator=(const RecordReader&) = delete;

  const RecordHeader& header() const;
  std::size_t n_samples() const;
  Series observable(const std::string& name) const;  // throws if unknown
  std::vector<std::int32_t> sample_stage() const;
  std::size_t n_snapshots() const;
  std::vector<std::int64_t> snapshot_steps() const;
  // Event window of every snapshot (-1: periodic; all -1 for records written before windows).
  std::vector<std::int64_t> snapshot_windows() const;
  Snapshot snapshot(std::size_t k) const;
  // Lookup of a parameter ("section", "key"); throws FormatError naming it if absent.
  const Parameter& parameter(const std::string& section, const std::string& key) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace formats
