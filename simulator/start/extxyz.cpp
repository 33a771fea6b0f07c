// Extended XYZ start files (first frame); see start_file.h.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "simulator/start/extxyz_comment.h"
#include "simulator/start/start_file.h"
#include "simulator/start/text_fields.h"

namespace sim {

using namespace start_detail;

namespace {

// Chemical symbols by atomic number (index 0 unused): the species names ASE accepts.
const char* const k_elements[] = {
    "",   "H",  "He", "Li", "Be", "B",  "C",  "N",  "O",  "F",  "Ne", "Na", "Mg", "Al", "Si",
    "P",  "S",  "Cl", "Ar", "K",  "Ca", "Sc", "Ti", "V",  "Cr", "Mn", "Fe", "Co", "Ni", "Cu",
    "Zn", "Ga", "Ge", "As", "Se", "Br", "Kr", "Rb", "Sr", "Y",  "Zr", "Nb", "Mo", "Tc", "Ru",
    "Rh", "Pd", "Ag", "Cd", "In", "Sn", "Sb", "Te", "I",  "Xe", "Cs", "Ba", "La", "Ce", "Pr",
    "Nd", "Pm", "Sm", "Eu", "Gd", "Tb", "Dy", "Ho", "Er", "Tm", "Yb", "Lu", "Hf", "Ta", "W",
    "Re", "Os", "Ir", "Pt", "Au", "Hg", "Tl", "Pb", "Bi", "Po", "At", "Rn", "Fr", "Ra", "Ac",
    "Th", "Pa", "U",  "Np", "Pu", "Am", "Cm", "Bk", "Cf", "Es", "Fm", "Md", "No", "Lr", "Rf",
    "Db", "Sg", "Bh", "Hs", "Mt", "Ds", "Rg", "Cn", "Nh", "Fl", "Mc", "Lv", "Ts", "Og"};
constexpr int k_max_element = static_cast<int>(std::size(k_elements)) - 1;

// Most columns an atom line of Properties may have (a million: far beyond any real file).
constexpr std::size_t k_max_columns = 1000000;

// A usable species type: 1 .. INT32_MAX.
bool valid_type(std::optional<std::int64_t> ty) {
  return ty && *ty >= 1 && *ty <= std::numeric_limits<std::int32_t>::max();
}

struct Column {
  std::string name;
  char type;        // S, R, I or L
  std::size_t width;
  std::size_t first;  // index of its first token on an atom line
};

// Properties=name:type:width:... as columns (line 2).
std::vector<Column> parse_properties(const std::string& path, const std::string& props) {
  std::vector<std::string> parts;
  std::stringstream ss(props);
  std::string part;
  while (std::getline(ss, part, ':')) parts.push_back(part);
  if (parts.empty() || parts.size() % 3 != 0) {
    fail(path, 2, "Properties=" + props + " is not a list of name:type:columns triples");
  }
  std::vector<Column> cols;
  std::size_t first = 0;
  for (std::size_t k = 0; k < parts.size(); k += 3) {
    const auto w = to_int64(parts[k + 2]);
    const bool known_type = parts[k + 1].size() == 1 &&
                            std::string_view("SRIL").find(parts[k + 1][0]) != std::string_view::npos;
    if (!known_type || !w || *w < 1) {
      fail(path, 2, "Properties entry " + parts[k] + ":" + parts[k + 1] + ":" + parts[k + 2] +
                        "; expected name:T:n with T one of S, R, I, L and n >= 1");
    }
    // No atom line can hold that many tokens; the bound also keeps the sum of the widths
    // from wrapping around (which made column indices point past the line).
    if (static_cast<std::uint64_t>(*w) > k_max_columns - first) {
      fail(path, 2, "Properties=" + props + " declares more than " +
                        std::to_string(k_max_columns) +
                        " columns; expected a width an atom line can hold");
    }
    cols.push_back({parts[k], parts[k + 1][0], static_cast<std::size_t>(*w), first});
    first += static_cast<std::size_t>(*w);
  }
  return cols;
}

// One atom line, split.
struct Row {
  std::size_t line;
  Tokens t;
};

class XyzReader {
 public:
  explicit XyzReader(const std::string& path) : m_path(path), m_lines(read_lines(path)) {}
  XyzReader(const XyzReader&) = delete;  // the column pointers point into m_cols
  XyzReader& operator=(const XyzReader&) = delete;

