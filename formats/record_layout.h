// formats/record_layout.h -- internal to formats: the pieces of the record layout that the
// writer (record_writer.cpp) and the reader (record_reader.cpp) share. Not for callers of
// formats/record.h.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "formats/h5.h"
#include "formats/record.h"

namespace formats::detail {

// Sample rows are buffered and appended this many at a time: every append touches the clock's
// three datasets and one per observable, the cost to amortise.
inline constexpr std::size_t kSampleBlock = 256;

struct Counts {
  hsize_t samples = 0;
  hsize_t frames = 0;
  hsize_t contacts = 0;
};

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

// Whether datasets of this shape grow with the run (samples, frames, contacts), and their rows
// for the given counts.
bool is_time_dependent(Shape s);
hsize_t count_for(Shape s, const Counts& c);
// Refuses a header that does not describe a record (names the path and the field).
void validate_header(const std::string& path, const RecordHeader& h);
// Every group, dataset and attribute of a new record, from the schema table.
void create_layout(h5::File& f, const RecordHeader& h);
// Opens and checks a record; an optional dataset (kDsFirstOptional on) it lacks stays invalid.
OpenRecord open_record(const std::string& path);
// Appends rows of an optional dataset's value for records written before it existed (the
// event window: -1, periodic).
void fill_optional(h5::Dataset& d, std::size_t k, hsize_t rows);
// Length of the prefix of a non-decreasing step sequence with step <= last_step.
hsize_t kept_rows(const std::vector<std::int64_t>& steps, std::int64_t last_step);
void sync_parent_dir(const std::string& path);

}  // namespace formats::detail
