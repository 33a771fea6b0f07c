// tests/quakes/test_catalog.cpp -- the event catalog file (formats/catalog.h): round trip,
// byte-identical regeneration (also across a clock second, which would change HDF5 object
// timestamps), refusal of a wrong schema, the schema document, and the input checksum.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "formats/catalog.h"
#include "formats/schema.h"
#include "quakes/io/sha256.h"
#include "test_util.h"

using namespace formats;

namespace {

Catalog sample_catalog(std::size_t n_events) {
  Catalog c;
  c.creator_version = "0.1.0+test";
  c.input_name = "run.h5";
  c.input_sha256 = std::string(64, 'a');
  c.input_bytes = 12345;
  c.input_schema = "shearsim-record/1";
  c.parameters = {{"detect", "threshold", "5", "1"}, {"detect", "merge_gap", "0.003", "1"},
                  {"increments", "dt_q", "0.006", "1"}, {"derived", "z0_source", "parameters/derived/z0", ""}};
  for (std::size_t k = 0; k < n_events; ++k) {
    CatalogEvent e;
    e.index_minus = static_cast<std::int64_t>(10 * k);
    e.index_plus = e.index_minus + 1;
    e.step_minus = 1000 + 100 * e.index_minus;
    e.step_plus = e.step_minus + 100;
    e.t_minus = 0.1 * static_cast<double>(k);
    e.t_plus = e.t_minus + 0.005;
    e.strain_minus = 0.01 * static_cast<double>(k) + 1.0 / 3.0;
    e.strain_plus = e.strain_minus + 0.0005;
    e.duration = 0.005;
    e.duration_strain = 0.0005;
    e.dn_C = k % 2 ? -0.3 : 0.4;
    e.drho_EE = -1.5 - static_cast<double>(k);
    e.energy_drop = -e.drho_EE;
    e.energy_drop_J = k == 1 ? std::nan("") : e.energy_drop * 2.5e-4;
    e.peak_sigma = 12.5;
    e.type = k % 2 ? 2 : 1;
    e.snapshot_before = static_cast<std::int64_t>(k);
    e.snapshot_after = static_cast<std::int64_t>(k) + 1;
    e.snapshot_step_before = 2000 * e.snapshot_before;
    e.snapshot_step_after = 2000 * e.snapshot_after;
    c.events.push_back(e);
  }
  return c;
}

void expect_same(const CatalogEvent& a, const CatalogEvent& b) {
  EXPECT_EQ(a.index_minus, b.index_minus);
  EXPECT_EQ(a.index_plus, b.index_plus);
  EXPECT_EQ(a.step_minus, b.step_minus);
  EXPECT_EQ(a.step_plus, b.step_plus);
  EXPECT_EQ(a.t_minus, b.t_minus);
  EXPECT_EQ(a.t_plus, b.t_plus);
  EXPECT_EQ(a.strain_minus, b.strain_minus);
  EXPECT_EQ(a.strain_plus, b.strain_plus);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.duration_strain, b.duration_strain);
  EXPECT_EQ(a.dn_C, b.dn_C);
  EXPECT_EQ(a.drho_EE, b.drho_EE);
  EXPECT_EQ(a.energy_drop, b.energy_drop);
  EXPECT_TRUE(a.energy_drop_J == b.energy_drop_J || (std::isnan(a.energy_drop_J) && std::isnan(b.energy_drop_J)));
  EXPECT_EQ(a.peak_sigma, b.peak_sigma);
  EXPECT_EQ(a.type, b.type);
  EXPECT_EQ(a.snapshot_before, b.snapshot_before);
  EXPECT_EQ(a.snapshot_after, b.snapshot_after);
  EXPECT_EQ(a.snapshot_step_before, b.snapshot_step_before);
  EXPECT_EQ(a.snapshot_step_after, b.snapshot_step_after);
}

}  // namespace

TEST(Catalog, RoundTrip) {
  testutil::TempDir dir;
  for (std::size_t n : {0u, 1u, 5u}) {
    const Catalog c = sample_catalog(n);
    const std::string path = dir.file("c" + std::to_string(n) + ".h5");
    write_catalog(path, c);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    const Catalog r = read_catalog(path);
    EXPECT_EQ(r.creator, "quakes");
    EXPECT_EQ(r.creator_version, c.creator_version);
    EXPECT_EQ(r.input_name, c.input_name);
    EXPECT_EQ(r.input_sha256, c.input_sha256);
    EXPECT_EQ(r.input_bytes, c.input_bytes);
    EXPECT_EQ(r.input_schema, c.input_schema);
    ASSERT_EQ(r.parameters.size(), c.parameters.size());
    // Grouped by section in order of first appearance, keys in written order.
    EXPECT_EQ(r.parameters[0].key, "threshold");
    EXPECT_EQ(r.parameters[1].key, "merge_gap");
    EXPECT_EQ(r.parameters[2].section, "increments");
    EXPECT_EQ(r.parameters[3].value, "parameters/derived/z0");
    EXPECT_EQ(r.parameters[3].unit, "");
    ASSERT_EQ(r.events.size(), n);
    for (std::size_t k = 0; k < n; ++k) expect_same(r.events[k], c.events[k]);
  }
}

