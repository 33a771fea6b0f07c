#include "formats/h5.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace formats::h5 {

namespace {
// HDF5 registers an atexit() routine that closes every file still open. A file whose close
// has already failed (a full disk) stays in its table half closed, and closing it again at
// exit crashed the program (SIGSEGV in H5F__close_cb) after it had printed its message and
// chosen its exit code. Every file here is closed by its Handle before main returns (the
// command-line tools catch every exception in main), so nothing is left for that routine.
// H5dont_atexit must come before any other HDF5 call, hence a static initialiser.
const bool g_no_hdf5_atexit = [] {
  H5dont_atexit();
  return true;
}();
}  // namespace

void quiet_errors() {
  static const bool done = [] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

namespace {

herr_t innermost_cb(unsigned n, const H5E_error2_t* err, void* data) {
  // Walking upward, entry 0 is where the failure started: the most specific message.
  if (n == 0 && err->desc) {
    // One line: some descriptions embed ctime()'s text, which ends in a newline.
    std::string d = err->desc;
    std::replace(d.begin(), d.end(), '\n', ' ');
    *static_cast<std::string*>(data) = d;
  }
  return 0;
}

template <class T> hid_t native();
template <> hid_t native<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t native<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t native<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t native<double>() { return H5T_NATIVE_DOUBLE; }

std::string join_path(const std::string& base, const std::string& rel) {
  if (!rel.empty() && rel[0] == '/') return rel;
  if (base.empty() || base == "/") return "/" + rel;
  return base + "/" + rel;
}

std::string describe_type(hid_t t) {
  const H5T_class_t cls = H5Tget_class(t);
  const std::size_t bits = H5Tget_size(t) * 8;
  switch (cls) {
    case H5T_INTEGER:
      return std::string(H5Tget_sign(t) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    case H5T_FLOAT: return "float" + std::to_string(bits);
    case H5T_STRING: return H5Tis_variable_str(t) > 0 ? "variable-length string" : "fixed-length string";
    case H5T_COMPOUND: return "compound";
    case H5T_ARRAY: return "array type";
    case H5T_ENUM: return "enum";
    case H5T_VLEN: return "variable-length sequence";
    default: return "HDF5 type class " + std::to_string(static_cast<int>(cls));
  }
}

Handle vlen_string_type(H5T_cset_t cset = H5T_CSET_UTF8) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.id(), H5T_VARIABLE) < 0 || H5Tset_cset(t.id(), cset) < 0)
    fail("", "", "cannot build the variable-length string type");
  return t;
}

Handle access_plist() {
  Handle fapl = make_plist(H5P_FILE_ACCESS);
  // Locks protect against two writers; on file systems without flock (some NFS mounts)
  // go on without them rather than refuse to run.
  if (H5Pset_file_locking(fapl.id(), true, true) < 0) fail("", "", "cannot configure file locking");
  return fapl;
}

// Superblock versions >= 2 keep "file consistency flags" in byte 11 (HDF5 file format spec,
// section II.A); bit 2 is set while a SWMR writer has the file open and stays set when the
// writer is killed.
bool superblock_says_swmr(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char sb[12] = {};
  if (!in.read(reinterpret_cast<char*>(sb), sizeof sb)) return false;
  static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(sb, sig, 8) != 0) return false;
  return sb[8] >= 2 && (sb[11] & 0x04) != 0;
}

}  // namespace

std::string dims_text(const std::vector<hsize_t>& d) {
  std::string s = "(";
  for (std::size_t k = 0; k < d.size(); ++k) s += (k ? ", " : "") + std::to_string(d[k]);
  return s + ")";
}

std::string hdf5_detail() {
  std::string detail;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, innermost_cb, &detail);
  return detail;
}

void fail(const std::string& file, const std::string& object, const std::string& what) {
  std::string msg;
  if (!file.empty()) msg += file + ": ";
  if (!object.empty()) msg += object + ": ";
  msg += what;
  const std::string detail = hdf5_detail();
  if (!detail.empty()) msg += " (HDF5: " + detail + ")";
  H5Eclear2(H5E_DEFAULT);
  throw FormatError(msg);
}

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    reset();
    m_id = o.m_id;
    m_closer = o.m_closer;
    o.m_id = H5I_INVALID_HID;
  }
  return *this;
}