  StartConfig read();

 private:
  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const {
    fail(m_path, line, what);
  }
  const std::string* get(const char* key) const {
    const auto it = m_kv.find(key);
    return it == m_kv.end() ? nullptr : &it->second;
  }
  void read_count();
  void read_units();
  void read_box();
  const Column* find_col(const std::string& name, const std::string& types,
                         std::size_t w) const;
  void read_columns();
  void read_atoms();
  double real(const Row& r, const Column* col, std::size_t k) const {
    return parse_real(m_path, r.line, r.t[col->first + k], col->name);
  }
  void atom_row(std::size_t i, const Row& r);
  void atom_size(std::size_t i, const Row& r);
  void atom_density(std::size_t i, const Row& r);
  void check_frame_end() const;
  void species_from_table(const std::string& species_types);
  void species_from_names();

  const std::string& m_path;
  const std::vector<std::string> m_lines;
  KeyValues m_kv;  // line 2
  std::size_t m_n = 0;
  bool m_cgs = false;
  StartConfig m_c;

  std::string m_props;  // Properties as given (or the extxyz default)
  std::vector<Column> m_cols;
  std::size_t m_width = 0;  // tokens on an atom line
  const Column *m_pos = nullptr, *m_radius = nullptr, *m_diameter = nullptr, *m_id = nullptr,
               *m_velo = nullptr, *m_omega = nullptr, *m_density = nullptr, *m_mass = nullptr;
  const Column* m_int_type = nullptr;  // species rule 1
  const Column* m_name = nullptr;      // species rules 2 to 4, with m_names

  std::vector<std::string> m_names;
  std::unordered_map<std::int64_t, std::size_t> m_line_of_id;
};

StartConfig XyzReader::read() {
  read_count();
  m_kv = parse_comment_line(m_path, m_lines[1]);
  read_units();
  read_box();
  read_columns();
  read_atoms();
  check_frame_end();
  if (m_name) {
    if (const auto* st = get("species_types")) {
      species_from_table(*st);
    } else {
      species_from_names();
    }
  }
  return std::move(m_c);
}

// Line 1, and that a comment line follows.
void XyzReader::read_count() {
  if (m_lines.empty()) fail_at(1, "empty file; expected the atom count on line 1");
  const auto count_tok = split_ws(m_lines[0]);
  std::optional<std::int64_t> count;
  if (count_tok.size() == 1) count = to_int64(count_tok[0]);
  if (!count || *count < 0) {
    fail_at(1, "found " + quote(trim(m_lines[0])) + "; expected the atom count (an integer >= 0)");
  }
  m_n = static_cast<std::size_t>(*count);
  if (m_lines.size() < 2) fail_at(2, "file ends after line 1; expected the comment line");
}

void XyzReader::read_units() {
  if (const auto* u = get("units")) {
    if (*u == "cgs") {
      m_cgs = true;
    } else if (*u != "si") {
      fail_at(2, "units=" + quote(*u) + "; expected 'si' or 'cgs'");
    }
  }
}

// Lattice (orthorhombic) and Origin, in SI.
void XyzReader::read_box() {
  const auto* lattice = get("lattice");
  if (!lattice) fail_at(2, "no Lattice key; expected the box as Lattice=\"Lx 0 0 0 Ly 0 0 0 Lz\"");
  const auto cell = parse_reals(m_path, 2, *lattice, 9, "Lattice");
  double origin[3] = {0.0, 0.0, 0.0};
  const auto* o = get("origin");
  if (o) {
    const auto v = parse_reals(m_path, 2, *o, 3, "Origin");
    std::copy(v.begin(), v.end(), origin);
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a != b && cell[3 * a + b] != 0.0) {
        fail_at(2, "Lattice=\"" + *lattice +
                       "\" is not orthorhombic; expected zero off-diagonal entries");
      }
    }
    const double edge = cell[4 * a];
    if (!(edge > 0.0)) {
      fail_at(2, "Lattice=\"" + *lattice + "\" has edge " + std::to_string(a + 1) +
                     " of length " + fmt17(edge) + "; expected > 0");
    }
    // Box edges in file units first, then one conversion each, as for LAMMPS files.
    m_c.lo[a] = length_to_si(origin[a], m_cgs);
    m_c.hi[a] = length_to_si(origin[a] + edge, m_cgs);
    // An edge lost in the rounding of a far origin (1e20 + 1) or one that overflows it.
    if (!std::isfinite(m_c.hi[a]) || !(m_c.lo[a] < m_c.hi[a])) {
      fail_at(2, "Origin=\"" + (o ? *o : std::string("0 0 0")) + "\" and Lattice edge " +
                     std::to_string(a + 1) + " " + fmt17(edge) + " give the box bounds " +
                     fmt17(m_c.lo[a]) + " " + fmt17(m_c.hi[a]) +
                     "; expected finite bounds with lo < hi");
    }
  }
}

