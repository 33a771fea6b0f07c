#include "formats/checkpoint.h"

#include <cstdio>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <type_traits>

#include "formats/h5.h"
#include "formats/sha256.h"

namespace formats {
namespace {

struct Sizes {
  hsize_t n = 0;  // spheres
  hsize_t h = 0;  // history pairs
  hsize_t a = 0;  // accumulators
};

std::vector<hsize_t> expected_dims(Shape s, const Sizes& z) {
  switch (s) {
    case Shape::kN: return {z.n};
    case Shape::kN3: return {z.n, 3};
    case Shape::kH: return {z.h};
    case Shape::kH3: return {z.h, 3};
    case Shape::kA: return {z.a};
    default: return {};
  }
}

const char* scalar_name(CheckpointScalar k) { return kCheckpointScalars[k].name; }
const char* optional_name(CheckpointOptionalScalar k) { return kCheckpointOptionalScalars[k].name; }

// Calls f(dataset, name, array) for every array of a checkpoint, in kCheckpointDatasets order.
template <class Data, class F>
void for_each_array(Data& c, F&& f) {
  f(kCkId, "id", c.id);
  f(kCkType, "type", c.type);
  f(kCkRadius, "radius", c.radius);
  f(kCkMass, "mass", c.mass);
  f(kCkPosition, "position", c.position);
  f(kCkVelocity, "velocity", c.velocity);
  f(kCkSpin, "spin", c.spin);
  f(kCkForce, "force", c.force);
  f(kCkTorque, "torque", c.torque);
  f(kCkHistI, "hist_i", c.hist_i);
  f(kCkHistJ, "hist_j", c.hist_j);
  f(kCkHistXi, "hist_xi", c.hist_xi);
  f(kCkAccumulators, "accumulators", c.accumulators);
}

void check_sizes(const std::string& path, const CheckpointData& c) {
  const std::size_t n = c.id.size(), h = c.hist_i.size();
  auto need = [&](const char* name, std::size_t got, std::size_t want, const char* rule) {
    if (got != want)
      throw FormatError(path + ": checkpoint: " + name + " has " + std::to_string(got) + " values, expected " +
                        std::to_string(want) + " (" + rule + ")");
  };
  for_each_array(c, [&](CheckpointDataset k, const char* name, const auto& v) {
    switch (kCheckpointDatasets[k].shape) {
      case Shape::kN: return need(name, v.size(), n, "N = size of id");
      case Shape::kN3: return need(name, v.size(), 3 * n, "3 N");
      case Shape::kH: return need(name, v.size(), h, "H = size of hist_i");
      case Shape::kH3: return need(name, v.size(), 3 * h, "3 H");
      default: return;  // the accumulators: any length
    }
  });
  if (c.n_mobile < 0 || static_cast<std::size_t>(c.n_mobile) > n)
    throw FormatError(path + ": checkpoint: n_mobile must be in [0, " + std::to_string(n) + "] (got " +
                      std::to_string(c.n_mobile) + ")");
}

template <class T>
std::string bytes_sha256(const std::vector<T>& v) {
  return sha256_hex(std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)));
}

// Every root scalar but the checksum itself, in a fixed order, as exact bytes: what
// scalars_sha256 covers.
std::string scalar_bytes(const CheckpointData& c) {
  std::string b;
  auto text = [&](const std::string& s) { b += std::to_string(s.size()) + ":" + s + ";"; };
  auto raw = [&](const auto& v) { b.append(reinterpret_cast<const char*>(&v), sizeof v); };
  text(c.creator_version);
  text(c.config_text);
  text(c.rng_state);
  text(c.run_id);
  raw(c.step), raw(c.time), raw(c.stage), raw(c.stage_step), raw(c.n_mobile);
  raw(c.bottom_x_offset), raw(c.top_x_offset), raw(c.top_z), raw(c.strain), raw(c.box_x), raw(c.box_y);
  raw(c.dt), raw(c.interval_steps_left), raw(c.intervals_done);
  raw(c.record_samples), raw(c.record_frames), raw(c.record_contacts), raw(c.held_slot);
  const std::int64_t n = static_cast<std::int64_t>(c.id.size()), h = static_cast<std::int64_t>(c.hist_i.size());
  raw(n), raw(h);
  return b;
}

