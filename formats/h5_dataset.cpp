// formats/h5_dataset.cpp -- datasets: shape, typed reads and appends (the HDF5 wrapper of h5.h).
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "formats/h5.h"
#include "formats/h5_internal.h"

namespace formats::h5 {

namespace {

template <class T> hid_t native();
template <> hid_t native<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t native<double>() { return H5T_NATIVE_DOUBLE; }

}  // namespace

// ---------------------------------------------------------------------------------------
// Dataset

std::vector<hsize_t> Dataset::dims() const {
  Handle space(H5Dget_space(id()), H5Sclose);
  if (!space.valid()) fail("cannot get the dataspace");
  const int nd = H5Sget_simple_extent_ndims(space.id());
  if (nd < 0) fail("cannot get the rank");
  std::vector<hsize_t> d(static_cast<std::size_t>(nd));
  if (nd > 0 && H5Sget_simple_extent_dims(space.id(), d.data(), nullptr) < 0) fail("cannot get the shape");
  return d;
}

hsize_t Dataset::rows() const {
  auto d = dims();
  return d.empty() ? 1 : d[0];
}

hsize_t Dataset::row_size() const {
  auto d = dims();
  hsize_t n = 1;
  for (std::size_t k = 1; k < d.size(); ++k) n *= d[k];
  return n;
}

void Dataset::check_type(DType expected) const {
  Handle t(H5Dget_type(id()), H5Tclose);
  if (!t.valid()) fail("cannot get the element type");
  const hid_t want = file_type(expected);
  bool ok = H5Tget_class(t.id()) == H5Tget_class(want) && H5Tget_size(t.id()) == H5Tget_size(want);
  if (ok && H5Tget_class(want) == H5T_INTEGER) ok = H5Tget_sign(t.id()) == H5Tget_sign(want);
  if (!ok) fail(std::string("element type: expected ") + dtype_name(expected) + ", found " + describe_type(t.id()));
}

void Dataset::append_raw(hid_t mem_type, const void* data, hsize_t n_rows) {
  if (n_rows == 0) return;
  std::vector<hsize_t> d = dims();
  if (d.empty()) fail("cannot append to a scalar dataset");
  std::vector<hsize_t> start(d.size(), 0), count = d;
  start[0] = d[0];
  count[0] = n_rows;
  d[0] += n_rows;
  if (H5Dset_extent(id(), d.data()) < 0) fail("cannot extend to " + std::to_string(d[0]) + " rows");
  Handle fspace(H5Dget_space(id()), H5Sclose);
  Handle mspace = make_dataspace(count);
  if (!fspace.valid() ||
      H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
    fail("cannot select rows to append");
  if (H5Dwrite(id(), mem_type, mspace.id(), fspace.id(), H5P_DEFAULT, data) < 0)
    fail("cannot write " + std::to_string(n_rows) + " rows at row " + std::to_string(start[0]));
}

void Dataset::read_raw(hid_t mem_type, void* data, hsize_t first, hsize_t n_rows) const {
  if (n_rows == 0) return;
  std::vector<hsize_t> d = dims();
  if (d.empty()) fail("cannot read rows of a scalar dataset");
  if (first + n_rows > d[0])
    fail("rows [" + std::to_string(first) + ", " + std::to_string(first + n_rows) + ") requested, the dataset has " +
         std::to_string(d[0]));
  std::vector<hsize_t> start(d.size(), 0), count = d;
  start[0] = first;
  count[0] = n_rows;
  Handle fspace(H5Dget_space(id()), H5Sclose);
  Handle mspace = make_dataspace(count);
  if (!fspace.valid() ||
      H5Sselect_hyperslab(fspace.id(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
    fail("cannot select rows to read");
  if (H5Dread(id(), mem_type, mspace.id(), fspace.id(), H5P_DEFAULT, data) < 0)
    fail("cannot read rows [" + std::to_string(first) + ", " + std::to_string(first + n_rows) + ")");
}

template <class T> void Dataset::append(const T* data, hsize_t n_rows) { append_raw(native<T>(), data, n_rows); }

template <class T> std::vector<T> Dataset::read_rows(hsize_t first, hsize_t n_rows) const {
  std::vector<T> v(static_cast<std::size_t>(n_rows * row_size()));
  read_raw(native<T>(), v.data(), first, n_rows);
  return v;
}

template <class T> std::vector<T> Dataset::read_all() const {
  Handle space(H5Dget_space(id()), H5Sclose);
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.id()) : -1;
  if (n < 0) fail("cannot get the number of elements");
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(id(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) fail("cannot read");
  return v;
}

template <class T> void Dataset::write_all(const T* data, std::size_t n_elements) {
  Handle space(H5Dget_space(id()), H5Sclose);
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.id()) : -1;
  if (n < 0 || static_cast<std::size_t>(n) != n_elements)
    fail("write of " + std::to_string(n_elements) + " values, the dataset holds " + std::to_string(n));
  if (n > 0 && H5Dwrite(id(), native<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) fail("cannot write");
}

#define FORMATS_H5_INSTANTIATE(T)                                              \
  template void Dataset::append<T>(const T*, hsize_t);                         \
  template std::vector<T> Dataset::read_rows<T>(hsize_t, hsize_t) const;       \
  template std::vector<T> Dataset::read_all<T>() const;                        \
  template void Dataset::write_all<T>(const T*, std::size_t);
FORMATS_H5_INSTANTIATE(std::int64_t)
FORMATS_H5_INSTANTIATE(std::int32_t)
FORMATS_H5_INSTANTIATE(std::uint8_t)
FORMATS_H5_INSTANTIATE(double)
#undef FORMATS_H5_INSTANTIATE

void Dataset::resize_rows(hsize_t n_rows) {
  std::vector<hsize_t> d = dims();
  if (d.empty()) fail("cannot resize a scalar dataset");
  d[0] = n_rows;
  if (H5Dset_extent(id(), d.data()) < 0) fail("cannot resize to " + std::to_string(n_rows) + " rows");
}

void Dataset::append_rows_from(const Dataset& src, hsize_t n_rows) {
  if (src.row_size() != row_size())
    fail("cannot copy rows of " + src.path() + ": rows of " + std::to_string(src.row_size()) + " values, expected " +
         std::to_string(row_size()));
  if (n_rows > src.rows())
    src.fail(std::to_string(n_rows) + " rows requested, the dataset has " + std::to_string(src.rows()));
  Handle ftype(H5Dget_type(src.id()), H5Tclose);
  Handle mtype(ftype.valid() ? H5Tget_native_type(ftype.id(), H5T_DIR_ASCEND) : H5I_INVALID_HID, H5Tclose);
  if (!mtype.valid()) src.fail("cannot get the element type");
  const std::size_t row_bytes = std::max<std::size_t>(H5Tget_size(mtype.id()) * row_size(), 1);
  const hsize_t block = std::max<hsize_t>(1, (std::size_t{8} << 20) / row_bytes);
  std::vector<unsigned char> buf;
  for (hsize_t first = 0; first < n_rows; first += block) {
    const hsize_t n = std::min(block, n_rows - first);
    buf.resize(static_cast<std::size_t>(n) * row_bytes);
    src.read_raw(mtype.id(), buf.data(), first, n);
    append_raw(mtype.id(), buf.data(), n);
  }
}

void Dataset::flush() {
  if (H5Dflush(id()) < 0) fail("cannot flush");
}

}  // namespace formats::h5