// The column called `name`, which must then be of one of `types` and `w` wide; null if none.
const Column* XyzReader::find_col(const std::string& name, const std::string& types,
                                  std::size_t w) const {
  for (const auto& col : m_cols) {
    if (col.name != name) continue;
    if (types.find(col.type) == std::string::npos || col.width != w) {
      fail_at(2, "Properties column " + col.name + ":" + col.type + ":" +
                     std::to_string(col.width) + "; expected " + name + ":" +
                     types.substr(0, 1) + ":" + std::to_string(w));
    }
    return &col;
  }
  return nullptr;
}

// Properties=name:type:width:...; the extxyz default is species:S:1:pos:R:3.
void XyzReader::read_columns() {
  m_props = get("properties") ? *get("properties") : "species:S:1:pos:R:3";
  m_cols = parse_properties(m_path, m_props);
  m_width = m_cols.back().first + m_cols.back().width;
  m_pos = find_col("pos", "R", 3);
  m_radius = find_col("radius", "R", 1);
  m_diameter = find_col("diameter", "R", 1);
  const Column* type_col = find_col("type", "IS", 1);
  const Column* species_col = find_col("species", "SI", 1);
  m_id = find_col("id", "I", 1);
  m_velo = find_col("velo", "R", 3);
  m_omega = find_col("omega", "R", 3);
  m_density = find_col("density", "R", 1);
  m_mass = find_col("mass", "R", 1);
  const std::string props = "Properties=" + m_props;
  if (!m_pos) fail_at(2, props + " has no pos column; expected pos:R:3");
  if (!m_radius && !m_diameter) {
    fail_at(2, props + " has neither radius:R:1 nor diameter:R:1; expected one");
  }
  // An integer column wins (rule 1); a string column goes through the species rules.
  for (const Column* col : {type_col, species_col}) {
    if (col && col->type == 'I' && !m_int_type) m_int_type = col;
  }
  if (!m_int_type) m_name = species_col ? species_col : type_col;
  if (!m_int_type && !m_name) {
    fail_at(2, props + " has no species:S:1 or type:I:1 column; expected one");
  }
}

void XyzReader::read_atoms() {
  const std::size_t n = m_n;
  if (m_lines.size() < 2 + n) {
    fail_at(m_lines.size() + 1, "file ends after " + std::to_string(m_lines.size() - 2) +
                                    " atom lines; expected " + std::to_string(n) +
                                    " (count on line 1)");
  }
  m_c.id.resize(n);
  m_c.type.resize(n);
  m_c.diameter.resize(n);
  m_c.density.assign(n, 0.0);
  m_c.position.resize(3 * n);
  m_c.velocity.assign(3 * n, 0.0);
  m_c.omega.assign(3 * n, 0.0);
  m_names.resize(m_name ? n : 0);
  for (std::size_t i = 0; i < n; ++i) atom_row(i, Row{i + 3, split_ws(m_lines[i + 2])});
}

