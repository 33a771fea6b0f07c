// Start-file readers and writers: hand-made LAMMPS and extxyz files with known SI values,
// write/read round trips, files read by LAMMPS itself and by ASE, and every refused input.
#include "simulator/start/start_file.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using sim::StartConfig;
using sim::UnitSystem;
using ::testing::HasSubstr;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "test_start_file_XXXXXX").string();
    if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
    m_path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  std::string file(const std::string& name) const { return (m_path / name).string(); }
  const fs::path& path() const { return m_path; }

 private:
  fs::path m_path;
};

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Bit equality: distinguishes -0 from 0 and would catch a last-bit difference that == hides
// nowhere else.
bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b,
                      const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_bits(a[i], b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
  }
}

void expect_identical(const StartConfig& a, const StartConfig& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  expect_same_bits(a.diameter, b.diameter, "diameter");
  expect_same_bits(a.density, b.density, "density");
  expect_same_bits(a.position, b.position, "position");
  expect_same_bits(a.velocity, b.velocity, "velocity");
  expect_same_bits(a.omega, b.omega, "omega");
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(same_bits(a.lo[k], b.lo[k])) << "lo[" << k << "]";
    EXPECT_TRUE(same_bits(a.hi[k], b.hi[k])) << "hi[" << k << "]";
  }
}

// A packing with values that have no short decimal form, out-of-order ids, negative zero and
// a box that does not start at the origin: what a round trip must survive.
StartConfig awkward_config(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  StartConfig c;
  c.lo[0] = -0.0123456789012345;
  c.lo[1] = 0.1 / 3.0;
  c.lo[2] = -0.005;
  c.hi[0] = 0.12 + 1.0 / 7.0;
  c.hi[1] = 0.08 + 0.1 / 3.0;
  c.hi[2] = 0.13312;
  for (std::size_t i = 0; i < n; ++i) {
    c.id.push_back(static_cast<std::int64_t>((i * 7919) % n + 1));
    c.type.push_back(static_cast<std::int32_t>(1 + i % 4));
    c.diameter.push_back(0.01 * (0.9 + 0.2 * u(rng)));
    c.density.push_back(1e-3 / (std::numbers::pi / 6.0 * std::pow(c.diameter.back(), 3)));
    for (int k = 0; k < 3; ++k) {
      c.position.push_back(c.lo[k] + (c.hi[k] - c.lo[k]) * u(rng));
      c.velocity.push_back(1e-3 * (u(rng) - 0.5));
      c.omega.push_back(0.3 * (u(rng) - 0.5));
    }
  }
  c.velocity[1] = -0.0;
  c.omega[2] = 1e-300;
  return c;
}

// --- (1) a hand-written LAMMPS cgs file --------------------------------------------------

// Every number in the file is a short binary fraction, so it is exact as a double and so is
// the unwrapping x + ix (xhi - xlo). The reader then converts with one correctly rounded
// operation (x / 100, rho * 1000), which yields the double nearest the exact SI value: the
// same double the SI literal below denotes. Hence EXPECT_EQ (bitwise for these values).
TEST(LammpsData, ReadsCgsFileWithImageFlagsOutOfOrderIdsAndVelocities) {
  TempDir dir;
  const std::string path = dir.file("cgs.data");
  write_text(path, R"(LAMMPS data file written by hand, cgs units

3 atoms   # count
2 atom types
0 4 xlo xhi
-2 2 ylo yhi
-1 9 zlo zhi
0 0 0 xy xz yz

Masses

1 1.0
2 2.0

Atoms # sphere

3 2 1.5 2.5 0.5 0.25 1.0 1 0 0
1 1 1.0 2.0 3.5 -1.5 2.0 0 -1 0   # trailing comment
2 1 0.75 1.25 1.0 1.0 4.0 -2 0 0

Velocities

2 0.5 -0.25 0 1.5 0 -2
3 0 0 0.125 0 0 0
1 1 2 3 4 5 6
)");
  const StartConfig c = sim::read_lammps_data(path, UnitSystem::cgs);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.id, (std::vector<std::int64_t>{3, 1, 2}));  // file order kept
  EXPECT_EQ(c.type, (std::vector<std::int32_t>{2, 1, 1}));
  EXPECT_EQ(c.diameter, (std::vector<double>{0.015, 0.01, 0.0075}));
  EXPECT_EQ(c.density, (std::vector<double>{2500.0, 2000.0, 1250.0}));
  // id 3: x 0.5 + 1*4 cm; id 1: y -1.5 - 1*4 cm; id 2: x 1.0 - 2*4 cm.
  EXPECT_EQ(c.position,
            (std::vector<double>{0.045, 0.0025, 0.01, 0.035, -0.055, 0.02, -0.07, 0.01, 0.04}));
  // Velocities are mapped by id, not by line order.
  EXPECT_EQ(c.velocity,
            (std::vector<double>{0.0, 0.0, 0.00125, 0.01, 0.02, 0.03, 0.005, -0.0025, 0.0}));
  // Angular velocity is rad/s in both unit systems: unchanged.
  EXPECT_EQ(c.omega, (std::vector<double>{0, 0, 0, 4, 5, 6, 1.5, 0, -2}));
  EXPECT_EQ(c.lo[0], 0.0);
  EXPECT_EQ(c.lo[1], -0.02);
  EXPECT_EQ(c.lo[2], -0.01);
  EXPECT_EQ(c.hi[0], 0.04);
  EXPECT_EQ(c.hi[1], 0.02);
  EXPECT_EQ(c.hi[2], 0.09);
}