template <class T>
void put(h5::File& f, CheckpointDataset k, const std::vector<T>& v, const Sizes& z) {
  const DatasetSpec& s = kCheckpointDatasets[k];
  h5::Dataset d = f.create_fixed(s.path, s.type, expected_dims(s.shape, z));
  d.set_string_attr(kAttrUnit, s.unit);
  d.set_string_attr(kAttrDescription, s.description);
  d.set_string_attr(kAttrSha256, bytes_sha256(v));
  d.write_all(v.data(), v.size());
}

template <class T>
std::vector<T> get(const h5::File& f, CheckpointDataset k, const Sizes& z, bool checked) {
  const DatasetSpec& s = kCheckpointDatasets[k];
  h5::Dataset d = f.open_dataset(s.path);
  d.check_type(s.type);
  const std::vector<hsize_t> dims = d.dims(), want = expected_dims(s.shape, z);
  if (dims != want)
    d.fail("shape " + h5::dims_text(dims) + ", expected " + h5::dims_text(want) + " = " + shape_name(s.shape) + " with N = " +
           std::to_string(z.n) + " (" + scalar_name(kCkNSpheres) + "), H = " + std::to_string(z.h) + " (" +
           scalar_name(kCkNHistory) + ")");
  std::vector<T> v = d.read_all<T>();
  if (checked) {
    if (!d.has_attribute(kAttrSha256)) d.fail(std::string("no ") + kAttrSha256 + " attribute (required in version 2)");
    if (d.string_attr(kAttrSha256) != bytes_sha256(v))
      d.fail("its values do not match their SHA-256: the checkpoint is damaged (restore it from a copy, or resume "
             "from another checkpoint)");
  }
  return v;
}

void write_file(const std::string& tmp, const CheckpointData& c) {
  const Sizes z{c.id.size(), c.hist_i.size(), c.accumulators.size()};
  h5::File f = h5::File::create(tmp);
  f.set_string_attr(kAttrSchemaName, kCheckpointSchemaName);
  f.set_int_attr(kAttrSchemaVersion, kCheckpointSchemaVersion, DType::kInt32);
  f.set_string_attr(scalar_name(kCkCreatorVersion), c.creator_version);
  f.set_string_attr(scalar_name(kCkConfigText), c.config_text);
  f.set_string_attr(scalar_name(kCkRngState), c.rng_state);
  f.set_int_attr(scalar_name(kCkStep), c.step, DType::kInt64);
  f.set_double_attr(scalar_name(kCkTime), c.time);
  f.set_int_attr(scalar_name(kCkStage), c.stage, DType::kInt32);
  f.set_int_attr(scalar_name(kCkStageStep), c.stage_step, DType::kInt64);
  f.set_int_attr(scalar_name(kCkNMobile), c.n_mobile, DType::kInt64);
  f.set_int_attr(scalar_name(kCkNSpheres), static_cast<std::int64_t>(z.n), DType::kInt64);
  f.set_int_attr(scalar_name(kCkNHistory), static_cast<std::int64_t>(z.h), DType::kInt64);
  f.set_double_attr(scalar_name(kCkBottomXOffset), c.bottom_x_offset);
  f.set_double_attr(scalar_name(kCkTopXOffset), c.top_x_offset);
  f.set_double_attr(scalar_name(kCkTopZ), c.top_z);
  f.set_double_attr(scalar_name(kCkStrain), c.strain);
  f.set_double_attr(scalar_name(kCkBoxX), c.box_x);
  f.set_double_attr(scalar_name(kCkBoxY), c.box_y);
  f.set_double_attr(optional_name(kCkDt), c.dt);
  f.set_int_attr(optional_name(kCkIntervalLeft), c.interval_steps_left, DType::kInt64);
  f.set_int_attr(optional_name(kCkIntervalsDone), c.intervals_done, DType::kInt64);
  f.set_string_attr(optional_name(kCkRunId), c.run_id);
  f.set_int_attr(optional_name(kCkRecordSamples), c.record_samples, DType::kInt64);
  f.set_int_attr(optional_name(kCkRecordFrames), c.record_frames, DType::kInt64);
  f.set_int_attr(optional_name(kCkRecordContacts), c.record_contacts, DType::kInt64);
  f.set_int_attr(optional_name(kCkHeldSlot), c.held_slot, DType::kInt32);
  f.set_string_attr(optional_name(kCkScalarsSha256), sha256_hex(scalar_bytes(c)));
  for_each_array(c, [&](CheckpointDataset k, const char*, const auto& v) { put(f, k, v, z); });
  f.flush();
  f.close();
}

}  // namespace