void XyzReader::atom_row(std::size_t i, const Row& r) {
  if (r.t.size() != m_width) {
    fail_at(r.line, "atom line has " + std::to_string(r.t.size()) + " columns; expected " +
                        std::to_string(m_width) + " from Properties=" + m_props);
  }
  for (int k = 0; k < 3; ++k) m_c.position[3 * i + k] = length_to_si(real(r, m_pos, k), m_cgs);
  atom_size(i, r);
  if (m_id) {
    m_c.id[i] = parse_int(m_path, r.line, r.t[m_id->first], "id");
    const auto [it, fresh] = m_line_of_id.emplace(m_c.id[i], r.line);
    if (!fresh) {
      fail_at(r.line, "duplicate id " + std::to_string(m_c.id[i]) + " (first on line " +
                          std::to_string(it->second) + "); expected unique ids");
    }
  } else {
    m_c.id[i] = static_cast<std::int64_t>(i + 1);
  }
  if (m_int_type) {
    const std::int64_t ty = parse_int(m_path, r.line, r.t[m_int_type->first], m_int_type->name);
    if (!valid_type(ty)) fail_at(r.line, m_int_type->name + " " + std::to_string(ty) + "; expected >= 1");
    m_c.type[i] = static_cast<std::int32_t>(ty);
  } else {
    m_names[i] = std::string(r.t[m_name->first]);
  }
  if (m_velo) {
    for (int k = 0; k < 3; ++k) m_c.velocity[3 * i + k] = length_to_si(real(r, m_velo, k), m_cgs);
  }
  if (m_omega) {
    for (int k = 0; k < 3; ++k) m_c.omega[3 * i + k] = real(r, m_omega, k);
  }
  atom_density(i, r);
}

// The radius or diameter column, as a diameter in SI.
void XyzReader::atom_size(std::size_t i, const Row& r) {
  const double size = m_radius ? real(r, m_radius, 0) : real(r, m_diameter, 0);
  const std::string what = m_radius ? "radius " : "diameter ";
  if (!(size > 0.0)) fail_at(r.line, what + fmt17(size) + "; expected > 0");
  // Doubling is exact, so radius files round-trip bit for bit.
  m_c.diameter[i] = length_to_si(m_radius ? 2.0 * size : size, m_cgs);
  if (!std::isfinite(m_c.diameter[i]) || !(m_c.diameter[i] > 0.0)) {
    fail_at(r.line, what + fmt17(size) +
                        " leaves the range of doubles as a diameter in SI units; expected a "
                        "finite diameter > 0 after conversion");
  }
}

// The density column, or the mass column over the sphere's volume; 0 (unknown) without either.
void XyzReader::atom_density(std::size_t i, const Row& r) {
  if (m_density) {
    const double rho = real(r, m_density, 0);
    if (!(rho > 0.0)) fail_at(r.line, "density " + fmt17(rho) + "; expected > 0");
    m_c.density[i] = density_to_si(rho, m_cgs);
  } else if (m_mass) {
    const double m = real(r, m_mass, 0);
    if (!(m > 0.0)) fail_at(r.line, "mass " + fmt17(m) + "; expected > 0");
    const double d = m_c.diameter[i];
    m_c.density[i] = mass_to_si(m, m_cgs) / (std::numbers::pi / 6.0 * d * d * d);
  }
  const double rho = m_c.density[i];
  if (!std::isfinite(rho) || ((m_density || m_mass) && !(rho > 0.0))) {
    fail_at(r.line, std::string(m_density ? "density " : "mass ") +
                        std::string(r.t[(m_density ? m_density : m_mass)->first]) +
                        " gives the density " + fmt17(rho) +
                        " kg/m^3 in SI units; expected a finite density > 0");
  }
}

// What follows the frame must be nothing or the next frame's count: anything else means
// line 1 undercounts the atoms.
void XyzReader::check_frame_end() const {
  for (std::size_t k = 2 + m_n; k < m_lines.size(); ++k) {
    const auto t = split_ws(m_lines[k]);
    if (t.empty()) continue;
    if (t.size() == 1 && to_int64(t[0])) break;
    fail_at(k + 1, "more lines than the " + std::to_string(m_n) +
                       " atoms declared on line 1: found " + quote(trim(m_lines[k])) +
                       "; expected end of file or the next frame's atom count");
  }
}