TEST(LammpsData, MissingVelocitiesGiveZero) {
  TempDir dir;
  const std::string path = dir.file("novel.data");
  write_text(path, "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                   "Atoms\n\n7 1 0.01 2500 0.5 0.5 0.5\n");
  const StartConfig c = sim::read_lammps_data(path, UnitSystem::si);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.id[0], 7);
  EXPECT_EQ(c.velocity, std::vector<double>(3, 0.0));
  EXPECT_EQ(c.omega, std::vector<double>(3, 0.0));
}

// --- (2) round trips ---------------------------------------------------------------------

TEST(LammpsData, SiRoundTripIsBitExact) {
  TempDir dir;
  const StartConfig c = awkward_config(50, 1);
  sim::write_lammps_data(dir.file("rt.data"), c, UnitSystem::si, "round trip");
  expect_identical(c, sim::read_lammps_data(dir.file("rt.data"), UnitSystem::si));
}

// cgs costs one rounding each way (x * 100 on write, / 100 on read): at most an ulp or so.
TEST(LammpsData, CgsRoundTripWithinRounding) {
  TempDir dir;
  const StartConfig c = awkward_config(20, 2);
  sim::write_lammps_data(dir.file("rt.data"), c, UnitSystem::cgs, "round trip cgs");
  const StartConfig r = sim::read_lammps_data(dir.file("rt.data"), UnitSystem::cgs);
  ASSERT_EQ(r.size(), c.size());
  auto near = [](const std::vector<double>& a, const std::vector<double>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_LE(std::abs(a[i] - b[i]), 4.5e-16 * std::abs(a[i])) << what << "[" << i << "]";
    }
  };
  near(c.diameter, r.diameter, "diameter");
  near(c.density, r.density, "density");
  near(c.position, r.position, "position");
  near(c.velocity, r.velocity, "velocity");
  expect_same_bits(c.omega, r.omega, "omega");
}

TEST(Extxyz, RoundTripIsBitExact) {
  TempDir dir;
  const StartConfig c = awkward_config(50, 3);
  sim::write_extxyz(dir.file("rt.xyz"), c, "a \"quoted\" comment \\ with backslash");
  expect_identical(c, sim::read_extxyz(dir.file("rt.xyz")));
}

TEST(StartFile, WritersRefuseInconsistentConfigs) {
  TempDir dir;
  StartConfig c = awkward_config(3, 4);
  c.density[1] = 0.0;
  EXPECT_THROW(sim::write_lammps_data(dir.file("x.data"), c, UnitSystem::si, "t"),
               std::invalid_argument);
  c = awkward_config(3, 4);
  c.position.pop_back();
  EXPECT_THROW(sim::write_extxyz(dir.file("x.xyz"), c, "t"), std::invalid_argument);
  c = awkward_config(3, 4);
  c.id[1] = c.id[0];
  EXPECT_THROW(sim::write_lammps_data(dir.file("x.data"), c, UnitSystem::si, "t"),
               std::invalid_argument);
}

// --- (3) LAMMPS reads our file -----------------------------------------------------------

