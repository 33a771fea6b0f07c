// fuzz/fuzz_record.cpp -- the record reader: formats::RecordReader and quakes::read_run.
//
// Raw mutated HDF5 bytes mostly exercise libhdf5's own parsers (and crash inside them, which
// is not our code), so by default the input is a list of structured edits applied through
// the HDF5 API to a small valid record written at start-up by formats::RecordWriter: delete a
// dataset, group or attribute; replace a dataset by one of another type, rank, shape and
// contents; overwrite some values of a dataset; give an attribute another type or value; add
// a parameter section. The edited file is then read as quakes reads it (read_run) and through
// every RecordReader accessor. A clean refusal is formats::FormatError (file and schema) or
// quakes::DataError (unusable series); any other exception, a sanitizer report or an
// accepted file whose arrays disagree with their counts is a finding.
//
// Built with FUZZ_RECORD_RAW (target fuzz_record_raw), the input is the file itself instead.
#include <hdf5.h>

#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "formats/record.h"
#include "formats/schema.h"
#include "fuzz/temp_file.h"
#include "quakes/analysis/errors.h"
#include "quakes/io/run.h"

namespace {

[[noreturn]] void violated(const std::string& what) {
  std::fprintf(stderr, "accepted record breaks the reader's contract: %s\n", what.c_str());
  std::abort();
}

// Reads everything a reader can ask for; refusals are fine, inconsistent answers are not.
void read_all(const std::string& path) {
  try {
    const quakes::Run r = quakes::read_run(path);
    const std::size_t n = r.step.size();
    for (const auto* v : {&r.time, &r.strain, &r.n_C, &r.rho_EE, &r.shear_stress, &r.inertia_number, &r.mean_mu,
                          &r.frac_sliding})
      if (v->size() != n) violated("read_run series of different lengths");
  } catch (const formats::FormatError&) {
  } catch (const quakes::DataError&) {
  }
  try {
    formats::RecordReader reader(path);
    const formats::RecordHeader& h = reader.header();
    const std::size_t n = h.id.size();
    if (h.type.size() != n || h.radius.size() != n) violated("particle arrays of different lengths");
    const std::size_t samples = reader.n_samples();
    if (reader.sample_stage().size() != samples) violated("stage column length differs from n_samples");
    for (const auto& o : formats::kObservables) {
      try {
        const formats::Series s = reader.observable(o.name);
        if (s.step.size() != samples || s.time.size() != samples || s.value.size() != samples)
          violated(std::string("observable ") + o.name + " length differs from n_samples");
      } catch (const formats::FormatError&) {
      }
    }
    if (reader.snapshot_steps().size() != reader.n_snapshots()) violated("snapshot_steps length");
    for (std::size_t k = 0; k < reader.n_snapshots(); ++k) {
      const formats::Snapshot s = reader.snapshot(k);
      const std::size_t m = s.ci.size();
      if (s.position.size() != 3 * n || s.velocity.size() != 3 * n || s.spin.size() != 3 * n)
        violated("snapshot particle arrays are not 3 N");
      if (s.cj.size() != m || s.delta.size() != m || s.f_n.size() != m || s.e_n.size() != m ||
          s.sliding.size() != m || s.f_t.size() != 3 * m || s.xi.size() != 3 * m)
        violated("snapshot contact arrays of different lengths");
    }
    for (const auto& p : h.parameters) reader.parameter(p.section, p.key);
    try {
      reader.parameter("no such", "parameter");
      violated("a missing parameter was found");
    } catch (const formats::FormatError&) {
    }
  } catch (const formats::FormatError&) {
  }
}

#ifndef FUZZ_RECORD_RAW

// The valid record every input starts from: 6 spheres (4 mobile), preparation and shear
// samples, three snapshots with 2, 0 and 1 contacts.
void write_base(const std::string& path) {
  formats::RecordHeader h;
  h.creator_version = "fuzz";
  h.config_text = "[scene]\nphi = 0.6\n";
  h.parameters = {{"derived", "z0", "0.05", "m"}, {"scene", "phi", "0.6", "1"}, {"contact", "model", "sh", ""}};
  for (std::int64_t k = 0; k < 6; ++k) {
    h.id.push_back(k + 1);
    h.type.push_back(k < 4 ? static_cast<std::int32_t>(1 + k % 2) : static_cast<std::int32_t>(k - 1));
    h.radius.push_back(k % 2 ? 0.0055 : 0.0045);
  }
  h.n_mobile = 4;
  h.box_x = 0.02;
  h.box_y = 0.02;
  formats::RecordWriter w(path, h);
  std::vector<double> row(formats::kObsCount, 0.5);
  for (std::int64_t i = 0; i < 12; ++i) {
    row[formats::kStrain] = 0.01 * static_cast<double>(i);
    row[formats::kNC] = 4.0 + 0.1 * static_cast<double>(i % 3);
    w.append_sample(100 * i, 0.001 * static_cast<double>(i), row.data(), i < 4 ? 1 : 3);
    if (i % 4 == 3) {
      formats::Snapshot s;
      s.step = 100 * i;
      s.time = 0.001 * static_cast<double>(i);
      s.strain = row[formats::kStrain];
      s.position.assign(18, 0.01);
      s.velocity.assign(18, 0.0);
      s.spin.assign(18, 0.0);
      const std::size_t m = i == 3 ? 2 : i == 7 ? 0 : 1;
      for (std::size_t c = 0; c < m; ++c) {
        s.ci.push_back(static_cast<std::int64_t>(c));
        s.cj.push_back(static_cast<std::int64_t>(c + 1));
        s.delta.push_back(1e-5);
        s.f_n.push_back(0.1);
        s.e_n.push_back(1e-7);
        s.sliding.push_back(0);
        for (int k = 0; k < 3; ++k) {
          s.f_t.push_back(0.01);
          s.xi.push_back(1e-6);
        }
      }
      w.append_snapshot(s);
    }
  }
  w.close();
}

std::vector<std::string> dataset_paths() {
  std::vector<std::string> p;
  for (const auto& d : formats::kRecordDatasets) p.push_back(d.path);
  for (const auto& l : formats::kRecordLinks) p.push_back(l.path);
  for (std::size_t k = 0; k < formats::kObsCount; ++k)
    for (const char* f : {"value", "step", "time"}) p.push_back(formats::observable_path(k, f));
  return p;
}

const std::vector<std::string> kGroups = {"/", formats::kGroupH5md, formats::kGroupCreator,
                                          formats::kGroupParameters, "/parameters/derived", "/parameters/scene",
                                          "/parameters/contact", formats::kGroupParticles, formats::kGroupBox,
                                          formats::kGroupObservables, formats::kGroupContacts,
                                          "/observables/strain", "/observables/stage", "/particles/all/position"};
const std::vector<std::string> kAttrNames = {
    formats::kAttrSchemaName, formats::kAttrSchemaVersion, formats::kAttrName, formats::kAttrVersion,
    formats::kAttrConfigText, formats::kAttrNMobile, formats::kAttrUnit, "z0", "z0__unit", "phi", "model", "x"};

const std::string& pick(FuzzedDataProvider& in, const std::vector<std::string>& from) {
  return from[in.ConsumeIntegralInRange<std::size_t>(0, from.size() - 1)];
}

std::int64_t fuzz_int(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: return in.ConsumeIntegralInRange<std::int64_t>(-2, 20);
    case 1: return in.PickValueInArray<std::int64_t>({std::numeric_limits<std::int64_t>::max(),
                                                      std::numeric_limits<std::int64_t>::min(), 1LL << 32, 1LL << 62,
                                                      std::numeric_limits<std::int32_t>::max()});
    default: return in.ConsumeIntegral<std::int64_t>();
  }
}

