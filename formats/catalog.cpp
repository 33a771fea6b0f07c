#include "formats/catalog.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <utility>

#include "formats/h5.h"
#include "formats/parameters.h"

namespace formats {
namespace {

[[noreturn]] void catalog_error(const std::string& path, const std::string& what) {
  throw FormatError(path + ": catalog: " + what);
}

void validate(const std::string& path, const Catalog& c) {
  const std::string problem = parameter_problem(c.parameters);
  if (!problem.empty()) catalog_error(path, problem);
  for (std::size_t k = 0; k < c.events.size(); ++k)
    if (c.events[k].type != 1 && c.events[k].type != 2)
      catalog_error(path, "event " + std::to_string(k) + " has type " + std::to_string(c.events[k].type) +
                              ", expected 1 or 2");
}

// HDF5 records creation and modification times in every object header by default; they
// are switched off on every creation property list here, so that the bytes depend on the
// content only.
h5::Handle untimed_plist(hid_t cls, const std::string& path) {
  h5::Handle p = h5::make_plist(cls);
  if (H5Pset_obj_track_times(p.id(), 0) < 0) h5::fail(path, "/", "cannot switch off object timestamps");
  return p;
}

h5::Group create_group(h5::Group& parent, const std::string& name) {
  const std::string full = parent.path() == "/" ? "/" + name : parent.path() + "/" + name;
  h5::Handle gcpl = untimed_plist(H5P_GROUP_CREATE, parent.file_name());
  // Creation order kept so that sections and keys read back in the order they were written.
  if (H5Pset_link_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0 ||
      H5Pset_attr_creation_order(gcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0)
    h5::fail(parent.file_name(), full, "cannot request creation-order tracking");
  hid_t g = H5Gcreate2(parent.id(), name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT);
  if (g < 0) h5::fail(parent.file_name(), full, "cannot create group");
  return h5::Group(h5::Handle(g, H5Gclose), parent.file_name(), full);
}

template <class T>
void write_column(h5::Group& events, const CatalogColumnSpec& spec, const std::vector<T>& values) {
  const std::string full = events.path() + "/" + spec.name;
  h5::Handle space = h5::make_dataspace({values.size()});
  h5::Handle dcpl = untimed_plist(H5P_DATASET_CREATE, events.file_name());
  H5Pset_layout(dcpl.id(), H5D_CONTIGUOUS);
  hid_t d = H5Dcreate2(events.id(), spec.name, h5::file_type(spec.type), space.id(), H5P_DEFAULT, dcpl.id(),
                       H5P_DEFAULT);
  if (d < 0) h5::fail(events.file_name(), full, "cannot create dataset");
  h5::Dataset ds(h5::Handle(d, H5Dclose), events.file_name(), full);
  ds.write_all(values.data(), values.size());
  ds.set_string_attr(kAttrUnit, spec.unit);
  ds.set_string_attr(kAttrDescription, spec.description);
  ds.close();
}

// Column k of the event table as a vector of its stored type.
std::vector<std::int64_t> int64_column(const std::vector<CatalogEvent>& ev, std::size_t k) {
  std::vector<std::int64_t> v;
  v.reserve(ev.size());
  for (const auto& e : ev) {
    switch (k) {
      case kEvIndexMinus: v.push_back(e.index_minus); break;
      case kEvIndexPlus: v.push_back(e.index_plus); break;
      case kEvStepMinus: v.push_back(e.step_minus); break;
      case kEvStepPlus: v.push_back(e.step_plus); break;
      case kEvSnapshotBefore: v.push_back(e.snapshot_before); break;
      case kEvSnapshotAfter: v.push_back(e.snapshot_after); break;
      case kEvSnapshotStepBefore: v.push_back(e.snapshot_step_before); break;
      case kEvSnapshotStepAfter: v.push_back(e.snapshot_step_after); break;
      case kEvWindow: v.push_back(e.window); break;
      default: break;
    }
  }
  return v;
}

double* double_field(CatalogEvent& e, std::size_t k) {
  switch (k) {
    case kEvTimeMinus: return &e.t_minus;
    case kEvTimePlus: return &e.t_plus;
    case kEvStrainMinus: return &e.strain_minus;
    case kEvStrainPlus: return &e.strain_plus;
    case kEvDuration: return &e.duration;
    case kEvDurationStrain: return &e.duration_strain;
    case kEvDnC: return &e.dn_C;
    case kEvDrhoEE: return &e.drho_EE;
    case kEvEnergyDrop: return &e.energy_drop;
    case kEvEnergyDropJ: return &e.energy_drop_J;
    case kEvPeakSigma: return &e.peak_sigma;
    default: return nullptr;
  }
}

std::int64_t* int64_field(CatalogEvent& e, std::size_t k) {
  switch (k) {
    case kEvIndexMinus: return &e.index_minus;
    case kEvIndexPlus: return &e.index_plus;
    case kEvStepMinus: return &e.step_minus;
    case kEvStepPlus: return &e.step_plus;
    case kEvSnapshotBefore: return &e.snapshot_before;
    case kEvSnapshotAfter: return &e.snapshot_after;
    case kEvSnapshotStepBefore: return &e.snapshot_step_before;
    case kEvSnapshotStepAfter: return &e.snapshot_step_after;
    case kEvWindow: return &e.window;
    default: return nullptr;
  }
}

void write_file(const std::string& tmp, const Catalog& c) {
  h5::quiet_errors();
  h5::Handle fapl = h5::make_plist(H5P_FILE_ACCESS);
  if (H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST) < 0)
    h5::fail(tmp, "/", "cannot request the latest file format");
  h5::Handle fcpl = untimed_plist(H5P_FILE_CREATE, tmp);
  hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id());
  if (f < 0) h5::fail(tmp, "/", "cannot create file");
  h5::Group root(h5::Handle(f, H5Fclose), tmp, "/");