bool Handle::reset() {
  bool ok = true;
  if (m_id >= 0 && m_closer) ok = m_closer(m_id) >= 0;
  m_id = H5I_INVALID_HID;
  return ok;
}

Handle make_dataspace(const std::vector<hsize_t>& dims, const std::vector<hsize_t>& max_dims) {
  quiet_errors();
  hid_t id = dims.empty() ? H5Screate(H5S_SCALAR)
                          : H5Screate_simple(static_cast<int>(dims.size()), dims.data(),
                                             max_dims.empty() ? nullptr : max_dims.data());
  if (id < 0) fail("", "", "cannot create a dataspace of shape " + dims_text(dims));
  return Handle(id, H5Sclose);
}

Handle make_plist(hid_t cls) {
  quiet_errors();
  hid_t id = H5Pcreate(cls);
  if (id < 0) fail("", "", "cannot create a property list");
  return Handle(id, H5Pclose);
}

hid_t file_type(DType t) {
  switch (t) {
    case DType::kInt64: return H5T_STD_I64LE;
    case DType::kInt32: return H5T_STD_I32LE;
    case DType::kUInt8: return H5T_STD_U8LE;
    case DType::kFloat64: return H5T_IEEE_F64LE;
  }
  return H5I_INVALID_HID;
}

hid_t memory_type(DType t) {
  switch (t) {
    case DType::kInt64: return H5T_NATIVE_INT64;
    case DType::kInt32: return H5T_NATIVE_INT32;
    case DType::kUInt8: return H5T_NATIVE_UINT8;
    case DType::kFloat64: return H5T_NATIVE_DOUBLE;
  }
  return H5I_INVALID_HID;
}

// ---------------------------------------------------------------------------------------
// Object: attributes

bool Object::has_attribute(const std::string& name) const {
  const htri_t r = H5Aexists(id(), name.c_str());
  if (r < 0) fail("cannot query attribute '" + name + "'");
  return r > 0;
}