double fuzz_double(FuzzedDataProvider& in) {
  switch (in.ConsumeIntegralInRange(0, 3)) {
    case 0: return 0.01 * in.ConsumeIntegralInRange(-10, 100);
    case 1: return in.PickValueInArray<double>({NAN, INFINITY, -INFINITY, 0.0, -0.0, 1e308, -1e308, 5e-324});
    default: return in.ConsumeFloatingPoint<double>();
  }
}

// Element types a replacement dataset or an attribute may get.
hid_t pick_type(FuzzedDataProvider& in) {
  return in.PickValueInArray<hid_t>({H5T_STD_I64LE, H5T_STD_I32LE, H5T_STD_U8LE, H5T_IEEE_F64LE, H5T_IEEE_F32LE,
                                     H5T_STD_U64LE, H5T_C_S1});
}

// Writes n values of a numeric dataset or attribute through int64 or double memory buffers.
void fill_values(FuzzedDataProvider& in, hid_t type, std::size_t n, std::vector<std::int64_t>& iv,
                 std::vector<double>& dv) {
  const bool is_float = H5Tget_class(type) == H5T_FLOAT;
  for (std::size_t k = 0; k < n; ++k) {
    if (is_float)
      dv.push_back(fuzz_double(in));
    else
      iv.push_back(fuzz_int(in));
  }
}