  root.set_string_attr(kAttrSchemaName, kCatalogSchemaName);
  root.set_int_attr(kAttrSchemaVersion, kCatalogSchemaVersion, DType::kInt32);
  for (std::size_t k = 0; k < kCatalogRootAttributeCount; ++k) {
    const char* name = kCatalogRootAttributes[k].name;
    switch (k) {
      case kCatCreator: root.set_string_attr(name, c.creator); break;
      case kCatCreatorVersion: root.set_string_attr(name, c.creator_version); break;
      case kCatInputName: root.set_string_attr(name, c.input_name); break;
      case kCatInputSha256: root.set_string_attr(name, c.input_sha256); break;
      case kCatInputBytes: root.set_int_attr(name, c.input_bytes, DType::kInt64); break;
      case kCatInputSchema: root.set_string_attr(name, c.input_schema); break;
      case kCatNEvents: root.set_int_attr(name, static_cast<std::int64_t>(c.events.size()), DType::kInt64); break;
      default: break;
    }
  }
  {
    h5::Group params = create_group(root, kGroupCatalogParameters + 1);
    std::vector<std::pair<std::string, h5::Group>> sections;
    for (const auto& p : c.parameters) {
      auto it = sections.begin();
      while (it != sections.end() && it->first != p.section) ++it;
      if (it == sections.end()) {
        sections.emplace_back(p.section, create_group(params, p.section));
        it = sections.end() - 1;
      }
      it->second.set_string_attr(p.key, p.value);
      it->second.set_string_attr(p.key + kUnitSuffix, p.unit);
    }
    for (auto& s : sections) s.second.close();
    params.close();
  }
  {
    h5::Group events = create_group(root, kGroupCatalogEvents + 1);
    for (std::size_t k = 0; k < kCatalogColumnCount; ++k) {
      const CatalogColumnSpec& spec = kCatalogColumns[k];
      switch (spec.type) {
        case DType::kInt64: write_column(events, spec, int64_column(c.events, k)); break;
        case DType::kInt32: {
          std::vector<std::int32_t> v;
          for (const auto& e : c.events) v.push_back(e.type);
          write_column(events, spec, v);
          break;
        }
        case DType::kFloat64: {
          std::vector<double> v;
          for (CatalogEvent e : c.events) v.push_back(*double_field(e, k));
          write_column(events, spec, v);
          break;
        }
        default: h5::fail(tmp, spec.name, "column type not supported by the catalog writer");
      }
    }
    events.close();
  }
  root.close();
}

}  // namespace

