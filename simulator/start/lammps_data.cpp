// LAMMPS data files, atom_style sphere; see start_file.h.
#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "simulator/start/start_file.h"
#include "simulator/start/text_fields.h"

namespace sim {

using namespace start_detail;

UnitSystem parse_unit_system(const std::string& s, const std::string& option_name) {
  if (s == "si") return UnitSystem::si;
  if (s == "cgs") return UnitSystem::cgs;
  throw std::invalid_argument(option_name + " must be 'si' or 'cgs' (got '" + s + "')");
}

namespace {

const char* const k_bound_names[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
const char* const k_atoms_columns = "7 (id type diameter density x y z) or 10 (with ix iy iz)";

// Header counts of other atom styles: checked to be integers, otherwise ignored.
const char* const k_ignored_counts[] = {
    "bonds", "angles", "dihedrals", "impropers", "bond types", "angle types",
    "dihedral types", "improper types", "extra bond per atom", "extra angle per atom",
    "extra dihedral per atom", "extra improper per atom", "extra special per atom",
    "ellipsoids", "lines", "triangles", "bodies"};

struct DataLine {
  std::size_t number;  // 1-based line in the file
  std::string_view body;  // text before '#', trimmed
  std::string_view hint;  // text after '#', trimmed
};

DataLine split_comment(const std::string& s, std::size_t number) {
  std::string_view v(s);
  const auto hash = v.find('#');
  DataLine d{number, trim(v.substr(0, hash)), {}};
  if (hash != std::string_view::npos) d.hint = trim(v.substr(hash + 1));
  return d;
}

// Header lines begin with a number, section keywords with a letter: that is how read_data
// itself tells them apart.
bool starts_numeric(std::string_view body) {
  if (body.empty()) return false;
  const char ch = body.front();
  return (ch >= '0' && ch <= '9') || ch == '-' || ch == '+' || ch == '.';
}

// A header line split into its leading numbers and the keyword after them ("0 1 xlo xhi").
struct HeaderLine {
  const DataLine& line;
  Tokens tok;
  std::size_t nnum = 0;
  std::string key;
};

HeaderLine split_header_line(const DataLine& l) {
  HeaderLine h{l, split_ws(l.body), 0, {}};
  while (h.nnum < h.tok.size() && starts_numeric(h.tok[h.nnum])) ++h.nnum;
  for (std::size_t k = h.nnum; k < h.tok.size(); ++k) {
    if (!h.key.empty()) h.key += ' ';
    h.key += h.tok[k];
  }
  return h;
}

// One pass over the file: the header, then the sections in file order.
class DataReader {
 public:
  DataReader(const std::string& path, UnitSystem units)
      : m_path(path), m_cgs(units == UnitSystem::cgs), m_raw(read_lines(path)) {
    m_lines.reserve(m_raw.size());
    for (std::size_t i = 0; i < m_raw.size(); ++i) {
      m_lines.push_back(split_comment(m_raw[i], i + 1));
    }
  }

  DataReader(const DataReader&) = delete;  // m_lines views into m_raw
  DataReader& operator=(const DataReader&) = delete;

  StartConfig read();

 private:
  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const {
    fail(m_path, line, what);
  }
  void read_header();
  void header_line(const HeaderLine& h);
  void need(const HeaderLine& h, std::size_t count, const std::string& form) const;
  void count_line(const HeaderLine& h);
  bool bound_line(const HeaderLine& h);
  void check_header_complete() const;
  void start_config();
  void section(const DataLine& l);
  template <class Each>
  void read_section(const std::string& name, std::size_t count, const std::string& origin,
                    Each&& each);
  void skip_section(const std::string& name, std::size_t count);
  void atoms_section(const DataLine& l);
  void atom_row(const DataLine& l, const Tokens& t);
  void unwrap(const DataLine& l, const Tokens& t, double x[3]) const;
  void velocities_section(const DataLine& l);
  void velocity_row(const DataLine& l, const Tokens& t);

  const std::string& m_path;
  const bool m_cgs;
  const std::vector<std::string> m_raw;
  std::vector<DataLine> m_lines;
  std::size_t m_pos = 1;  // index into m_lines; the header starts after the title (index 0)

  // Header.
  std::optional<std::int64_t> m_natoms, m_ntypes;
  std::optional<std::array<double, 2>> m_bounds[3];

  // Sections.
  StartConfig m_c;
  std::size_t m_n = 0;  // header: atoms
  double m_span[3] = {0.0, 0.0, 0.0};  // box edges in file units
  std::string m_atoms_origin;
  bool m_have_atoms = false, m_have_velocities = false, m_have_masses = false,
       m_have_pair = false, m_have_pairij = false;
  std::unordered_map<std::int64_t, std::size_t> m_index_of;  // id -> file order
  std::vector<std::size_t> m_atom_line;                      // file order -> line
  std::vector<std::size_t> m_vel_line;                       // file order -> Velocities line
};

// Header: from line 2 (line 1 is the title) to the first section keyword.
void DataReader::read_header() {
  for (; m_pos < m_lines.size(); ++m_pos) {
    const DataLine& l = m_lines[m_pos];
    if (l.body.empty()) continue;
    if (!starts_numeric(l.body)) break;
    header_line(split_header_line(l));
  }
  check_header_complete();
}

void DataReader::need(const HeaderLine& h, std::size_t count, const std::string& form) const {
  if (h.nnum != count) {
    fail_at(h.line.number, "header line " + quote(h.line.body) + " has " +
                               std::to_string(h.nnum) + " numbers; expected '" + form + "'");
  }
}

void DataReader::header_line(const HeaderLine& h) {
  const DataLine& l = h.line;
  if (h.key == "atoms" || h.key == "atom types") return count_line(h);
  if (bound_line(h)) return;
  if (h.key == "xy xz yz") {
    need(h, 3, "xy xz yz xy xz yz");
    for (int k = 0; k < 3; ++k) {
      if (parse_real(m_path, l.number, h.tok[k], "tilt factor") != 0.0) {
        fail_at(l.number, "tilt factors " + quote(l.body) +
                              "; expected 0 0 0 (triclinic boxes are not supported)");
      }
    }
    return;
  }
  if (std::find(std::begin(k_ignored_counts), std::end(k_ignored_counts), h.key) !=
      std::end(k_ignored_counts)) {
    need(h, 1, "N " + h.key);
    parse_int(m_path, l.number, h.tok[0], "'" + h.key + "'");
    return;
  }
  fail_at(l.number, "unknown header line " + quote(l.body) +
                        "; expected 'N atoms', 'K atom types', 'lo hi xlo xhi' (ylo yhi, zlo "
                        "zhi), 'xy xz yz' or a section keyword");
}

// "N atoms" or "K atom types".
void DataReader::count_line(const HeaderLine& h) {
  const std::size_t line = h.line.number;
  const std::string& key = h.key;
  need(h, 1, "N " + key);
  auto& slot = key == "atoms" ? m_natoms : m_ntypes;
  if (slot) fail_at(line, "second '" + key + "' header line; expected one");
  const std::int64_t v = parse_int(m_path, line, h.tok[0], "'" + key + "'");
  if (v < 0 || (key == "atom types" && v < 1)) {
    fail_at(line, "found " + std::to_string(v) + " " + key + "; expected " +
                      (key == "atoms" ? ">= 0" : ">= 1"));
  }
  slot = v;
}

// "lo hi xlo xhi" (or y, z): false if the line is none of those.
bool DataReader::bound_line(const HeaderLine& h) {
  const auto* const name = std::find(std::begin(k_bound_names), std::end(k_bound_names), h.key);
  if (name == std::end(k_bound_names)) return false;
  const auto k = static_cast<std::size_t>(name - std::begin(k_bound_names));
  const std::size_t line = h.line.number;
  need(h, 2, std::string("lo hi ") + *name);
  if (m_bounds[k]) fail_at(line, std::string("second '") + *name + "' line; expected one");
  const double lo = parse_real(m_path, line, h.tok[0], *name);
  const double hi = parse_real(m_path, line, h.tok[1], *name);
  if (!(lo < hi)) {
    fail_at(line, "box bounds " + quote(h.line.body) + " have lo >= hi; expected lo < hi");
  }
  m_bounds[k] = std::array<double, 2>{lo, hi};
  return true;
}

void DataReader::check_header_complete() const {
  const std::size_t header_end = m_pos < m_lines.size() ? m_lines[m_pos].number : m_raw.size();
  auto missing = [&](const std::string& what) {
    fail_at(header_end, "header ends without a '" + what + "' line; expected it before the "
                        "first section");
  };
  if (!m_natoms) missing("N atoms");
  if (!m_ntypes) missing("K atom types");
  for (int k = 0; k < 3; ++k) {
    if (!m_bounds[k]) missing(std::string("lo hi ") + k_bound_names[k]);
  }
}

// The box from the header, in SI.
void DataReader::start_config() {
  m_n = static_cast<std::size_t>(*m_natoms);
  for (int k = 0; k < 3; ++k) {
    m_span[k] = (*m_bounds[k])[1] - (*m_bounds[k])[0];
    m_c.lo[k] = length_to_si((*m_bounds[k])[0], m_cgs);
    m_c.hi[k] = length_to_si((*m_bounds[k])[1], m_cgs);
  }
  m_atoms_origin = "header: " + std::to_string(m_n) + " atoms";
}

StartConfig DataReader::read() {
  read_header();
  start_config();
  while (m_pos < m_lines.size()) {
    const DataLine& l = m_lines[m_pos];
    if (l.body.empty()) {
      ++m_pos;
      continue;
    }
    section(l);
  }
  if (!m_have_atoms && m_n > 0) {
    fail_at(m_raw.size(), "no Atoms section; expected one (" + m_atoms_origin + ")");
  }
  if (!m_have_velocities) {
    m_c.velocity.assign(3 * m_n, 0.0);
    m_c.omega.assign(3 * m_n, 0.0);
  }
  return std::move(m_c);
}

// The section whose keyword is on line l; leaves m_pos on the next keyword (or the end).
void DataReader::section(const DataLine& l) {
  const std::string name(l.body);
  auto once = [&](bool& flag) {
    if (flag) fail_at(l.number, "second " + quote(name) + " section; expected one");
    flag = true;
  };
  const auto ntypes = static_cast<std::size_t>(*m_ntypes);
  if (name == "Atoms") {
    once(m_have_atoms);
    atoms_section(l);
  } else if (name == "Velocities") {
    once(m_have_velocities);
    velocities_section(l);
  } else if (name == "Masses") {
    // atom_style sphere takes masses from diameter and density; read_data ignores them too.
    once(m_have_masses);
    skip_section(name, ntypes);
  } else if (name == "Pair Coeffs") {
    once(m_have_pair);
    skip_section(name, ntypes);
  } else if (name == "PairIJ Coeffs") {
    once(m_have_pairij);
    skip_section(name, ntypes * (ntypes + 1) / 2);
  } else {
    fail_at(l.number, "section " + quote(name) +
                          "; expected Atoms, Velocities, Masses, Pair Coeffs or PairIJ "
                          "Coeffs (atom_style sphere)");
  }
}

// Reads `count` entry lines of section `name` starting after line index m_pos, calling
// `each(line, tokens)` on each; leaves m_pos on the next section keyword (or the end).
template <class Each>
void DataReader::read_section(const std::string& name, std::size_t count,
                              const std::string& origin, Each&& each) {
  ++m_pos;
  std::size_t done = 0;
  for (; m_pos < m_lines.size() && done < count; ++m_pos) {
    const DataLine& l = m_lines[m_pos];
    if (l.body.empty()) continue;
    if (!starts_numeric(l.body)) {
      fail_at(l.number, name + " section has " + std::to_string(done) + " lines before " +
                            quote(l.body) + "; expected " + std::to_string(count) + " (" +
                            origin + ")");
    }
    each(l, split_ws(l.body));
    ++done;
  }
  if (done < count) {
    fail_at(m_raw.size(), name + " section ends at end of file after " + std::to_string(done) +
                              " lines; expected " + std::to_string(count) + " (" + origin + ")");
  }
  for (; m_pos < m_lines.size(); ++m_pos) {
    const DataLine& l = m_lines[m_pos];
    if (l.body.empty()) continue;
    if (starts_numeric(l.body)) {
      fail_at(l.number, "more than " + std::to_string(count) + " lines in " + name +
                            " section: found " + quote(l.body) +
                            "; expected a section keyword or end of file (" + origin + ")");
    }
    break;
  }
}

void DataReader::skip_section(const std::string& name, std::size_t count) {
  read_section(name, count, "header: atom types", [](const DataLine&, const Tokens&) {});
}

void DataReader::atoms_section(const DataLine& l) {
  if (!l.hint.empty() && split_ws(l.hint)[0] != "sphere") {
    fail_at(l.number, "Atoms section style hint " + quote("# " + std::string(l.hint)) +
                          "; expected '# sphere' or none (this reader handles atom_style "
                          "sphere)");
  }
  // At most one atom per line: a header count far beyond the file (1e12 atoms) must end in
  // the "section ends at end of file" refusal, not in a reservation of terabytes.
  m_c.id.reserve(std::min(m_n, m_lines.size()));
  read_section("Atoms", m_n, m_atoms_origin,
               [&](const DataLine& al, const Tokens& t) { atom_row(al, t); });
}

// "id type diameter density x y z [ix iy iz]".
void DataReader::atom_row(const DataLine& l, const Tokens& t) {
  const std::size_t line = l.number;
  if (t.size() != 7 && t.size() != 10) {
    fail_at(line, "Atoms line " + quote(l.body) + " has " + std::to_string(t.size()) +
                      " columns; expected " + k_atoms_columns);
  }
  const std::int64_t id = parse_int(m_path, line, t[0], "atom id");
  if (id <= 0) fail_at(line, "atom id " + std::to_string(id) + "; expected a positive id");
  const std::int64_t type = parse_int(m_path, line, t[1], "atom type");
  if (type < 1 || type > *m_ntypes) {
    fail_at(line, "atom type " + std::to_string(type) + "; expected 1.." +
                      std::to_string(*m_ntypes) + " (header: atom types)");
  }
  const double diameter = parse_real(m_path, line, t[2], "diameter");
  if (diameter == 0.0) {
    fail_at(line, "diameter 0 (a point particle in atom_style sphere); expected a sphere with "
                  "diameter > 0");
  }
  if (diameter < 0.0) fail_at(line, "diameter " + std::string(t[2]) + "; expected > 0");
  const double density = parse_real(m_path, line, t[3], "density");
  if (!(density > 0.0)) fail_at(line, "density " + std::string(t[3]) + "; expected > 0");
  double x[3];
  static const char* const axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) x[k] = parse_real(m_path, line, t[4 + k], axis[k]);
  if (t.size() == 10) unwrap(l, t, x);
  const double diameter_si = length_to_si(diameter, m_cgs);
  const double density_si = density_to_si(density, m_cgs);
  if (!(diameter_si > 0.0) || !std::isfinite(density_si)) {
    fail_at(line, "diameter " + std::string(t[2]) + " and density " + std::string(t[3]) +
                      " leave the range of doubles in SI units; expected a diameter > 0 and a "
                      "finite density after conversion");
  }
  const auto [it, fresh] = m_index_of.emplace(id, m_c.id.size());
  if (!fresh) {
    fail_at(line, "duplicate atom id " + std::to_string(id) + " (first on line " +
                      std::to_string(m_atom_line[it->second]) + "); expected unique ids");
  }
  m_atom_line.push_back(line);
  m_c.id.push_back(id);
  m_c.type.push_back(static_cast<std::int32_t>(type));
  m_c.diameter.push_back(diameter_si);
  m_c.density.push_back(density_si);
  for (int k = 0; k < 3; ++k) m_c.position.push_back(length_to_si(x[k], m_cgs));
}

// Applies the image flags ix iy iz (columns 8-10) to x, in file units: one conversion
// afterwards keeps exact inputs exact.
void DataReader::unwrap(const DataLine& l, const Tokens& t, double x[3]) const {
  static const char* const flag[3] = {"image flag ix", "image flag iy", "image flag iz"};
  for (int k = 0; k < 3; ++k) {
    const std::int64_t img = parse_int(m_path, l.number, t[7 + k], flag[k]);
    // Flag 0 leaves x alone even where the span overflows (0 * inf would be NaN).
    if (img != 0) x[k] += static_cast<double>(img) * m_span[k];
    if (!std::isfinite(x[k])) {
      fail_at(l.number, std::string(flag[k]) + " " + std::to_string(img) +
                            " unwraps the position past the range of doubles; expected a "
                            "finite unwrapped position");
    }
  }
}

void DataReader::velocities_section(const DataLine& l) {
  if (!m_have_atoms) {
    fail_at(l.number, "Velocities section before the Atoms section; expected Atoms first");
  }
  m_c.velocity.assign(3 * m_n, 0.0);
  m_c.omega.assign(3 * m_n, 0.0);
  m_vel_line.assign(m_n, 0);
  read_section("Velocities", m_n, m_atoms_origin,
               [&](const DataLine& vl, const Tokens& t) { velocity_row(vl, t); });
}

// "id vx vy vz wx wy wz", mapped by id.
void DataReader::velocity_row(const DataLine& l, const Tokens& t) {
  const std::size_t line = l.number;
  if (t.size() != 7) {
    fail_at(line, "Velocities line " + quote(l.body) + " has " + std::to_string(t.size()) +
                      " columns; expected 7 (id vx vy vz wx wy wz)");
  }
  const std::int64_t id = parse_int(m_path, line, t[0], "atom id");
  const auto it = m_index_of.find(id);
  if (it == m_index_of.end()) {
    fail_at(line, "Velocities line for unknown atom id " + std::to_string(id) +
                      "; expected an id from the Atoms section");
  }
  const std::size_t i = it->second;
  if (m_vel_line[i] != 0) {
    fail_at(line, "duplicate Velocities line for atom id " + std::to_string(id) +
                      " (first on line " + std::to_string(m_vel_line[i]) +
                      "); expected one per atom");
  }
  m_vel_line[i] = line;
  static const char* const what[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (int k = 0; k < 3; ++k) {
    m_c.velocity[3 * i + k] = length_to_si(parse_real(m_path, line, t[1 + k], what[k]), m_cgs);
    // Angular velocity is rad/s in both systems.
    m_c.omega[3 * i + k] = parse_real(m_path, line, t[4 + k], what[3 + k]);
  }
}

}  // namespace

StartConfig read_lammps_data(const std::string& path, UnitSystem units) {
  return DataReader(path, units).read();
}

void write_lammps_data(const std::string& path, const StartConfig& c, UnitSystem units,
                       const std::string& title) {
  check_config(c, path);
  const bool cgs = units == UnitSystem::cgs;
  const std::size_t n = c.size();
  const std::int32_t ntypes = n == 0 ? 1 : *std::max_element(c.type.begin(), c.type.end());
  std::string s;
  s.reserve(200 + n * 220);
  s += one_line(title);
  s += "\n\n";
  s += std::to_string(n);
  s += " atoms\n";
  s += std::to_string(ntypes);
  s += " atom types\n\n";
  for (int k = 0; k < 3; ++k) {
    put(s, length_from_si(c.lo[k], cgs));
    put(s, length_from_si(c.hi[k], cgs));
    s += ' ';
    s += k_bound_names[k];
    s += '\n';
  }
  s += "\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    put(s, c.id[i]);
    put(s, std::int64_t{c.type[i]});
    put(s, length_from_si(c.diameter[i], cgs));
    put(s, density_from_si(c.density[i], cgs));
    for (int k = 0; k < 3; ++k) put(s, length_from_si(c.position[3 * i + k], cgs));
    s += '\n';
  }
  s += "\nVelocities\n\n";
  for (std::size_t i = 0; i < n; ++i) {
    put(s, c.id[i]);
    for (int k = 0; k < 3; ++k) {
      put(s, c.velocity.empty() ? 0.0 : length_from_si(c.velocity[3 * i + k], cgs));
    }
    for (int k = 0; k < 3; ++k) put(s, c.omega.empty() ? 0.0 : c.omega[3 * i + k]);
    s += '\n';
  }
  write_file(path, s);
}

}  // namespace sim
