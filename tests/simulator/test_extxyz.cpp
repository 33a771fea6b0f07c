// Extended XYZ files: the round trip, other spellings (OVITO, type columns, numeric species),
// a file read by ASE, and every refused input.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "simulator/start/start_file.h"
#include "tests/simulator/start_file_helpers.h"

namespace {

using namespace startfile_test;

// --- (1) round trip -----------------------------------------------------------------------

TEST(Extxyz, RoundTripIsBitExact) {
  TempDir dir;
  const StartConfig c = awkward_config(50, 3);
  sim::write_extxyz(dir.file("rt.xyz"), c, "a \"quoted\" comment \\ with backslash");
  expect_identical(c, sim::read_extxyz(dir.file("rt.xyz")));
}

// --- (2) other spellings and ASE ---------------------------------------------------------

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

// --- (3) refused inputs ------------------------------------------------------------------

const std::vector<std::string> k_good_xyz = {
    "2",                                                                             // 1
    "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1",       // 2
    "A 0 0 0 0.1",                                                                   // 3
    "B 0.5 0.5 0.5 0.1",                                                             // 4
};

class ExtxyzRefuses : public ::testing::TestWithParam<BadData> {};

TEST_P(ExtxyzRefuses, WithLineAndExpectation) {
  expect_refused("bad.xyz", k_good_xyz, GetParam(), [](auto& path) { sim::read_extxyz(path); });
}

INSTANTIATE_TEST_SUITE_P(
    BadInputs, ExtxyzRefuses,
    ::testing::Values(
        BadData{"count", set_line(1, "two"), {":1:", "expected the atom count"}},
        BadData{"no_lattice", set_line(2, "Properties=species:S:1:pos:R:3:radius:R:1"), {":2:", "Lattice"}},
        BadData{"tilted", [](auto& l) { l[1].replace(11, 1, "0.5"); }, {":2:", "not orthorhombic"}},
        BadData{"no_radius", set_line(2, "Lattice=\"1 0 0 0 1 0 0 0 1\""), {":2:", "radius:R:1"}},
        BadData{"bad_units", append_to_line(2, " units=metal"), {":2:", "'metal'", "expected 'si' or 'cgs'"}},
        BadData{"unclosed_quote", append_to_line(2, " comment=\"abc"), {":2:", "never closes"}},
        BadData{"columns", set_line(4, "B 0.5 0.5 0.1"), {":4:", "4 columns", "expected 5"}},
        BadData{"too_few_lines", set_line(1, "3"), {":5:", "after 2 atom lines", "expected 3"}},
        BadData{"too_many_lines", set_line(1, "1"), {":4:", "more lines than the 1 atoms", "expected end of file"}},
        BadData{"nan", set_line(3, "A 0 nan 0 0.1"), {":3:", "non-finite", "pos"}},
        BadData{"zero_radius", set_line(3, "A 0 0 0 0"), {":3:", "radius 0"}},
        BadData{"species_not_in_table", append_to_line(2, " species_types=\"A:1\""), {":4:", "'B'", "species_types"}},
        // Found by fuzz/fuzz_extxyz (fuzz/README.md): values whose SI form is not finite, and
        // column widths whose sum wrapped around.
        BadData{"far_origin", append_to_line(2, " Origin=\"1e20 0 0\""),
                {":2:", "Lattice edge 1 1", "expected finite bounds with lo < hi"}},
        BadData{"huge_radius", set_line(3, "A 0 0 0 1e308"), {":3:", "radius 1e+308 leaves the range of doubles"}},
        BadData{"mass_of_a_vanishing_sphere",
                set_lines({{2, "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:3:radius:R:1:mass:R:1"},
                           {3, "A 0 0 0 1e-200 1"},
                           {4, "B 0.5 0.5 0.5 0.1 1"}}),
                {":3:", "mass 1 gives the density inf", "expected a finite density > 0"}},
        BadData{"column_widths_wrap",
                set_line(2, "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=a:R:9223372036854775807:"
                            "b:R:9223372036854775807:species:S:1:pos:R:3:radius:R:1"),
                {":2:", "more than 1000000 columns"}},
        BadData{"wrong_pos_width",
                set_line(2, "Lattice=\"1 0 0 0 1 0 0 0 1\" Properties=species:S:1:pos:R:2:radius:R:1"),
                {":2:", "pos:R:2", "expected pos:R:3"}}),
    bad_data_name);

}  // namespace