// The Debian package installs `lmp`; other builds call it lmp_serial or lmp_mpi.
std::string find_lammps() {
  for (const char* name : {"lmp", "lmp_serial", "lmp_mpi"}) {
    const std::string cmd = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return name;
  }
  return {};
}

TEST(LammpsData, LammpsReadDataAcceptsOurFile) {
  const std::string lmp = find_lammps();
  if (lmp.empty()) GTEST_SKIP() << "no LAMMPS binary (lmp, lmp_serial, lmp_mpi) on PATH";
  TempDir dir;
  StartConfig c = awkward_config(40, 5);
  // Keep z inside the box (z is not periodic there) but push some x, y outside so that LAMMPS
  // has to wrap them.
  for (std::size_t i = 0; i < c.size(); i += 5) c.position[3 * i] += (c.hi[0] - c.lo[0]);
  for (std::size_t i = 2; i < c.size(); i += 7) c.position[3 * i + 1] -= (c.hi[1] - c.lo[1]);
  sim::write_lammps_data(dir.file("ours.data"), c, UnitSystem::si, "for LAMMPS");
  write_text(dir.file("in.check"), "units si\natom_style sphere\nboundary p p f\n"
                                   "read_data ours.data\nwrite_data out.data\n");
  const std::string cmd = "cd '" + dir.path().string() + "' && " + lmp +
                          " -in in.check -log none -screen none > lmp.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir.file("lmp.txt"));
  const StartConfig r = sim::read_lammps_data(dir.file("out.data"), UnitSystem::si);
  ASSERT_EQ(r.size(), c.size());
  std::map<std::int64_t, std::size_t> at;
  for (std::size_t i = 0; i < r.size(); ++i) at[r.id[i]] = i;
  auto rel = [](double a, double b, double scale) { return std::abs(a - b) / scale; };
  const double tol = 1e-15;
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(rel(c.lo[k], r.lo[k], c.hi[k] - c.lo[k]), tol);
    EXPECT_LE(rel(c.hi[k], r.hi[k], c.hi[k] - c.lo[k]), tol);
  }
  for (std::size_t i = 0; i < c.size(); ++i) {
    ASSERT_EQ(at.count(c.id[i]), 1u) << "id " << c.id[i];
    const std::size_t j = at[c.id[i]];
    EXPECT_EQ(r.type[j], c.type[i]);
    // LAMMPS stores radius and mass, and writes diameter and density back from them.
    EXPECT_LE(rel(r.diameter[j], c.diameter[i], c.diameter[i]), tol) << "id " << c.id[i];
    EXPECT_LE(rel(r.density[j], c.density[i], c.density[i]), tol) << "id " << c.density[i];
    for (int k = 0; k < 3; ++k) {
      // LAMMPS wraps into the box and keeps image flags; compare modulo the box, relative to it.
      const double span = c.hi[k] - c.lo[k];
      double d = r.position[3 * j + k] - c.position[3 * i + k];
      d -= span * std::round(d / span);
      EXPECT_LE(std::abs(d) / span, tol) << "id " << c.id[i] << " axis " << k;
      EXPECT_LE(rel(r.velocity[3 * j + k], c.velocity[3 * i + k],
                    std::max(std::abs(c.velocity[3 * i + k]), 1e-300)), tol);
      EXPECT_LE(rel(r.omega[3 * j + k], c.omega[3 * i + k],
                    std::max(std::abs(c.omega[3 * i + k]), 1e-300)), tol);
    }
  }
}

// --- (4) extxyz: other spellings and ASE -------------------------------------------------