// Replaces a dataset by one of a chosen type and shape (at most 4096 elements: huge sparse
// datasets would only test the allocator) filled with chosen values.
void replace_dataset(hid_t file, const std::string& path, FuzzedDataProvider& in) {
  H5Ldelete(file, path.c_str(), H5P_DEFAULT);
  const hid_t type = pick_type(in);
  const int rank = in.ConsumeIntegralInRange(0, 3);
  hsize_t dims[3] = {1, 1, 1};
  std::size_t n = 1;
  for (int k = 0; k < rank; ++k) {
    dims[k] = in.ConsumeIntegralInRange<hsize_t>(0, 16);
    n *= dims[k];
  }
  const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  hid_t ftype = H5Tcopy(type);
  if (H5Tget_class(type) == H5T_STRING) H5Tset_size(ftype, in.ConsumeBool() ? H5T_VARIABLE : 8);
  const hid_t d = H5Dcreate2(file, path.c_str(), ftype, space, lcpl, H5P_DEFAULT, H5P_DEFAULT);
  if (d >= 0 && H5Tget_class(type) != H5T_STRING) {
    std::vector<std::int64_t> iv;
    std::vector<double> dv;
    fill_values(in, type, n, iv, dv);
    if (!dv.empty()) H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, dv.data());
    if (!iv.empty()) H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, iv.data());
  }
  if (d >= 0) H5Dclose(d);
  H5Tclose(ftype);
  H5Pclose(lcpl);
  H5Sclose(space);
}

// Overwrites a few elements of a numeric dataset, keeping its type and shape.
void edit_values(hid_t file, const std::string& path, FuzzedDataProvider& in) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  if (d < 0) return;
  const hid_t space = H5Dget_space(d);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  const hid_t type = H5Dget_type(d);
  const H5T_class_t cls = H5Tget_class(type);
  if (n > 0 && n <= 65536 && (cls == H5T_INTEGER || cls == H5T_FLOAT)) {
    const std::size_t count = static_cast<std::size_t>(n);
    const int edits = in.ConsumeIntegralInRange(1, 4);
    if (cls == H5T_FLOAT) {
      std::vector<double> v(count);
      H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      for (int e = 0; e < edits; ++e) v[in.ConsumeIntegralInRange<std::size_t>(0, count - 1)] = fuzz_double(in);
      H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    } else {
      std::vector<std::int64_t> v(count);
      H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
      for (int e = 0; e < edits; ++e) v[in.ConsumeIntegralInRange<std::size_t>(0, count - 1)] = fuzz_int(in);
      H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    }
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(d);
}