namespace {
herr_t collect_attr_name(hid_t, const char* name, const H5A_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
herr_t collect_link_name(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> Object::attribute_names() const {
  std::vector<std::string> names;
  hsize_t idx = 0;
  if (H5Aiterate2(id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_attr_name, &names) >= 0)
    return names;
  // Creation order not tracked on this object: fall back to name order.
  names.clear();
  idx = 0;
  if (H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attr_name, &names) < 0)
    fail("cannot list attributes");
  H5Eclear2(H5E_DEFAULT);
  return names;
}

Handle Object::open_attribute(const std::string& name) const {
  if (!has_attribute(name)) fail("attribute '" + name + "' is missing");
  hid_t a = H5Aopen(id(), name.c_str(), H5P_DEFAULT);
  if (a < 0) fail("cannot open attribute '" + name + "'");
  return Handle(a, H5Aclose);
}

Handle Object::create_attribute(const std::string& name, hid_t type, hid_t space) {
  if (has_attribute(name)) fail("attribute '" + name + "' exists already");
  hid_t a = H5Acreate2(id(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (a < 0) fail("cannot create attribute '" + name + "'");
  return Handle(a, H5Aclose);
}

void Object::set_string_attr(const std::string& name, const std::string& value) {
  Handle type = vlen_string_type();
  Handle space = make_dataspace({});
  Handle a = create_attribute(name, type.id(), space.id());
  const char* p = value.c_str();
  if (H5Awrite(a.id(), type.id(), &p) < 0) fail("cannot write attribute '" + name + "'");
}

void Object::set_string_array_attr(const std::string& name, const std::vector<std::string>& values) {
  Handle type = vlen_string_type();
  Handle space = make_dataspace({values.size()});
  Handle a = create_attribute(name, type.id(), space.id());
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  if (H5Awrite(a.id(), type.id(), ptrs.data()) < 0) fail("cannot write attribute '" + name + "'");
}

void Object::set_int_attr(const std::string& name, std::int64_t value, DType type) {
  Handle space = make_dataspace({});
  Handle a = create_attribute(name, file_type(type), space.id());
  if (H5Awrite(a.id(), H5T_NATIVE_INT64, &value) < 0) fail("cannot write attribute '" + name + "'");
}

void Object::set_int_array_attr(const std::string& name, const std::vector<std::int64_t>& values,
                                DType type) {
  Handle space = make_dataspace({values.size()});
  Handle a = create_attribute(name, file_type(type), space.id());
  if (H5Awrite(a.id(), H5T_NATIVE_INT64, values.data()) < 0)
    fail("cannot write attribute '" + name + "'");
}

void Object::set_double_attr(const std::string& name, double value) {
  Handle space = make_dataspace({});
  Handle a = create_attribute(name, H5T_IEEE_F64LE, space.id());
  if (H5Awrite(a.id(), H5T_NATIVE_DOUBLE, &value) < 0) fail("cannot write attribute '" + name + "'");
}

namespace {

struct AttrShape {
  Handle type;
  Handle space;
  hssize_t n = 0;
  bool scalar_like = false;
};

AttrShape attr_shape(const Object& o, const Handle& a, const std::string& name) {
  AttrShape s;
  s.type = Handle(H5Aget_type(a.id()), H5Tclose);
  s.space = Handle(H5Aget_space(a.id()), H5Sclose);
  if (!s.type.valid() || !s.space.valid()) o.fail("cannot inspect attribute '" + name + "'");
  s.n = H5Sget_simple_extent_npoints(s.space.id());
  s.scalar_like = s.n == 1;
  return s;
}

}  // namespace

std::string Object::string_attr(const std::string& name) const {
  auto v = string_array_attr(name);
  if (v.size() != 1)
    fail("attribute '" + name + "': expected one string, found " + std::to_string(v.size()));
  return v[0];
}

std::vector<std::string> Object::string_array_attr(const std::string& name) const {
  Handle a = open_attribute(name);
  AttrShape s = attr_shape(*this, a, name);
  if (H5Tget_class(s.type.id()) != H5T_STRING)
    fail("attribute '" + name + "': expected a string, found " + describe_type(s.type.id()));
  const std::size_t n = static_cast<std::size_t>(std::max<hssize_t>(s.n, 0));
  std::vector<std::string> out;
  if (H5Tis_variable_str(s.type.id()) > 0) {
    Handle mem = vlen_string_type(H5Tget_cset(s.type.id()));
    std::vector<char*> ptrs(n, nullptr);
    if (n && H5Aread(a.id(), mem.id(), ptrs.data()) < 0) fail("cannot read attribute '" + name + "'");
    for (char* p : ptrs) out.emplace_back(p ? p : "");
    if (n) H5Dvlen_reclaim(mem.id(), s.space.id(), H5P_DEFAULT, ptrs.data());
  } else {
    const std::size_t len = H5Tget_size(s.type.id());
    Handle mem(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mem.id(), len + 1);
    H5Tset_strpad(mem.id(), H5T_STR_NULLTERM);
    H5Tset_cset(mem.id(), H5Tget_cset(s.type.id()));
    std::vector<char> buf(n * (len + 1), '\0');
    if (n && H5Aread(a.id(), mem.id(), buf.data()) < 0) fail("cannot read attribute '" + name + "'");
    for (std::size_t k = 0; k < n; ++k) out.emplace_back(buf.data() + k * (len + 1));
  }
  return out;
}

std::int64_t Object::int_attr(const std::string& name) const {
  auto v = int_array_attr(name);
  if (v.size() != 1)
    fail("attribute '" + name + "': expected one integer, found " + std::to_string(v.size()) + " values");
  return v[0];
}

std::vector<std::int64_t> Object::int_array_attr(const std::string& name) const {
  Handle a = open_attribute(name);
  AttrShape s = attr_shape(*this, a, name);
  if (H5Tget_class(s.type.id()) != H5T_INTEGER)
    fail("attribute '" + name + "': expected an integer, found " + describe_type(s.type.id()));
  std::vector<std::int64_t> v(static_cast<std::size_t>(std::max<hssize_t>(s.n, 0)));
  if (!v.empty() && H5Aread(a.id(), H5T_NATIVE_INT64, v.data()) < 0)
    fail("cannot read attribute '" + name + "'");
  return v;
}

double Object::double_attr(const std::string& name) const {
  Handle a = open_attribute(name);
  AttrShape s = attr_shape(*this, a, name);
  if (H5Tget_class(s.type.id()) != H5T_FLOAT)
    fail("attribute '" + name + "': expected a float, found " + describe_type(s.type.id()));
  if (!s.scalar_like)
    fail("attribute '" + name + "': expected one value, found " + std::to_string(s.n));
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) fail("cannot read attribute '" + name + "'");
  return v;
}

void Object::close() {
  if (!m_handle.reset()) fail("error while closing");
}

// ---------------------------------------------------------------------------------------
// Group

std::string Group::child_path(const std::string& rel_path) const { return join_path(m_path, rel_path); }

bool Group::exists(const std::string& rel_path) const {
  // H5Lexists fails (rather than answering no) when an intermediate group is missing, so
  // check the path one component at a time.
  const std::string full = child_path(rel_path);
  std::size_t pos = 1;
  while (pos <= full.size()) {
    std::size_t next = full.find('/', pos);
    if (next == std::string::npos) next = full.size();
    const std::string prefix = full.substr(0, next);
    const htri_t r = H5Lexists(id(), prefix.c_str(), H5P_DEFAULT);
    if (r < 0) fail("cannot check whether " + prefix + " exists");
    if (r == 0) return false;
    pos = next + 1;
  }
  return true;
}

Group Group::open_group(const std::string& rel_path) const {
  const std::string full = child_path(rel_path);
  if (!exists(full)) h5::fail(m_file, full, "group is missing");
  hid_t g = H5Gopen2(id(), full.c_str(), H5P_DEFAULT);
  if (g < 0) h5::fail(m_file, full, "cannot open as a group");
  return Group(Handle(g, H5Gclose), m_file, full);
}

Group Group::create_group(const std::string& rel_path, bool track_order) {
  const std::string full = child_path(rel_path);
  Handle lcpl = make_plist(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle gcpl = make_plist(H5P_GROUP_CREATE);
  if (track_order) {
    H5Pset_link_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    H5Pset_attr_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  }
  hid_t g = H5Gcreate2(id(), full.c_str(), lcpl.id(), gcpl.id(), H5P_DEFAULT);
  if (g < 0) h5::fail(m_file, full, "cannot create group");
  return Group(Handle(g, H5Gclose), m_file, full);
}

std::vector<std::string> Group::child_names() const {
  std::vector<std::string> names;
  hsize_t idx = 0;
  if (H5Literate(id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_link_name, &names) >= 0)
    return names;
  names.clear();
  idx = 0;
  if (H5Literate(id(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link_name, &names) < 0)
    fail("cannot list group members");
  H5Eclear2(H5E_DEFAULT);
  return names;
}

Dataset Group::open_dataset(const std::string& rel_path) const {
  const std::string full = child_path(rel_path);
  if (!exists(full)) h5::fail(m_file, full, "dataset is missing");
  hid_t d = H5Dopen2(id(), full.c_str(), H5P_DEFAULT);
  if (d < 0) h5::fail(m_file, full, "cannot open as a dataset");
  return Dataset(Handle(d, H5Dclose), m_file, full);
}

Dataset Group::create_fixed(const std::string& rel_path, DType type, const std::vector<hsize_t>& dims) {
  const std::string full = child_path(rel_path);
  Handle space = make_dataspace(dims);
  Handle lcpl = make_plist(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle dcpl = make_plist(H5P_DATASET_CREATE);
  // Allocated at creation, so that later writes (also under SWMR) change no metadata.
  H5Pset_layout(dcpl.id(), H5D_CONTIGUOUS);
  H5Pset_alloc_time(dcpl.id(), H5D_ALLOC_TIME_EARLY);
  hid_t d = H5Dcreate2(id(), full.c_str(), file_type(type), space.id(), lcpl.id(), dcpl.id(), H5P_DEFAULT);
  if (d < 0) h5::fail(m_file, full, "cannot create dataset of shape " + dims_text(dims));
  return Dataset(Handle(d, H5Dclose), m_file, full);
}

Dataset Group::create_extendible(const std::string& rel_path, DType type,
                                 const std::vector<hsize_t>& row_shape, hsize_t chunk_rows) {
  const std::string full = child_path(rel_path);
  std::vector<hsize_t> dims{0}, max_dims{H5S_UNLIMITED}, chunk{std::max<hsize_t>(chunk_rows, 1)};
  for (hsize_t d : row_shape) {
    if (d == 0) h5::fail(m_file, full, "an extendible dataset needs non-empty rows");
    dims.push_back(d);
    max_dims.push_back(d);
    chunk.push_back(d);
  }
  Handle space = make_dataspace(dims, max_dims);
  Handle lcpl = make_plist(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  Handle dcpl = make_plist(H5P_DATASET_CREATE);
  if (H5Pset_chunk(dcpl.id(), static_cast<int>(chunk.size()), chunk.data()) < 0 ||
      H5Pset_shuffle(dcpl.id()) < 0 || H5Pset_deflate(dcpl.id(), 4) < 0)
    h5::fail(m_file, full, "cannot set chunking/compression");
  hid_t d = H5Dcreate2(id(), full.c_str(), file_type(type), space.id(), lcpl.id(), dcpl.id(), H5P_DEFAULT);
  if (d < 0) h5::fail(m_file, full, "cannot create extendible dataset");
  return Dataset(Handle(d, H5Dclose), m_file, full);
}

void Group::link(const std::string& target_rel_path, const std::string& new_rel_path) {
  const std::string target = child_path(target_rel_path), name = child_path(new_rel_path);
  Handle lcpl = make_plist(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl.id(), 1);
  if (H5Lcreate_hard(id(), target.c_str(), id(), name.c_str(), lcpl.id(), H5P_DEFAULT) < 0)
    h5::fail(m_file, name, "cannot create hard link to " + target);
}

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

// ---------------------------------------------------------------------------------------
// File

File File::create(const std::string& path) {
  quiet_errors();
  Handle fapl = access_plist();
  if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0)
    h5::fail(path, "/", "cannot request the latest file format");
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id());
  if (f < 0) h5::fail(path, "/", "cannot create file");
  return File(Handle(f, H5Fclose), path, false);
}

File File::open_read(const std::string& path) {
  quiet_errors();
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) h5::fail(path, "", std::string("cannot open: ") + std::strerror(errno));
  const bool swmr = superblock_says_swmr(path);
  Handle fapl = access_plist();
  hid_t f = H5Fopen(path.c_str(), swmr ? (H5F_ACC_RDONLY | H5F_ACC_SWMR_READ) : H5F_ACC_RDONLY, fapl.id());
  if (f < 0) h5::fail(path, "", "cannot open as an HDF5 file (not HDF5, truncated or damaged)");
  return File(Handle(f, H5Fclose), path, swmr);
}

File File::open_write(const std::string& path) {
  quiet_errors();
  Handle fapl = access_plist();
  // SWMR writing needs the latest-format bounds on the open, not only at creation.
  if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0)
    h5::fail(path, "/", "cannot request the latest file format");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl.id());
  if (f < 0) h5::fail(path, "", "cannot open for writing");
  return File(Handle(f, H5Fclose), path, false);
}

void File::start_swmr_write() {
  if (H5Fstart_swmr_write(id()) < 0) fail("cannot start SWMR writing");
}

void File::flush() {
  if (H5Fflush(id(), H5F_SCOPE_GLOBAL) < 0) fail("cannot flush");
  Handle fapl(H5Fget_access_plist(id()), H5Pclose);
  if (fapl.valid() && H5Pget_driver(fapl.id()) == H5FD_SEC2) {
    void* handle = nullptr;
    if (H5Fget_vfd_handle(id(), H5P_DEFAULT, &handle) >= 0 && handle) {
      if (::fsync(*static_cast<int*>(handle)) != 0) fail(std::string("fsync failed: ") + std::strerror(errno));
    }
  }
}

void sync_path(const std::string& path, const std::string& what) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw FormatError(path + ": cannot open to sync " + what + ": " + std::strerror(errno));
  const int r = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (r != 0) throw FormatError(path + ": fsync of " + what + " failed: " + std::strerror(err));
}

}  // namespace formats::h5
