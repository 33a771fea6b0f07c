// tests/formats/test_checkpoint.cpp -- checkpoint files: a bit-exact round trip (NaN
// payloads, -0, denormals, extremes), sizes checked on writing and on reading.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "formats/checkpoint.h"
#include "formats_test_util.h"

namespace fs = std::filesystem;
using namespace formats;
using formatstest::expect_format_error;
using formatstest::TempDir;

namespace {

CheckpointData make_checkpoint() {
  CheckpointData c;
  c.creator_version = "0.1.0+test";
  c.config_text = "[scene]\nphi = 0.622\n";
  std::ostringstream rng;
  for (int k = 0; k < 312; ++k) rng << (k ? " " : "") << 0x9e3779b97f4a7c15ull * (k + 1);
  c.rng_state = rng.str();
  c.step = 123456789012;
  c.time = 1234.56789e-5;
  c.stage = 2;
  c.stage_step = 42;
  c.n_mobile = 3;
  c.bottom_x_offset = -0.1 / 3;
  c.top_x_offset = 0.1 / 3;
  c.top_z = 0.15217;
  c.strain = 30.000000000000004;
  c.box_x = 0.12;
  c.box_y = 0.08;
  c.accumulators = {1.0 / 3, -2.0 / 7, 0.0};
  // Doubles that a text round trip or a float conversion would damage.
  const double specials[] = {0.1,
                             -0.0,
                             std::numeric_limits<double>::denorm_min(),
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::lowest(),
                             std::numeric_limits<double>::infinity(),
                             std::bit_cast<double>(0x7ff8000000012345ull),  // NaN with a payload
                             1.0 / 3,
                             std::nextafter(1.0, 2.0)};
  const std::size_t n = 5;
  for (std::size_t k = 0; k < n; ++k) {
    c.id.push_back(static_cast<std::int64_t>(k) - 2);
    c.type.push_back(static_cast<std::int32_t>(k % 4 + 1));
    c.radius.push_back(specials[k % 9]);
    c.mass.push_back(1e-3 + k);
  }
  for (std::size_t k = 0; k < 3 * n; ++k) {
    c.position.push_back(specials[k % 9] * (k + 1));
    c.velocity.push_back(specials[(k + 3) % 9]);
    c.spin.push_back(std::bit_cast<double>(0x3ff0000000000000ull + k * 0x0123456789ull));
    c.force.push_back(-specials[(k + 5) % 9]);
    c.torque.push_back(std::ldexp(1.0, -1070 + static_cast<int>(k)));
  }
  c.hist_i = {0, 1};
  c.hist_j = {3, 4};
  c.hist_xi = {1e-7, -2e-7, 3e-300, specials[6], -0.0, 1.0 / 7};
  return c;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}
bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

}  // namespace

TEST(Checkpoint, RoundTripBitExact) {
  TempDir dir;
  const std::string path = dir.file("state.ck.h5");
  {
    std::ofstream(path) << "an older checkpoint";  // replaced by the rename
  }
  const CheckpointData c = make_checkpoint();
  write_checkpoint(path, c);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const CheckpointData g = read_checkpoint(path);
  EXPECT_EQ(g.creator_version, c.creator_version);
  EXPECT_EQ(g.config_text, c.config_text);
  EXPECT_EQ(g.rng_state, c.rng_state);
  EXPECT_EQ(g.step, c.step);
  EXPECT_EQ(g.stage, c.stage);
  EXPECT_EQ(g.stage_step, c.stage_step);
  EXPECT_EQ(g.n_mobile, c.n_mobile);
  EXPECT_EQ(g.id, c.id);
  EXPECT_EQ(g.type, c.type);
  EXPECT_EQ(g.hist_i, c.hist_i);
  EXPECT_EQ(g.hist_j, c.hist_j);
  // Every double bit for bit.
  using D = CheckpointData;
  const std::pair<const char*, double D::*> scalars[] = {
      {"time", &D::time},   {"bottom_x_offset", &D::bottom_x_offset}, {"top_x_offset", &D::top_x_offset},
      {"top_z", &D::top_z}, {"strain", &D::strain}, {"box_x", &D::box_x}, {"box_y", &D::box_y}};
  for (const auto& [name, field] : scalars) EXPECT_TRUE(same_bits(g.*field, c.*field)) << name;
  const std::pair<const char*, std::vector<double> D::*> arrays[] = {
      {"accumulators", &D::accumulators}, {"radius", &D::radius}, {"mass", &D::mass},
      {"position", &D::position},         {"velocity", &D::velocity}, {"spin", &D::spin},
      {"force", &D::force},               {"torque", &D::torque},     {"hist_xi", &D::hist_xi}};
  for (const auto& [name, field] : arrays) EXPECT_TRUE(same_bits(g.*field, c.*field)) << name;

  // No history pairs and no accumulators are legal.
  CheckpointData e = make_checkpoint();
  e.hist_i.clear();
  e.hist_j.clear();
  e.hist_xi.clear();
  e.accumulators.clear();
  write_checkpoint(path, e);
  const CheckpointData ge = read_checkpoint(path);
  EXPECT_TRUE(ge.hist_i.empty() && ge.hist_xi.empty() && ge.accumulators.empty());
  EXPECT_TRUE(same_bits(ge.position, e.position));
}