TEST(Extxyz, ReadsOvitoStyleCgsFileWithNamedSpeciesAndMass) {
  TempDir dir;
  const std::string path = dir.file("ovito.xyz");
  write_text(path,
             "3\n"
             "Lattice=\"4 0 0 0 2 0 0 0 8\" Origin=\"-2 0 -1\" units=cgs pbc=\"T T F\" "
             "properties=species:S:1:pos:R:3:diameter:R:1:mass:R:1:Color:R:3:fixed:L:1\n"
             "Big 0.5 0.25 1 1.5 2 1 0 0 F\n"
             "Small 1 1 1 0.5 1 0 1 0 T\n"
             "Big 0 0 0 1.5 2 0 0 1 F\n"
             "\n");
  const StartConfig c = sim::read_extxyz(path);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.id, (std::vector<std::int64_t>{1, 2, 3}));
  EXPECT_EQ(c.type, (std::vector<std::int32_t>{1, 2, 1}));  // first appearance
  EXPECT_EQ(c.diameter, (std::vector<double>{0.015, 0.005, 0.015}));
  EXPECT_EQ(c.position, (std::vector<double>{0.005, 0.0025, 0.01, 0.01, 0.01, 0.01, 0, 0, 0}));
  EXPECT_EQ(c.lo[0], -0.02);
  EXPECT_EQ(c.hi[0], 0.02);
  EXPECT_EQ(c.hi[1], 0.02);
  EXPECT_EQ(c.lo[2], -0.01);
  EXPECT_EQ(c.hi[2], 0.07);
  // mass 2 g in a 1.5 cm sphere: 2e-3 kg / (pi/6 (0.015 m)^3).
  EXPECT_DOUBLE_EQ(c.density[0], 2e-3 / (std::numbers::pi / 6.0 * 0.015 * 0.015 * 0.015));
  EXPECT_EQ(c.velocity, std::vector<double>(9, 0.0));
}

TEST(Extxyz, TypeColumnsAndNumericSpecies) {
  TempDir dir;
  write_text(dir.file("a.xyz"), "2\nLattice=\"1 0 0 0 1 0 0 0 1\" "
                                "Properties=id:I:1:type:I:1:pos:R:3:radius:R:1:density:R:1\n"
                                "10 4 0 0 0 0.1 2500\n11 2 0.5 0.5 0.5 0.1 2500\n");
  StartConfig c = sim::read_extxyz(dir.file("a.xyz"));
  EXPECT_EQ(c.id, (std::vector<std::int64_t>{10, 11}));
  EXPECT_EQ(c.type, (std::vector<std::int32_t>{4, 2}));
  EXPECT_EQ(c.diameter, (std::vector<double>{0.2, 0.2}));
  // OVITO writes unnamed types as numbers in a string column: kept as numbers.
  write_text(dir.file("b.xyz"), "2\nLattice=\"1 0 0 0 1 0 0 0 1\" "
                                "Properties=species:S:1:pos:R:3:radius:R:1\n"
                                "3 0 0 0 0.1\n1 0.5 0.5 0.5 0.1\n");
  c = sim::read_extxyz(dir.file("b.xyz"));
  EXPECT_EQ(c.type, (std::vector<std::int32_t>{3, 1}));
  EXPECT_EQ(c.density, (std::vector<double>{0.0, 0.0}));  // unknown: neither density nor mass
}

bool python_has_ase() {
  return std::system("/usr/bin/python3 -c 'import ase' > /dev/null 2>&1") == 0;
}

