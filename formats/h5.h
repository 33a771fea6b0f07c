// formats/h5.h -- thin RAII wrappers over the HDF5 C API (1.10), knowing no schema.
//
// Provides owning handles for files, groups, datasets, dataspaces, attributes, datatypes
// and property lists (each closed by its destructor), plus the few operations the record
// and checkpoint layers need: extendible chunked compressed datasets (deflate 4 + shuffle)
// with row appends, whole/partial reads, and string, string-array, integer, integer-array
// and double attributes. HDF5's automatic error printing is switched off; every failure
// throws formats::FormatError naming the file, the object path and what went wrong, with
// the innermost message of HDF5's error stack appended.
//
// Only formats/*.cpp include this header: callers of record.h and checkpoint.h never see
// HDF5 types.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "formats/record.h"  // FormatError
#include "formats/schema.h"  // DType

namespace formats::h5 {

// Idempotent: silences HDF5's stderr error printing for the calling thread (for the whole
// process where HDF5 is built without thread safety).
void quiet_errors();

// The innermost message of HDF5's current error stack ("" if empty).
std::string hdf5_detail();

// "(a, b, c)": a shape as error messages print it.
std::string dims_text(const std::vector<hsize_t>& dims);

// Throws FormatError "<file>: <object>: <what>" (plus the HDF5 detail when there is one).
[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what);

// Owns one hid_t and releases it with the matching H5?close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : m_id(id), m_closer(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : m_id(o.m_id), m_closer(o.m_closer) { o.m_id = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  hid_t id() const { return m_id; }
  bool valid() const { return m_id >= 0; }
  // Closes now; returns false if HDF5 reported an error (the handle is released anyway).
  bool reset();

 private:
  hid_t m_id = H5I_INVALID_HID;
  Closer m_closer = nullptr;
};

Handle make_dataspace(const std::vector<hsize_t>& dims, const std::vector<hsize_t>& max_dims = {});
Handle make_plist(hid_t cls);
// File (on-disk, little-endian) and memory types of an element type.
hid_t file_type(DType t);
hid_t memory_type(DType t);

// Something that carries attributes: a file's root group, a group or a dataset.
class Object {
 public:
  Object() = default;
  Object(Handle h, std::string file, std::string path)
      : m_handle(std::move(h)), m_file(std::move(file)), m_path(std::move(path)) {}

  hid_t id() const { return m_handle.id(); }
  bool valid() const { return m_handle.valid(); }
  const std::string& file_name() const { return m_file; }
  const std::string& path() const { return m_path; }
  [[noreturn]] void fail(const std::string& what) const { h5::fail(m_file, m_path, what); }

  bool has_attribute(const std::string& name) const;
  // Attribute names in creation order when the object tracks it, else in name order.
  std::vector<std::string> attribute_names() const;

  // Creating an attribute that exists already is an error (SWMR forbids rewriting them).
  void set_string_attr(const std::string& name, const std::string& value);
  void set_string_array_attr(const std::string& name, const std::vector<std::string>& values);
  void set_int_attr(const std::string& name, std::int64_t value, DType type = DType::kInt64);
  void set_int_array_attr(const std::string& name, const std::vector<std::int64_t>& values,
                          DType type = DType::kInt32);
  void set_double_attr(const std::string& name, double value);

  // Readers check the stored class (string, integer, float) and say what they found.
  std::string string_attr(const std::string& name) const;
  std::vector<std::string> string_array_attr(const std::string& name) const;
  std::int64_t int_attr(const std::string& name) const;
  std::vector<std::int64_t> int_array_attr(const std::string& name) const;
  double double_attr(const std::string& name) const;

  // Releases the handle, throwing if HDF5 reports an error while closing.
  void close();

 protected:
  Handle m_handle;
  std::string m_file;
  std::string m_path;

 private:
  Handle open_attribute(const std::string& name) const;
  Handle create_attribute(const std::string& name, hid_t type, hid_t space);
};

class Dataset;

class Group : public Object {
 public:
  using Object::Object;

  bool exists(const std::string& rel_path) const;  // link exists (intermediate groups too)
  Group open_group(const std::string& rel_path) const;
  // track_order: keep link and attribute creation order, so that readers list them back in
  // the order they were written.
  Group create_group(const std::string& rel_path, bool track_order = false);
  // Names of the direct children, in creation order when tracked.
  std::vector<std::string> child_names() const;

  Dataset open_dataset(const std::string& rel_path) const;
  // Fixed-size, contiguous, uncompressed.
  Dataset create_fixed(const std::string& rel_path, DType type, const std::vector<hsize_t>& dims);
  // First dimension unlimited, starting at 0 rows; row_shape gives the trailing dims; chunks
  // of chunk_rows rows, shuffle + deflate level 4.
  Dataset create_extendible(const std::string& rel_path, DType type,
                            const std::vector<hsize_t>& row_shape, hsize_t chunk_rows);
  // A second name for an existing object (HDF5 hard link).
  void link(const std::string& target_rel_path, const std::string& new_rel_path);

 private:
  std::string child_path(const std::string& rel_path) const;
};

class Dataset : public Object {
 public:
  using Object::Object;

  std::vector<hsize_t> dims() const;
  hsize_t rows() const;        // first dimension (1 for a scalar dataset)
  hsize_t row_size() const;    // elements per row (product of the trailing dims)
  // Checks the stored element type against the expected one; throws naming both.
  void check_type(DType expected) const;

  // Elements are rows * row_size() values in row-major order.
  template <class T> void append(const T* data, hsize_t n_rows);
  template <class T> std::vector<T> read_rows(hsize_t first, hsize_t n_rows) const;
  template <class T> std::vector<T> read_all() const;
  template <class T> void write_all(const T* data, std::size_t n_elements);
  void resize_rows(hsize_t n_rows);
  // Appends the first n_rows of src (same element type) to this dataset in blocks.
  void append_rows_from(const Dataset& src, hsize_t n_rows);
  void flush();

 private:
  void append_raw(hid_t mem_type, const void* data, hsize_t n_rows);
  void read_raw(hid_t mem_type, void* data, hsize_t first, hsize_t n_rows) const;
};

class File : public Group {
 public:
  File() = default;

  // Creates (truncates) path with the latest file format (needed for SWMR).
  static File create(const std::string& path);
  // Read-only. A file whose superblock says a SWMR writer has (or had, if killed) it open is
  // opened as a SWMR reader, which sees its last flushed state; any other file is opened
  // normally, so HDF5's end-of-file check refuses truncated copies.
  static File open_read(const std::string& path);
  static File open_write(const std::string& path);

  // From here on, no new objects or attributes; datasets may grow, shrink and be written,
  // and a concurrent or post-mortem SWMR reader sees a consistent file.
  void start_swmr_write();
  // Writes every cached object to the file, then fsync()s it so that a flush also survives
  // an operating-system crash.
  void flush();
  bool swmr_read() const { return m_swmr_read; }

 private:
  File(Handle h, const std::string& path, bool swmr_read)
      : Group(std::move(h), path, std::string(1, '/')), m_swmr_read(swmr_read) {}
  bool m_swmr_read = false;
};

// fsync() of a path (file or directory); throws FormatError on failure.
void sync_path(const std::string& path, const std::string& what);

}  // namespace formats::h5