void write_catalog(const std::string& path, const Catalog& c) {
  validate(path, c);
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  try {
    write_file(tmp, c);
    h5::sync_path(tmp, "the catalog");
    std::filesystem::rename(tmp, path);
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    h5::sync_path(dir.empty() ? "." : dir.string(), "the directory");
  } catch (const std::filesystem::filesystem_error& e) {
    std::filesystem::remove(tmp, ec);
    throw FormatError(path + ": cannot move the finished catalog into place: " + e.what());
  } catch (...) {
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

Catalog read_catalog(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  if (!f.has_attribute(kAttrSchemaName))
    f.fail(std::string("not a quakes catalog: root attribute '") + kAttrSchemaName + "' is missing (expected '" +
           kCatalogSchemaName + "')");
  const std::string name = f.string_attr(kAttrSchemaName);
  if (name != kCatalogSchemaName)
    f.fail(std::string(kAttrSchemaName) + ": expected '" + kCatalogSchemaName + "', found '" + name + "'");
  if (!f.has_attribute(kAttrSchemaVersion))
    f.fail(std::string("root attribute '") + kAttrSchemaVersion + "' is missing (expected " +
           std::to_string(kCatalogSchemaVersion) + ")");
  const std::int64_t version = f.int_attr(kAttrSchemaVersion);
  if (version != kCatalogSchemaVersion)
    f.fail(std::string(kAttrSchemaVersion) + ": expected " + std::to_string(kCatalogSchemaVersion) + ", found " +
           std::to_string(version) + " (this build reads " + kCatalogSchemaName + " version " +
           std::to_string(kCatalogSchemaVersion) + " only)");

  Catalog c;
  c.creator = f.string_attr(kCatalogRootAttributes[kCatCreator].name);
  c.creator_version = f.string_attr(kCatalogRootAttributes[kCatCreatorVersion].name);
  c.input_name = f.string_attr(kCatalogRootAttributes[kCatInputName].name);
  c.input_sha256 = f.string_attr(kCatalogRootAttributes[kCatInputSha256].name);
  c.input_bytes = f.int_attr(kCatalogRootAttributes[kCatInputBytes].name);
  c.input_schema = f.string_attr(kCatalogRootAttributes[kCatInputSchema].name);
  const std::int64_t n_events = f.int_attr(kCatalogRootAttributes[kCatNEvents].name);
  if (n_events < 0) f.fail("n_events is negative (" + std::to_string(n_events) + ")");

  {
    h5::Group params = f.open_group(kGroupCatalogParameters);
    c.parameters = read_parameter_groups(params);
  }

  const auto n = static_cast<std::size_t>(n_events);
  c.events.resize(n);
  h5::Group events = f.open_group(kGroupCatalogEvents);
  for (std::size_t k = 0; k < kCatalogColumnCount; ++k) {
    const CatalogColumnSpec& spec = kCatalogColumns[k];
    if (k >= kCatalogFirstOptional && !events.exists(spec.name)) continue;  // an older catalog: the defaults
    h5::Dataset d = events.open_dataset(spec.name);
    d.check_type(spec.type);
    const std::vector<hsize_t> dims = d.dims();
    if (dims != std::vector<hsize_t>{n})
      d.fail("shape " + h5::dims_text(dims) + ", expected (" + std::to_string(n) + ") = (n_events)");
    switch (spec.type) {
      case DType::kInt64: {
        const auto v = d.read_all<std::int64_t>();
        for (std::size_t i = 0; i < n; ++i) *int64_field(c.events[i], k) = v[i];
        break;
      }
      case DType::kInt32: {
        const auto v = d.read_all<std::int32_t>();
        for (std::size_t i = 0; i < n; ++i) c.events[i].type = v[i];
        break;
      }
      case DType::kFloat64: {
        const auto v = d.read_all<double>();
        for (std::size_t i = 0; i < n; ++i) *double_field(c.events[i], k) = v[i];
        break;
      }
      default: d.fail("column type not supported by the catalog reader");
    }
  }
  return c;
}

}  // namespace formats