// Gives an attribute of an object another type and value (or removes it).
void edit_attribute(hid_t file, const std::string& object, const std::string& name, FuzzedDataProvider& in) {
  const hid_t obj = H5Oopen(file, object.c_str(), H5P_DEFAULT);
  if (obj < 0) return;
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  if (in.ConsumeBool()) {
    const hid_t type = pick_type(in);
    const int rank = in.ConsumeIntegralInRange(0, 1);
    const hsize_t dim = in.ConsumeIntegralInRange<hsize_t>(0, 4);
    const std::size_t n = rank == 0 ? 1 : dim;
    const hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &dim, nullptr);
    if (H5Tget_class(type) == H5T_STRING) {
      // Variable-length (as the writer stores them) or fixed-length, null-padded strings.
      const std::size_t fixed = in.ConsumeBool() ? in.ConsumeIntegralInRange<std::size_t>(1, 16) : 0;
      const hid_t st = H5Tcopy(H5T_C_S1);
      H5Tset_size(st, fixed ? fixed : H5T_VARIABLE);
      std::vector<std::string> text;
      for (std::size_t k = 0; k < n; ++k) text.push_back(in.ConsumeRandomLengthString(64));
      std::vector<const char*> ptr;
      std::vector<char> packed;
      for (const auto& t : text) {
        ptr.push_back(t.c_str());
        for (std::size_t c = 0; c < fixed; ++c) packed.push_back(c < t.size() ? t[c] : '\0');
      }
      const hid_t a = H5Acreate2(obj, name.c_str(), st, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) {
        if (!ptr.empty()) H5Awrite(a, st, fixed ? static_cast<const void*>(packed.data()) : ptr.data());
        H5Aclose(a);
      }
      H5Tclose(st);
    } else {
      std::vector<std::int64_t> iv;
      std::vector<double> dv;
      fill_values(in, type, n, iv, dv);
      const hid_t a = H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
      if (a >= 0) {
        if (!dv.empty()) H5Awrite(a, H5T_NATIVE_DOUBLE, dv.data());
        if (!iv.empty()) H5Awrite(a, H5T_NATIVE_INT64, iv.data());
        H5Aclose(a);
      }
    }
    H5Sclose(space);
  }
  H5Oclose(obj);
}

void apply_edits(const std::string& path, FuzzedDataProvider& in) {
  static const std::vector<std::string> datasets = dataset_paths();
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (file < 0) std::abort();  // the copy of the base record must open: a broken harness
  const int n_edits = in.ConsumeIntegralInRange(1, 6);
  for (int e = 0; e < n_edits && in.remaining_bytes() > 0; ++e) {
    switch (in.ConsumeIntegralInRange(0, 5)) {
      case 0: H5Ldelete(file, pick(in, datasets).c_str(), H5P_DEFAULT); break;
      case 1: replace_dataset(file, pick(in, datasets), in); break;
      case 2: edit_values(file, pick(in, datasets), in); break;
      case 3: {
        const std::string& object = pick(in, kGroups);
        edit_attribute(file, object, pick(in, kAttrNames), in);
        break;
      }
      case 4: H5Ldelete(file, pick(in, kGroups).c_str(), H5P_DEFAULT); break;
      default: {
        // A new parameter section (or attribute of an existing one) with a chosen name.
        const std::string section = "/parameters/" + in.ConsumeRandomLengthString(12);
        const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
        H5Pset_create_intermediate_group(lcpl, 1);
        hid_t g = H5Gopen2(file, section.c_str(), H5P_DEFAULT);
        if (g < 0) g = H5Gcreate2(file, section.c_str(), lcpl, H5P_DEFAULT, H5P_DEFAULT);
        H5Pclose(lcpl);
        if (g >= 0) {
          H5Gclose(g);
          edit_attribute(file, section, in.ConsumeRandomLengthString(12), in);
        }
      }
    }
  }
  H5Fclose(file);
}

#endif  // FUZZ_RECORD_RAW

}  // namespace

#ifdef FUZZ_RECORD_RAW

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::RemoveAtExit cleanup{fuzz::temp_path(".h5")};
  read_all(fuzz::write_temp(data, size, ".h5"));
  return 0;
}

#else

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string base = fuzz::temp_path(".base.h5");
  static const fuzz::RemoveAtExit cleanup_base{base};
  static const fuzz::RemoveAtExit cleanup{fuzz::temp_path(".h5")};
  static const bool written = [&] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    write_base(base);
    // fuzz/run.sh seeds fuzz_record_raw with this record.
    if (const char* out = std::getenv("FUZZ_RECORD_BASE_OUT"))
      std::filesystem::copy_file(base, out, std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)written;
  const std::string path = fuzz::temp_path(".h5");
  std::filesystem::copy_file(base, path, std::filesystem::copy_options::overwrite_existing);
  FuzzedDataProvider in(data, size);
  apply_edits(path, in);
  read_all(path);
  return 0;
}

#endif
