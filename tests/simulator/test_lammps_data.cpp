// LAMMPS data files: a hand-made cgs file with known SI values, write/read round trips, a
// file read by LAMMPS itself, and every refused input; also what both writers refuse and
// parse_unit_system.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "simulator/start/start_file.h"
#include "tests/simulator/start_file_helpers.h"

namespace {

using namespace startfile_test;
using sim::UnitSystem;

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

// --- (4) refused inputs ------------------------------------------------------------------

TEST(StartFile, ParseUnitSystem) {
  EXPECT_EQ(sim::parse_unit_system("si", "--units"), UnitSystem::si);
  EXPECT_EQ(sim::parse_unit_system("cgs", "--units"), UnitSystem::cgs);
  expect_refusal<std::invalid_argument>([] { sim::parse_unit_system("metal", "--lammps-units"); },
                                        {"--lammps-units", "metal"}, "metal accepted");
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

class LammpsDataRefuses : public ::testing::TestWithParam<BadData> {};

TEST_P(LammpsDataRefuses, WithLineAndExpectation) {
  expect_refused("bad.data", k_good_data, GetParam(), [](auto& path) { sim::read_lammps_data(path, UnitSystem::si); });
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, LammpsDataRefuses,
    ::testing::Values(
        BadData{"missing_atoms_count", set_line(3, ""), {":9:", "N atoms", "expected"}},
        BadData{"missing_atom_types", set_line(4, ""), {":9:", "atom types"}},
        BadData{"missing_box", set_line(6, ""), {":9:", "ylo yhi"}},
        BadData{"unknown_header", set_line(2, "3 widgets"), {":2:", "3 widgets"}},
        BadData{"atoms_columns", set_line(12, "2 1 0.1 1000 0.2 0.2"), {":12:", "6 columns", "expected 7"}},
        BadData{"velocity_columns", set_line(16, "1 0 0 0"), {":16:", "4 columns", "expected 7"}},
        BadData{"fewer_atoms_than_header", set_line(3, "3 atoms"),
                {":14:", "2 lines", "expected 3", "header: 3 atoms"}},
        BadData{"more_atoms_than_header", set_line(3, "1 atoms"),
                {":12:", "more than 1 lines in Atoms", "expected a section keyword"}},
        BadData{"fewer_velocities", [](auto& l) { l.pop_back(); },
                {":16:", "Velocities section ends at end of file after 1 lines", "expected 2"}},
        BadData{"unknown_velocity_id", set_line(17, "5 0 0 0 0 0 0"),
                {":17:", "unknown atom id 5", "expected an id from the Atoms section"}},
        BadData{"duplicate_velocity_id", set_line(17, "1 0 0 0 0 0 0"),
                {":17:", "duplicate Velocities line for atom id 1", "first on line 16"}},
        BadData{"duplicate_id", set_line(12, "1 1 0.1 1000 0.2 0.2 0.2"),
                {":12:", "duplicate atom id 1", "first on line 11", "expected unique ids"}},
        BadData{"nan", set_line(12, "2 1 0.1 1000 nan 0.2 0.2"),
                {":12:", "non-finite value 'nan' for x", "expected a finite number"}},
        BadData{"inf", set_line(17, "2 0 -inf 0 0 0 0"), {":17:", "non-finite value '-inf' for vy"}},
        BadData{"overflow", set_line(11, "1 1 0.1 1e999 0.5 0.5 0.5"),
                {":11:", "'1e999' for density", "expected a finite real number"}},
        BadData{"garbage_number", set_line(11, "1 1 0.1 1000 0.5x 0.5 0.5"), {":11:", "'0.5x' for x"}},
        BadData{"style_hint", set_line(9, "Atoms # atomic"), {":9:", "'# atomic'", "expected '# sphere'"}},
        BadData{"tilted_box", set_line(8, "0.1 0 0 xy xz yz"), {":8:", "tilt factors", "triclinic"}},
        BadData{"point_particle", set_line(11, "1 1 0 1000 0.5 0.5 0.5"), {":11:", "point particle", "diameter > 0"}},
        BadData{"type_range", set_line(11, "1 2 0.1 1000 0.5 0.5 0.5"), {":11:", "atom type 2", "expected 1..1"}},
        BadData{"bonds_section", set_line(13, "Bonds"), {":13:", "'Bonds'", "expected Atoms, Velocities"}},
        // Found by fuzz/fuzz_lammps_data (fuzz/README.md): a count far beyond the file
        // reserved terabytes; image flags or a span past the range of doubles gave inf or NaN.
        BadData{"huge_atom_count", set_line(3, "1000000000000 atoms"),
                {":14:", "Atoms section has 2 lines", "expected 1000000000000"}},
        BadData{"unwrap_overflow", set_lines({{5, "-1e308 1e308 xlo xhi"}, {12, "2 1 0.1 1000 0.2 0.2 0.2 1 0 0"}}),
                {":12:", "image flag ix 1 unwraps the position past the range of doubles"}},
        BadData{"velocities_first",
                [](auto& l) {
                  std::vector<std::string> v(l.begin() + 13, l.end());
                  l.resize(8);
                  l.insert(l.end(), v.begin(), v.end());
                },
                {":9:", "Velocities section before the Atoms section"}}),
    bad_data_name);

// Found by fuzz/fuzz_lammps_data: values that are fine in cgs but not as SI doubles.
TEST(LammpsData, CgsValuesOutsideTheRangeOfDoublesInSiAreRefused) {
  TempDir dir;
  for (const auto& [atom, what] : std::vector<std::pair<std::string, std::string>>{
           {"1 1 0.1 1e306 0.5 0.5 0.5", "density 1e306"}, {"1 1 1e-323 1000 0.5 0.5 0.5", "diameter 1e-323"}}) {
    const std::string path = dir.file("cgs.data");
    write_text(path, "t\n\n1 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n" + atom + "\n");
    EXPECT_NO_THROW(sim::read_lammps_data(path, UnitSystem::si));
    expect_refusal<std::runtime_error>([&] { sim::read_lammps_data(path, UnitSystem::cgs); },
                                       {":11:", what, "leave the range of doubles in SI units"},
                                       atom + " accepted in cgs");
  }
}

TEST(LammpsData, UnreadableFileRefused) {
  const std::string path = "/nonexistent-dir/none.data";
  expect_refusal<std::runtime_error>([&] { sim::read_lammps_data(path, UnitSystem::si); },
                                     {path, "cannot open"}, "");
  EXPECT_THROW(sim::read_extxyz(path), std::runtime_error);
}

}  // namespace