void write_checkpoint(const std::string& path, const CheckpointData& c) {
  check_sizes(path, c);
  const std::string tmp = path + ".tmp";
  try {
    write_file(tmp, c);
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
  // The data must be on disk before the rename makes it the checkpoint, or a power cut
  // could leave an empty file under the old name.
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw FormatError(path + ": cannot rename " + tmp + " over it: " + std::strerror(err));
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  h5::sync_path(dir.empty() ? "." : dir.string(), "the checkpoint directory");
}

static CheckpointData read_checkpoint_unchecked(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  if (!f.has_attribute(kAttrSchemaName))
    f.fail(std::string("not a shearsim checkpoint: root attribute '") + kAttrSchemaName + "' is missing (expected '" +
           kCheckpointSchemaName + "')");
  const std::string name = f.string_attr(kAttrSchemaName);
  if (name != kCheckpointSchemaName)
    f.fail(std::string(kAttrSchemaName) + ": expected '" + kCheckpointSchemaName + "', found '" + name + "'" +
           (name == kRecordSchemaName ? "; this is a run record, not a checkpoint" : ""));
  if (!f.has_attribute(kAttrSchemaVersion))
    f.fail(std::string("root attribute '") + kAttrSchemaVersion + "' is missing (expected " +
           std::to_string(kCheckpointSchemaVersion) + ")");
  const std::int64_t version = f.int_attr(kAttrSchemaVersion);
  if (version != 1 && version != kCheckpointSchemaVersion)
    f.fail(std::string(kAttrSchemaVersion) + ": expected " + std::to_string(kCheckpointSchemaVersion) + ", found " +
           std::to_string(version) + " (this build reads " + kCheckpointSchemaName + " versions 1 and " +
           std::to_string(kCheckpointSchemaVersion) + ")");
  const bool v2 = version >= 2;

  CheckpointData c;
  c.creator_version = f.string_attr(scalar_name(kCkCreatorVersion));
  c.config_text = f.string_attr(scalar_name(kCkConfigText));
  c.rng_state = f.string_attr(scalar_name(kCkRngState));
  c.step = f.int_attr(scalar_name(kCkStep));
  c.time = f.double_attr(scalar_name(kCkTime));
  c.stage = static_cast<std::int32_t>(f.int_attr(scalar_name(kCkStage)));
  c.stage_step = f.int_attr(scalar_name(kCkStageStep));
  c.n_mobile = f.int_attr(scalar_name(kCkNMobile));
  const std::int64_t n = f.int_attr(scalar_name(kCkNSpheres)), h = f.int_attr(scalar_name(kCkNHistory));
  if (n < 0 || h < 0)
    f.fail(std::string(scalar_name(kCkNSpheres)) + " and " + scalar_name(kCkNHistory) + " must be >= 0 (found " +
           std::to_string(n) + ", " + std::to_string(h) + ")");
  if (c.n_mobile < 0 || c.n_mobile > n)
    f.fail(std::string(scalar_name(kCkNMobile)) + ": expected a value in [0, " + std::to_string(n) + "], found " +
           std::to_string(c.n_mobile));
  c.bottom_x_offset = f.double_attr(scalar_name(kCkBottomXOffset));
  c.top_x_offset = f.double_attr(scalar_name(kCkTopXOffset));
  c.top_z = f.double_attr(scalar_name(kCkTopZ));
  c.strain = f.double_attr(scalar_name(kCkStrain));
  c.box_x = f.double_attr(scalar_name(kCkBoxX));
  c.box_y = f.double_attr(scalar_name(kCkBoxY));
  if (f.has_attribute(optional_name(kCkDt))) c.dt = f.double_attr(optional_name(kCkDt));
  if (f.has_attribute(optional_name(kCkIntervalLeft))) c.interval_steps_left = f.int_attr(optional_name(kCkIntervalLeft));
  if (f.has_attribute(optional_name(kCkIntervalsDone))) c.intervals_done = f.int_attr(optional_name(kCkIntervalsDone));
  if (v2) {
    for (CheckpointOptionalScalar k : {kCkRunId, kCkRecordSamples, kCkRecordFrames, kCkRecordContacts, kCkHeldSlot, kCkScalarsSha256})
      if (!f.has_attribute(optional_name(k))) f.fail(std::string("root attribute '") + optional_name(k) + "' is missing (required in version 2)");
    c.run_id = f.string_attr(optional_name(kCkRunId));
    c.record_samples = f.int_attr(optional_name(kCkRecordSamples));
    c.record_frames = f.int_attr(optional_name(kCkRecordFrames));
    c.record_contacts = f.int_attr(optional_name(kCkRecordContacts));
    c.held_slot = static_cast<std::int32_t>(f.int_attr(optional_name(kCkHeldSlot)));
    if (c.held_slot < -1 || c.held_slot > 1)
      f.fail(std::string(optional_name(kCkHeldSlot)) + ": expected -1, 0 or 1, found " + std::to_string(c.held_slot));
  }
  if (!(c.dt >= 0) || c.interval_steps_left < 0 || c.intervals_done < 0)
    f.fail(std::string("step control: ") + optional_name(kCkDt) + " = " + std::to_string(c.dt) + ", " +
           optional_name(kCkIntervalLeft) + " = " + std::to_string(c.interval_steps_left) + ", " +
           optional_name(kCkIntervalsDone) + " = " + std::to_string(c.intervals_done) + "; expected values >= 0");

  Sizes z{static_cast<hsize_t>(n), static_cast<hsize_t>(h), 0};
  {
    // The accumulators have no size of their own to check against; they only must be 1-D.
    h5::Dataset acc = f.open_dataset(kCheckpointDatasets[kCkAccumulators].path);
    const auto dims = acc.dims();
    if (dims.size() != 1) acc.fail("shape " + h5::dims_text(dims) + ", expected (A)");
    z.a = dims[0];
  }
  for_each_array(c, [&](CheckpointDataset k, const char*, auto& v) {
    v = get<typename std::decay_t<decltype(v)>::value_type>(f, k, z, v2);
  });
  if (v2 && f.string_attr(optional_name(kCkScalarsSha256)) != sha256_hex(scalar_bytes(c)))
    f.fail(std::string("its root attributes (step, time, configuration, ...) do not match ") + optional_name(kCkScalarsSha256) +
           ": the checkpoint is damaged or was edited (restore it from a copy, or resume from another checkpoint)");
  return c;
}

CheckpointData read_checkpoint(const std::string& path) {
  try {
    return read_checkpoint_unchecked(path);
  } catch (const FormatError&) {
    throw;
  } catch (const std::exception& e) {
    // a damaged file can make HDF5 report absurd sizes (bad_alloc, length_error)
    throw FormatError(path + ": cannot read the checkpoint (" + e.what() + "): the file is damaged");
  }
}

}  // namespace formats