TEST(Checkpoint, SizesValidated) {
  TempDir dir;
  const std::string path = dir.file("state.ck.h5");
  CheckpointData c = make_checkpoint();
  c.torque.pop_back();
  expect_format_error([&] { write_checkpoint(path, c); }, {"state.ck.h5", "torque has 14 values, expected 15"});
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path + ".tmp"));

  write_checkpoint(path, make_checkpoint());
  {  // Replace /history/xi by one row short, as a damaged or foreign writer might.
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const char* xi = kCheckpointDatasets[kCkHistXi].path;
    ASSERT_GE(H5Ldelete(f, xi, H5P_DEFAULT), 0);
    hsize_t dims[2] = {1, 3};
    hid_t sp = H5Screate_simple(2, dims, nullptr);
    hid_t d = H5Dcreate2(f, xi, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d);
    H5Sclose(sp);
    H5Fclose(f);
  }
  expect_format_error([&] { read_checkpoint(path); }, {"state.ck.h5", "/history/xi", "shape (1, 3)", "expected (2, 3)"});
}

namespace {

// Flips one bit at a file offset.
void flip_bit(const std::string& path, haddr_t offset, int bit) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ (1 << bit));
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

}  // namespace

// A flipped bit in any array, anywhere in it, and any root scalar changed behind the writer's
// back (as an edit of config_text would): refused naming the dataset or the root attributes,
// never read as an altered state.
TEST(Checkpoint, EveryArrayAndScalarIsChecksummed) {
  TempDir dir;
  const std::string good = dir.file("good.ck.h5");
  CheckpointData c = make_checkpoint();
  c.run_id = "20261224T000000Z-0123456789abcdef";
  c.record_samples = 10, c.record_frames = 2, c.record_contacts = 7, c.held_slot = 1;
  write_checkpoint(good, c);
  const CheckpointData back = read_checkpoint(good);
  EXPECT_EQ(back.run_id, c.run_id);
  EXPECT_EQ(back.record_samples, 10);
  EXPECT_EQ(back.record_frames, 2);
  EXPECT_EQ(back.record_contacts, 7);
  EXPECT_EQ(back.held_slot, 1);
  for (const auto& s : kCheckpointDatasets) {
    haddr_t offset = HADDR_UNDEF;
    hsize_t bytes = 0;
    {
      hid_t f = H5Fopen(good.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      hid_t d = H5Dopen2(f, s.path, H5P_DEFAULT);
      offset = H5Dget_offset(d);
      bytes = H5Dget_storage_size(d);
      H5Dclose(d);
      H5Fclose(f);
    }
    if (bytes == 0) continue;  // an empty array has no bytes to flip
    ASSERT_NE(offset, HADDR_UNDEF) << s.path;
    for (hsize_t at : {hsize_t{0}, bytes / 2, bytes - 1}) {
      const std::string bad = dir.file("bad.ck.h5");
      fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
      flip_bit(bad, offset + at, static_cast<int>(at % 8));
      expect_format_error([&] { read_checkpoint(bad); }, {s.path, "SHA-256"});
    }
  }
  // a root scalar rewritten without its checksum
  for (const char* name : {"step", "config_text", "run_id", "record_samples", "held_slot"}) {
    const std::string bad = dir.file("edited.ck.h5");
    fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
    CheckpointData e = c;
    e.step += std::string(name) == "step";
    e.config_text += std::string(name) == "config_text" ? "[contact]\nmu0 = 9\n" : "";
    e.run_id += std::string(name) == "run_id" ? "x" : "";
    e.record_samples += std::string(name) == "record_samples";
    e.held_slot = std::string(name) == "held_slot" ? 0 : e.held_slot;
    write_checkpoint(dir.file("donor.ck.h5"), e);  // the edited value, written properly
    {
      hid_t src = H5Fopen(dir.file("donor.ck.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
      hid_t dst = H5Fopen(bad.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
      hid_t a = H5Aopen(src, name, H5P_DEFAULT);
      hid_t type = H5Aget_type(a), space = H5Aget_space(a);
      std::vector<char> buf(H5Aget_storage_size(a) + 64);
      if (H5Tis_variable_str(type) > 0) {
        char* text = nullptr;
        H5Aread(a, type, &text);
        H5Adelete(dst, name);
        hid_t b = H5Acreate2(dst, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
        H5Awrite(b, type, &text);
        H5Aclose(b);
        H5free_memory(text);
      } else {
        H5Aread(a, type, buf.data());
        hid_t b = H5Aopen(dst, name, H5P_DEFAULT);
        H5Awrite(b, type, buf.data());
        H5Aclose(b);
      }
      H5Tclose(type), H5Sclose(space), H5Aclose(a), H5Fclose(dst), H5Fclose(src);
    }
    expect_format_error([&] { read_checkpoint(bad); }, {"scalars_sha256"});
  }
}
