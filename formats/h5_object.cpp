// formats/h5_object.cpp -- attributes of any object, and groups (the HDF5 wrapper of h5.h).
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "formats/h5.h"
#include "formats/h5_internal.h"

namespace formats::h5 {

namespace {

std::string join_path(const std::string& base, const std::string& rel) {
  if (!rel.empty() && rel[0] == '/') return rel;
  if (base.empty() || base == "/") return "/" + rel;
  return base + "/" + rel;
}

Handle vlen_string_type(H5T_cset_t cset = H5T_CSET_UTF8) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  if (!t.valid() || H5Tset_size(t.id(), H5T_VARIABLE) < 0 || H5Tset_cset(t.id(), cset) < 0)
    fail("", "", "cannot build the variable-length string type");
  return t;
}

}  // namespace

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

}  // namespace formats::h5