// Species rule 2: species_types="name:type ..." from line 2.
void XyzReader::species_from_table(const std::string& species_types) {
  std::map<std::string, std::int32_t> table;
  for (auto entry : split_ws(species_types)) {
    const auto colon = entry.rfind(':');
    std::optional<std::int64_t> ty;
    if (colon != std::string_view::npos) ty = to_int64(entry.substr(colon + 1));
    if (!valid_type(ty)) {
      fail_at(2, "species_types entry " + quote(entry) + "; expected name:type, type >= 1");
    }
    table[std::string(entry.substr(0, colon))] = static_cast<std::int32_t>(*ty);
  }
  for (std::size_t i = 0; i < m_n; ++i) {
    const auto it = table.find(m_names[i]);
    if (it == table.end()) {
      fail_at(i + 3, "species " + quote(m_names[i]) +
                         " is not in species_types on line 2; expected one of its names");
    }
    m_c.type[i] = it->second;
  }
}

// Species rules 3 (all names positive integers) and 4 (1, 2, ... by first appearance).
void XyzReader::species_from_names() {
  const bool all_numeric = std::all_of(m_names.begin(), m_names.end(),
                                       [](const std::string& s) { return valid_type(to_int64(s)); });
  std::map<std::string, std::int32_t> table;
  std::int32_t next = 1;
  for (std::size_t i = 0; i < m_n; ++i) {
    if (all_numeric) {
      m_c.type[i] = static_cast<std::int32_t>(*to_int64(m_names[i]));
    } else {
      const auto [it, fresh] = table.emplace(m_names[i], next);
      if (fresh) ++next;
      m_c.type[i] = it->second;
    }
  }
}

// The reader rebuilds hi as Origin + edge; hi - lo rounded may miss hi by an ulp when lo is
// not zero, so step to a neighbouring edge for which lo + edge gives hi back exactly.
double edge_for(double lo, double hi) {
  const double edge = hi - lo;
  double up = edge, down = edge;
  for (int k = 0; k < 8; ++k) {
    if (lo + up == hi) return up;
    if (lo + down == hi) return down;
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, 0.0);
  }
  return edge;
}

// "symbol:type ..." for the types in c, each of which must have an element symbol.
std::string species_types_of(const std::string& path, const StartConfig& c) {
  std::vector<bool> used(k_max_element + 1, false);
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c.type[i] > k_max_element) {
      fail_write(path, "type " + std::to_string(c.type[i]) + " of particle " + std::to_string(i) +
                           " has no element symbol; expected 1.." + std::to_string(k_max_element));
    }
    used[c.type[i]] = true;
  }
  std::string species_types;
  for (int t = 1; t <= k_max_element; ++t) {
    if (!used[t]) continue;
    if (!species_types.empty()) species_types += ' ';
    species_types += std::string(k_elements[t]) + ":" + std::to_string(t);
  }
  return species_types;
}

}  // namespace

StartConfig read_extxyz(const std::string& path) { return XyzReader(path).read(); }

void write_extxyz(const std::string& path, const StartConfig& c, const std::string& comment) {
  check_config(c, path);
  const std::size_t n = c.size();
  const std::string species_types = species_types_of(path, c);
  std::string s;
  s.reserve(400 + n * 300);
  s += std::to_string(n);
  s += "\nLattice=\"";
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a == b) {
        put(s, edge_for(c.lo[a], c.hi[a]));
      } else {
        s += " 0";
      }
    }
  }
  s += "\" Origin=\"";
  for (int a = 0; a < 3; ++a) put(s, c.lo[a]);
  s += "\" Properties=id:I:1:species:S:1:pos:R:3:radius:R:1:velo:R:3:omega:R:3:density:R:1";
  s += " pbc=\"T T F\" units=si species_types=\"";
  s += species_types;
  s += "\" comment=\"";
  s += escape_quoted(comment);
  s += "\"\n";
  for (std::size_t i = 0; i < n; ++i) {
    s += std::to_string(c.id[i]);
    s += ' ';
    s += k_elements[c.type[i]];
    for (int k = 0; k < 3; ++k) put(s, c.position[3 * i + k]);
    put(s, c.diameter[i] / 2.0);
    for (int k = 0; k < 3; ++k) put(s, c.velocity.empty() ? 0.0 : c.velocity[3 * i + k]);
    for (int k = 0; k < 3; ++k) put(s, c.omega.empty() ? 0.0 : c.omega[3 * i + k]);
    put(s, c.density[i]);
    s += '\n';
  }
  write_file(path, s);
}

}  // namespace sim