TEST(Catalog, RegeneratedIsByteIdentical) {
  testutil::TempDir dir;
  const Catalog c = sample_catalog(7);
  write_catalog(dir.file("a.h5"), c);
  // HDF5 timestamps have a resolution of one second: wait past it so that any stored time
  // would differ.
  std::this_thread::sleep_for(std::chrono::milliseconds(1100));
  write_catalog(dir.file("b.h5"), c);
  const std::string a = testutil::read_file(dir.file("a.h5")), b = testutil::read_file(dir.file("b.h5"));
  ASSERT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "catalogs of the same content differ in their bytes";
  // Overwriting an existing catalog gives the same bytes too.
  write_catalog(dir.file("a.h5"), c);
  EXPECT_TRUE(testutil::read_file(dir.file("a.h5")) == b);
}

TEST(Catalog, WrongSchemaRefused) {
  testutil::TempDir dir;
  const std::string path = dir.file("c.h5");
  write_catalog(path, sample_catalog(2));
  {
    hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, kAttrSchemaVersion), 0);
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(f, kAttrSchemaVersion, H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT);
    const int two = 2;
    H5Awrite(a, H5T_NATIVE_INT, &two);
    H5Aclose(a);
    H5Sclose(space);
    H5Fclose(f);
  }
  try {
    read_catalog(path);
    FAIL() << "version 2 accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("schema_version: expected 1, found 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_catalog(dir.file("missing.h5")), FormatError);
}

TEST(Catalog, WriterRefusesBadContentAndLeavesNothing) {
  testutil::TempDir dir;
  Catalog c = sample_catalog(2);
  c.events[1].type = 3;
  EXPECT_THROW(write_catalog(dir.file("bad.h5"), c), FormatError);
  c = sample_catalog(1);
  c.parameters.push_back({"detect", "threshold", "6", "1"});
  EXPECT_THROW(write_catalog(dir.file("bad.h5"), c), FormatError);
  EXPECT_THROW(write_catalog(dir.file("no/such/dir/c.h5"), sample_catalog(1)), FormatError);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.h5")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.h5.tmp")));
}

TEST(Catalog, SchemaDocumentListsEveryColumn) {
  const std::string doc = testutil::read_file(FORMATS_SCHEMA_MD);
  ASSERT_FALSE(doc.empty());
  EXPECT_NE(doc.find(std::string("`") + kCatalogSchemaName + "`"), std::string::npos);
  for (const auto& c : kCatalogColumns) {
    const std::string row = std::string("| `") + c.name + "` | " + dtype_name(c.type) + " | " + c.unit + " |";
    EXPECT_NE(doc.find(row), std::string::npos) << row;
  }
  for (const auto& a : kCatalogRootAttributes) EXPECT_NE(doc.find(std::string("`") + a.name + "`"), std::string::npos) << a.name;
}

TEST(Checksum, Sha256KnownVectorsAndSha256sum) {
  // FIPS 180-4 examples.
  EXPECT_EQ(quakes::sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(quakes::sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(quakes::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(quakes::sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  testutil::TempDir dir;
  std::string bytes;
  for (std::uint64_t i = 0; i < 3'000'000; ++i) bytes.push_back(static_cast<char>((i * 7919) % 251));  // > one 1 MiB block
  {
    std::ofstream out(dir.file("blob"), std::ios::binary);
    out << bytes;
  }
  std::int64_t n = 0;
  const std::string mine = quakes::sha256_file(dir.file("blob"), &n);
  EXPECT_EQ(n, 3'000'000);
  EXPECT_EQ(mine, quakes::sha256_hex(bytes));
  if (std::system("command -v sha256sum >/dev/null 2>&1") == 0) {
    const auto r = testutil::run("sha256sum " + dir.file("blob"), dir);
    EXPECT_EQ(r.out.substr(0, 64), mine);
  }
  EXPECT_THROW(quakes::sha256_file(dir.file("nope")), FormatError);
}