TEST(Extxyz, AseReadsOurFile) {
  if (!python_has_ase()) {
    GTEST_SKIP() << "/usr/bin/python3 has no ase module (Debian package python3-ase)";
  }
  TempDir dir;
  const StartConfig c = awkward_config(30, 6);
  sim::write_extxyz(dir.file("ours.xyz"), c, "for ASE");
  // repr() prints the shortest decimal that parses back to the same double.
  write_text(dir.file("read.py"),
             "import sys, ase.io\n"
             "a = ase.io.read(sys.argv[1], format='extxyz')\n"
             "print(len(a))\n"
             "for p, z in zip(a.get_positions(), a.get_atomic_numbers()):\n"
             "    print(int(z), repr(float(p[0])), repr(float(p[1])), repr(float(p[2])))\n"
             "print(' '.join(repr(float(x)) for x in a.cell.lengths()))\n"
             "print(' '.join(repr(float(r)) for r in a.arrays['radius']))\n");
  const std::string cmd = "cd '" + dir.path().string() +
                          "' && /usr/bin/python3 read.py ours.xyz > ase.txt 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << read_text(dir.file("ase.txt"));
  std::istringstream in(read_text(dir.file("ase.txt")));
  std::size_t n = 0;
  in >> n;
  ASSERT_EQ(n, c.size()) << in.str();
  for (std::size_t i = 0; i < n; ++i) {
    int z = 0;
    std::string x[3];
    in >> z >> x[0] >> x[1] >> x[2];
    EXPECT_EQ(z, c.type[i]) << "ASE's atomic number is our type";
    for (int k = 0; k < 3; ++k) {
      EXPECT_TRUE(same_bits(std::strtod(x[k].c_str(), nullptr), c.position[3 * i + k]))
          << "atom " << i << " axis " << k << ": " << x[k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    std::string len;
    in >> len;
    EXPECT_NEAR(std::strtod(len.c_str(), nullptr), c.hi[k] - c.lo[k], 1e-17);
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::string r;
    in >> r;
    EXPECT_TRUE(same_bits(std::strtod(r.c_str(), nullptr), c.diameter[i] / 2.0)) << r;
  }
}

// --- (5) refused inputs ------------------------------------------------------------------

TEST(StartFile, ParseUnitSystem) {
  EXPECT_EQ(sim::parse_unit_system("si", "--units"), UnitSystem::si);
  EXPECT_EQ(sim::parse_unit_system("cgs", "--units"), UnitSystem::cgs);
  try {
    sim::parse_unit_system("metal", "--lammps-units");
    FAIL() << "metal accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("--lammps-units"));
    EXPECT_THAT(e.what(), HasSubstr("metal"));
  }
}

// Line numbers below are 1-based, as in the messages.
const std::vector<std::string> k_good_data = {
    "title",                           // 1
    "",                                // 2
    "2 atoms",                         // 3
    "1 atom types",                    // 4
    "0 1 xlo xhi",                     // 5
    "0 1 ylo yhi",                     // 6
    "0 1 zlo zhi",                     // 7
    "",                                // 8
    "Atoms # sphere",                  // 9
    "",                                // 10
    "1 1 0.1 1000 0.5 0.5 0.5",        // 11
    "2 1 0.1 1000 0.2 0.2 0.2 0 0 0",  // 12
    "",                                // 13
    "Velocities",                      // 14
    "",                                // 15
    "1 0 0 0 0 0 0",                   // 16
    "2 0 0 0 0 0 0",                   // 17
};

struct BadData {
  const char* name;
  std::function<void(std::vector<std::string>&)> edit;
  std::vector<std::string> expected;  // substrings of the message
};

class LammpsDataRefuses : public ::testing::TestWithParam<BadData> {};

TEST_P(LammpsDataRefuses, WithLineAndExpectation) {
  TempDir dir;
  const std::string path = dir.file("bad.data");
  std::vector<std::string> lines = k_good_data;
  GetParam().edit(lines);
  write_text(path, join(lines));
  try {
    sim::read_lammps_data(path, UnitSystem::si);
    FAIL() << "accepted:\n" << join(lines);
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    for (const auto& s : GetParam().expected) EXPECT_THAT(e.what(), HasSubstr(s));
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, LammpsDataRefuses,
    ::testing::Values(
        BadData{"missing_atoms_count", [](auto& l) { l[2] = ""; }, {":9:", "N atoms", "expected"}},
        BadData{"missing_atom_types", [](auto& l) { l[3] = ""; }, {":9:", "atom types"}},
        BadData{"missing_box", [](auto& l) { l[5] = ""; }, {":9:", "ylo yhi"}},
        BadData{"unknown_header", [](auto& l) { l[1] = "3 widgets"; }, {":2:", "3 widgets"}},
        BadData{"atoms_columns", [](auto& l) { l[11] = "2 1 0.1 1000 0.2 0.2"; },
                {":12:", "6 columns", "expected 7"}},
        BadData{"velocity_columns", [](auto& l) { l[15] = "1 0 0 0"; },
                {":16:", "4 columns", "expected 7"}},
        BadData{"fewer_atoms_than_header", [](auto& l) { l[2] = "3 atoms"; },
                {":14:", "2 lines", "expected 3", "header: 3 atoms"}},
        BadData{"more_atoms_than_header", [](auto& l) { l[2] = "1 atoms"; },
                {":12:", "more than 1 lines in Atoms", "expected a section keyword"}},
        BadData{"fewer_velocities", [](auto& l) { l.pop_back(); },
                {":16:", "Velocities section ends at end of file after 1 lines", "expected 2"}},
        BadData{"unknown_velocity_id", [](auto& l) { l[16] = "5 0 0 0 0 0 0"; },
                {":17:", "unknown atom id 5", "expected an id from the Atoms section"}},
        BadData{"duplicate_velocity_id", [](auto& l) { l[16] = "1 0 0 0 0 0 0"; },
                {":17:", "duplicate Velocities line for atom id 1", "first on line 16"}},
        BadData{"duplicate_id", [](auto& l) { l[11] = "1 1 0.1 1000 0.2 0.2 0.2"; },
                {":12:", "duplicate atom id 1", "first on line 11", "expected unique ids"}},
        BadData{"nan", [](auto& l) { l[11] = "2 1 0.1 1000 nan 0.2 0.2"; },
                {":12:", "non-finite value 'nan' for x", "expected a finite number"}},
        BadData{"inf", [](auto& l) { l[16] = "2 0 -inf 0 0 0 0"; },
                {":17:", "non-finite value '-inf' for vy"}},
        BadData{"overflow", [](auto& l) { l[10] = "1 1 0.1 1e999 0.5 0.5 0.5"; },
                {":11:", "'1e999' for density", "expected a finite real number"}},
        BadData{"garbage_number", [](auto& l) { l[10] = "1 1 0.1 1000 0.5x 0.5 0.5"; },
                {":11:", "'0.5x' for x"}},
        BadData{"style_hint", [](auto& l) { l[8] = "Atoms # atomic"; },
                {":9:", "'# atomic'", "expected '# sphere'"}},
        BadData{"tilted_box", [](auto& l) { l[7] = "0.1 0 0 xy xz yz"; },
                {":8:", "tilt factors", "triclinic"}},
        BadData{"point_particle", [](auto& l) { l[10] = "1 1 0 1000 0.5 0.5 0.5"; },
                {":11:", "point particle", "diameter > 0"}},
        BadData{"type_range", [](auto& l) { l[10] = "1 2 0.1 1000 0.5 0.5 0.5"; },
                {":11:", "atom type 2", "expected 1..1"}},
        BadData{"bonds_section", [](auto& l) { l[12] = "Bonds"; },
                {":13:", "'Bonds'", "expected Atoms, Velocities"}},
        // Found by fuzz/fuzz_lammps_data (fuzz/README.md): a count far beyond the file
        // reserved terabytes; image flags or a span past the range of doubles gave inf or NaN.
        BadData{"huge_atom_count", [](auto& l) { l[2] = "1000000000000 atoms"; },
                {":14:", "Atoms section has 2 lines", "expected 1000000000000"}},
        BadData{"unwrap_overflow",
                [](auto& l) {
                  l[4] = "-1e308 1e308 xlo xhi";
                  l[11] = "2 1 0.1 1000 0.2 0.2 0.2 1 0 0";
                },
                {":12:", "image flag ix 1 unwraps the position past the range of doubles"}},
        BadData{"velocities_first",
                [](auto& l) {
                  std::vector<std::string> v(l.begin() + 13, l.end());
                  l.resize(8);
                  l.insert(l.end(), v.begin(), v.end());
                },
                {":9:", "Velocities section before the Atoms section"}}),
    [](const ::testing::TestParamInfo<BadData>& info) { return std::string(info.param.name); });

// Found by fuzz/fuzz_lammps_data: values that are fine in cgs but not as SI doubles.
TEST(LammpsData, CgsValuesOutsideTheRangeOfDoublesInSiAreRefused) {
  TempDir dir;
  for (const auto& [atom, what] : std::vector<std::pair<std::string, std::string>>{
           {"1 1 0.1 1e306 0.5 0.5 0.5", "density 1e306"}, {"1 1 1e-323 1000 0.5 0.5 0.5", "diameter 1e-323"}}) {
    const std::string path = dir.file("cgs.data");
    write_text(path, "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n" + atom + "\n");
    EXPECT_NO_THROW(sim::read_lammps_data(path, UnitSystem::si));
    try {
      sim::read_lammps_data(path, UnitSystem::cgs);
      FAIL() << atom << " accepted in cgs";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(":11:"));
      EXPECT_THAT(e.what(), HasSubstr(what));
      EXPECT_THAT(e.what(), HasSubstr("leave the range of doubles in SI units"));
    }
  }
}

TEST(LammpsData, UnreadableFileRefused) {
  const std::string path = "/nonexistent-dir/none.data";
  try {
    sim::read_lammps_data(path, UnitSystem::si);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("cannot open"));
  }
  EXPECT_THROW(sim::read_extxyz(path), std::runtime_error);
}

const std::vector<std::string> k_good_xyz = {
    "2",                                                                             // 1
    "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1",       // 2
    "A 0 0 0 0.1",                                                                   // 3
    "B 0.5 0.5 0.5 0.1",                                                             // 4
};

class ExtxyzRefuses : public ::testing::TestWithParam<BadData> {};

TEST_P(ExtxyzRefuses, WithLineAndExpectation) {
  TempDir dir;
  const std::string path = dir.file("bad.xyz");
  std::vector<std::string> lines = k_good_xyz;
  GetParam().edit(lines);
  write_text(path, join(lines));
  try {
    sim::read_extxyz(path);
    FAIL() << "accepted:\n" << join(lines);
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    for (const auto& s : GetParam().expected) EXPECT_THAT(e.what(), HasSubstr(s));
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, ExtxyzRefuses,
    ::testing::Values(
        BadData{"count", [](auto& l) { l[0] = "two"; }, {":1:", "expected the atom count"}},
        BadData{"no_lattice", [](auto& l) { l[1] = "Properties=species:S:1:pos:R:3:radius:R:1"; },
                {":2:", "Lattice"}},
        BadData{"tilted", [](auto& l) { l[1].replace(11, 1, "0.5"); },
                {":2:", "not orthorhombic"}},
        BadData{"no_radius", [](auto& l) { l[1] = "Lattice=\"1 0 0 0 1 0 0 0 1\""; },
                {":2:", "radius:R:1"}},
        BadData{"bad_units", [](auto& l) { l[1] += " units=metal"; },
                {":2:", "'metal'", "expected 'si' or 'cgs'"}},
        BadData{"unclosed_quote", [](auto& l) { l[1] += " comment=\"abc"; },
                {":2:", "never closes"}},
        BadData{"columns", [](auto& l) { l[3] = "B 0.5 0.5 0.1"; },
                {":4:", "4 columns", "expected 5"}},
        BadData{"too_few_lines", [](auto& l) { l[0] = "3"; },
                {":5:", "after 2 atom lines", "expected 3"}},
        BadData{"too_many_lines", [](auto& l) { l[0] = "1"; },
                {":4:", "more lines than the 1 atoms", "expected end of file"}},
        BadData{"nan", [](auto& l) { l[2] = "A 0 nan 0 0.1"; }, {":3:", "non-finite", "pos"}},
        BadData{"zero_radius", [](auto& l) { l[2] = "A 0 0 0 0"; }, {":3:", "radius 0"}},
        BadData{"species_not_in_table", [](auto& l) { l[1] += " species_types=\"A:1\""; },
                {":4:", "'B'", "species_types"}},
        // Found by fuzz/fuzz_extxyz (fuzz/README.md): values whose SI form is not finite, and
        // column widths whose sum wrapped around.
        BadData{"far_origin", [](auto& l) { l[1] += " Origin=\"1e20 0 0\""; },
                {":2:", "Lattice edge 1 1", "expected finite bounds with lo < hi"}},
        BadData{"huge_radius", [](auto& l) { l[2] = "A 0 0 0 1e308"; },
                {":3:", "radius 1e+308 leaves the range of doubles"}},
        BadData{"mass_of_a_vanishing_sphere",
                [](auto& l) {
                  l[1] = "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1:mass:R:1";
                  l[2] = "A 0 0 0 1e-200 1";
                  l[3] = "B 0.5 0.5 0.5 0.1 1";
                },
                {":3:", "mass 1 gives the density inf", "expected a finite density > 0"}},
        BadData{"column_widths_wrap",
                [](auto& l) {
                  l[1] = "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=a:R:9223372036854775807:"
                         "b:R:9223372036854775807:species:S:1:pos:R:3:radius:R:1";
                },
                {":2:", "more than 1000000 columns"}},
        BadData{"wrong_pos_width",
                [](auto& l) { l[1] = "Lattice=\"1 0 0 0 1 0 0 0 1\" "
                                     "Properties=species:S:1:pos:R:2:radius:R:1"; },
                {":2:", "pos:R:2", "expected pos:R:3"}}),
    [](const ::testing::TestParamInfo<BadData>& info) { return std::string(info.param.name); });

}  // namespace
