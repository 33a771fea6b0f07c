// Start configurations exchanged with other codes: packings made elsewhere can seed the
// simulator, and our packings can be handed to LAMMPS (or OVITO / ASE) for comparison.
//
// Two formats:
//  - LAMMPS data file, atom_style sphere (https://docs.lammps.org/read_data.html,
//    https://docs.lammps.org/atom_style.html). Atoms lines are
//    "id type diameter density x y z [ix iy iz]"; per atom_style sphere the mass is
//    density * pi/6 * diameter^3, and diameter 0 would mean a point particle whose "density"
//    is its mass: refused here, every particle must be a sphere. Velocities lines are
//    "id vx vy vz wx wy wz" (sphere style carries the angular velocity there). Image flags,
//    when present, are applied so that positions come back unwrapped:
//    x += ix (xhi - xlo), likewise y, z. Orthogonal boxes only.
//  - Extended XYZ (https://github.com/libAtoms/extxyz, as ASE and OVITO read and write it):
//    line 1 the atom count, line 2 key=value pairs with Lattice="ax ay az bx by bz cx cy cz"
//    (orthorhombic only) and Properties=name:type:ncols:..., then one line per atom. Read
//    columns: pos:R:3 (required), radius:R:1 or diameter:R:1 (required), species:S:1 or
//    type:I:1 (required, see the species mapping at read_extxyz), and optionally id:I:1,
//    velo:R:3, omega:R:3, density:R:1 (or mass:R:1, converted to a density); others are
//    skipped. Lengths are metres unless the comment line says units="cgs" (cm, g/cm^3,
//    cm/s, g). The box origin is 0 unless an Origin="x y z" key is present (OVITO writes it).
//
// Everything in StartConfig is SI (m, kg/m^3, m/s, rad/s), whatever the file used. Every
// malformed input is refused with std::runtime_error naming the file, the line, what was
// found and what was expected.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <stdexcept>
#include <vector>

namespace sim {

// A start file that cannot be read, or whose content is not a usable packing (its message names
// the file, and the line where there is one). shearsim reports it as a file error (exit code 3).
struct StartFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Unit systems of LAMMPS's `units` command that make sense for granular runs.
// si: m, kg/m^3, m/s, rad/s. cgs: cm, g/cm^3, cm/s, rad/s.
enum class UnitSystem { si, cgs };

// "si" -> si, "cgs" -> cgs; anything else throws std::invalid_argument naming option_name.
UnitSystem parse_unit_system(const std::string& s, const std::string& option_name);

// One packing, as plain arrays in file order. position, velocity and omega are 3N, x y z per
// particle; the others N.
struct StartConfig {
  std::vector<std::int64_t> id;    // as in the file (1..N when the file has none)
  std::vector<std::int32_t> type;  // LAMMPS atom type (>= 1), or the extxyz species mapping
  std::vector<double> diameter;    // m
  std::vector<double> density;     // kg/m^3 (0 = unknown: extxyz without density or mass)
  std::vector<double> position;    // 3N, m, unwrapped
  std::vector<double> velocity;    // 3N, m/s (zero if the file has none)
  std::vector<double> omega;       // 3N, rad/s (zero if the file has none)
  double lo[3] = {0.0, 0.0, 0.0};  // box bounds, m
  double hi[3] = {0.0, 0.0, 0.0};
  std::size_t size() const { return id.size(); }
};

// Reads a LAMMPS data file written for atom_style sphere in the given LAMMPS unit system and
// converts it to SI. Header: "N atoms", "K atom types", "xlo xhi", "ylo yhi", "zlo zhi" are
// required; "xy xz yz" is accepted only when all three are zero; topology counts of other
// styles are ignored. Sections: Atoms (optional "# sphere" hint; any other hint is refused),
// Velocities (mapped by id; every atom once), Masses / Pair Coeffs / PairIJ Coeffs skipped.
// Atoms keep file order.
StartConfig read_lammps_data(const std::string& path, UnitSystem units);

// Writes a data file that LAMMPS's read_data accepts with `atom_style sphere` in the given
// unit system: numbers as %.17g so that an si write followed by an si read is bit-exact
// (cgs costs one rounding each way). Positions are written as they are, without image
// flags: read_data wraps periodic coordinates itself. "atom types" is the largest type.
void write_lammps_data(const std::string& path, const StartConfig& c, UnitSystem units,
                       const std::string& title);

// Reads the first frame of an extended XYZ file.
// Species mapping (StartConfig::type), first rule that applies:
//  1. an integer column type:I:1 (or species:I:1): its value;
//  2. a species:S:1 column and a comment key species_types="name:type name:type ..." (what
//     write_extxyz writes): that table; a species missing from it is refused;
//  3. a species:S:1 column whose values are all positive integers (OVITO writes unnamed
//     types so): the integer;
//  4. otherwise species names get 1, 2, ... in order of first appearance in the file.
StartConfig read_extxyz(const std::string& path);

// Writes one extended XYZ frame, SI, with
// Properties=id:I:1:species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:density:R:1,
// Lattice and Origin from the box, pbc="T T F", units="si", the comment as comment="...",
// and numbers as %.17g (round trip bit-exact). The species of type t is the chemical symbol
// of atomic number t (ASE accepts only element symbols; then ASE's atomic numbers equal our
// types), listed in species_types so that read_extxyz maps it back; types must be 1..118.
void write_extxyz(const std::string& path, const StartConfig& c, const std::string& comment);

}  // namespace sim
