// LAMMPS data (atom_style sphere) and extended XYZ start files; see start_file.h.
#include "simulator/start/start_file.h"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <unordered_map>

namespace sim {

UnitSystem parse_unit_system(const std::string& s, const std::string& option_name) {
  if (s == "si") return UnitSystem::si;
  if (s == "cgs") return UnitSystem::cgs;
  throw std::invalid_argument(option_name + " must be 'si' or 'cgs' (got '" + s + "')");
}

namespace {

// ---------------------------------------------------------------------------------------
// Text helpers shared by both formats.

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw StartFileError(path + ":" + std::to_string(line) + ": " + what);
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw StartFileError("cannot open '" + path + "' for reading: " + std::strerror(errno));
  }
  std::vector<std::string> lines;
  std::string s;
  while (std::getline(in, s)) {
    // Files from Windows tools end lines with CR LF; the CR is not part of any value.
    if (!s.empty() && s.back() == '\r') s.pop_back();
    lines.push_back(std::move(s));
  }
  if (in.bad()) throw StartFileError("error while reading '" + path + "'");
  return lines;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> split_ws(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    std::size_t j = i;
    while (j < s.size() && !is_space(s[j])) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

std::string quote(std::string_view s) {
  std::string q;
  q.reserve(s.size() + 2);
  q += '\'';
  q += s;
  q += '\'';
  return q;
}

// Strict number parsing: the whole token must be the number, as LAMMPS's own
// utils::numeric insists; from_chars also accepts "inf"/"nan", which are refused here.
std::optional<double> to_double(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double v = 0.0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<std::int64_t> to_int64(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  std::int64_t v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

double parse_real(const std::string& path, std::size_t line, std::string_view tok,
                  const std::string& what) {
  auto v = to_double(tok);
  if (!v) {
    fail(path, line, "found " + quote(tok) + " for " + what + "; expected a finite real number");
  }
  if (!std::isfinite(*v)) {
    fail(path, line,
         "found non-finite value " + quote(tok) + " for " + what + "; expected a finite number");
  }
  return *v;
}

std::int64_t parse_int(const std::string& path, std::size_t line, std::string_view tok,
                       const std::string& what) {
  auto v = to_int64(tok);
  if (!v) fail(path, line, "found " + quote(tok) + " for " + what + "; expected an integer");
  return *v;
}

// %.17g: enough digits that strtod gives back the same double.
std::string fmt17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Appends " <v>" (%.17g) or " <i>": the writers' only way of producing numbers.
void put(std::string& s, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, " %.17g", v);
  s += buf;
}
void put(std::string& s, std::int64_t i) {
  s += ' ';
  s += std::to_string(i);
}

// Conversions to SI are one correctly rounded operation each (x / 100, rho * 1000) so that a
// value given exactly in the file (e.g. 0.5 cm) becomes the double nearest to its exact SI
// value, the same double as the SI literal (0.005).
double length_to_si(double v, bool cgs) { return cgs ? v / 100.0 : v; }
double density_to_si(double v, bool cgs) { return cgs ? v * 1000.0 : v; }
double mass_to_si(double v, bool cgs) { return cgs ? v / 1000.0 : v; }
double length_from_si(double v, bool cgs) { return cgs ? v * 100.0 : v; }
double density_from_si(double v, bool cgs) { return cgs ? v / 1000.0 : v; }

// Checks the arrays of a configuration before writing it; writing garbage would only move
// the failure into the other program.
void check_config(const StartConfig& c, const std::string& path) {
  const std::size_t n = c.id.size();
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("cannot write '" + path + "': " + what);
  };
  auto check_len = [&](std::size_t got, std::size_t want, const char* name, bool may_be_empty) {
    if (got != want && !(may_be_empty && got == 0)) {
      bad(std::string(name) + " has " + std::to_string(got) + " entries; expected " +
          std::to_string(want) + (may_be_empty ? " or none" : ""));
    }
  };
  check_len(c.type.size(), n, "type", false);
  check_len(c.diameter.size(), n, "diameter", false);
  check_len(c.density.size(), n, "density", false);
  check_len(c.position.size(), 3 * n, "position", false);
  check_len(c.velocity.size(), 3 * n, "velocity", true);
  check_len(c.omega.size(), 3 * n, "omega", true);
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(c.lo[k]) || !std::isfinite(c.hi[k]) || !(c.lo[k] < c.hi[k])) {
      bad("box bounds in dimension " + std::to_string(k) + " must be finite with lo < hi (got " +
          fmt17(c.lo[k]) + " " + fmt17(c.hi[k]) + ")");
    }
  }
  std::unordered_map<std::int64_t, std::size_t> seen;
  for (std::size_t i = 0; i < n; ++i) {
    const std::string at = " of particle " + std::to_string(i) + " (id " +
                           std::to_string(c.id[i]) + ")";
    if (c.id[i] <= 0) bad("id" + at + " must be positive");
    if (!seen.emplace(c.id[i], i).second) bad("duplicate id" + at);
    if (c.type[i] < 1) bad("type" + at + " must be >= 1 (got " + std::to_string(c.type[i]) + ")");
    if (!std::isfinite(c.diameter[i]) || !(c.diameter[i] > 0.0)) {
      bad("diameter" + at + " must be finite and > 0 (got " + fmt17(c.diameter[i]) + ")");
    }
    if (!std::isfinite(c.density[i]) || !(c.density[i] > 0.0)) {
      bad("density" + at + " must be finite and > 0 (got " + fmt17(c.density[i]) + ")");
    }
    for (int k = 0; k < 3; ++k) {
      const double p = c.position[3 * i + k];
      const double v = c.velocity.empty() ? 0.0 : c.velocity[3 * i + k];
      const double w = c.omega.empty() ? 0.0 : c.omega[3 * i + k];
      if (!std::isfinite(p) || !std::isfinite(v) || !std::isfinite(w)) {
        bad("non-finite position, velocity or omega" + at);
      }
    }
  }
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw StartFileError("cannot open '" + path + "' for writing: " + std::strerror(errno));
  }
  out << text;
  out.flush();
  if (!out) throw StartFileError("error while writing '" + path + "'");
}

std::string one_line(std::string s) {
  for (char& ch : s) {
    if (ch == '\n' || ch == '\r') ch = ' ';
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// LAMMPS data file.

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

const char* const k_atoms_columns = "7 (id type diameter density x y z) or 10 (with ix iy iz)";

}  // namespace

StartConfig read_lammps_data(const std::string& path, UnitSystem units) {
  const bool cgs = units == UnitSystem::cgs;
  const std::vector<std::string> raw = read_lines(path);
  std::vector<DataLine> lines;
  lines.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) lines.push_back(split_comment(raw[i], i + 1));

  // Header: from line 2 (line 1 is the title) to the first section keyword.
  std::optional<std::int64_t> natoms, ntypes;
  std::optional<std::array<double, 2>> bounds[3];
  std::size_t pos = 1;
  static const char* const ignored_counts[] = {
      "bonds", "angles", "dihedrals", "impropers", "bond types", "angle types",
      "dihedral types", "improper types", "extra bond per atom", "extra angle per atom",
      "extra dihedral per atom", "extra improper per atom", "extra special per atom",
      "ellipsoids", "lines", "triangles", "bodies"};
  static const char* const bound_names[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
  for (; pos < lines.size(); ++pos) {
    const DataLine& l = lines[pos];
    if (l.body.empty()) continue;
    if (!starts_numeric(l.body)) break;
    const auto tok = split_ws(l.body);
    std::size_t nnum = 0;
    while (nnum < tok.size() && starts_numeric(tok[nnum])) ++nnum;
    std::string key;
    for (std::size_t k = nnum; k < tok.size(); ++k) {
      if (!key.empty()) key += ' ';
      key += tok[k];
    }
    auto need = [&](std::size_t count, const std::string& form) {
      if (nnum != count) {
        fail(path, l.number, "header line " + quote(l.body) + " has " + std::to_string(nnum) +
                                 " numbers; expected '" + form + "'");
      }
    };
    if (key == "atoms" || key == "atom types") {
      need(1, "N " + key);
      auto& slot = key == "atoms" ? natoms : ntypes;
      if (slot) fail(path, l.number, "second '" + key + "' header line; expected one");
      const std::int64_t v = parse_int(path, l.number, tok[0], "'" + key + "'");
      if (v < 0 || (key == "atom types" && v < 1)) {
        fail(path, l.number, "found " + std::to_string(v) + " " + key + "; expected " +
                                 (key == "atoms" ? ">= 0" : ">= 1"));
      }
      slot = v;
      continue;
    }
    bool is_bound = false;
    for (int k = 0; k < 3; ++k) {
      if (key != bound_names[k]) continue;
      need(2, std::string("lo hi ") + bound_names[k]);
      if (bounds[k]) {
        fail(path, l.number, std::string("second '") + bound_names[k] + "' line; expected one");
      }
      const double lo = parse_real(path, l.number, tok[0], bound_names[k]);
      const double hi = parse_real(path, l.number, tok[1], bound_names[k]);
      if (!(lo < hi)) {
        fail(path, l.number, "box bounds " + quote(l.body) + " have lo >= hi; expected lo < hi");
      }
      bounds[k] = std::array<double, 2>{lo, hi};
      is_bound = true;
    }
    if (is_bound) continue;
    if (key == "xy xz yz") {
      need(3, "xy xz yz xy xz yz");
      for (int k = 0; k < 3; ++k) {
        if (parse_real(path, l.number, tok[k], "tilt factor") != 0.0) {
          fail(path, l.number, "tilt factors " + quote(l.body) +
                                   "; expected 0 0 0 (triclinic boxes are not supported)");
        }
      }
      continue;
    }
    if (std::find(std::begin(ignored_counts), std::end(ignored_counts), key) !=
        std::end(ignored_counts)) {
      need(1, "N " + key);
      parse_int(path, l.number, tok[0], "'" + key + "'");
      continue;
    }
    fail(path, l.number, "unknown header line " + quote(l.body) +
                             "; expected 'N atoms', 'K atom types', 'lo hi xlo xhi' (ylo yhi, zlo "
                             "zhi), 'xy xz yz' or a section keyword");
  }
  const std::size_t header_end = pos < lines.size() ? lines[pos].number : raw.size();
  auto missing = [&](const std::string& what) {
    fail(path, header_end, "header ends without a '" + what + "' line; expected it before the "
                           "first section");
  };
  if (!natoms) missing("N atoms");
  if (!ntypes) missing("K atom types");
  for (int k = 0; k < 3; ++k) {
    if (!bounds[k]) missing(std::string("lo hi ") + bound_names[k]);
  }

  StartConfig c;
  const auto n = static_cast<std::size_t>(*natoms);
  double span[3];
  for (int k = 0; k < 3; ++k) {
    span[k] = (*bounds[k])[1] - (*bounds[k])[0];
    c.lo[k] = length_to_si((*bounds[k])[0], cgs);
    c.hi[k] = length_to_si((*bounds[k])[1], cgs);
  }

  bool have_atoms = false, have_velocities = false, have_masses = false, have_pair = false,
       have_pairij = false;
  std::unordered_map<std::int64_t, std::size_t> index_of;  // id -> file order
  std::vector<std::size_t> atom_line;

  // Reads `count` entry lines of section `name` starting after line index `pos`, calling
  // `each(line, tokens)` on each; leaves `pos` on the next section keyword (or the end).
  auto read_section = [&](const std::string& name, std::size_t count, const std::string& origin,
                          auto&& each) {
    ++pos;
    std::size_t done = 0;
    for (; pos < lines.size() && done < count; ++pos) {
      const DataLine& l = lines[pos];
      if (l.body.empty()) continue;
      if (!starts_numeric(l.body)) {
        fail(path, l.number, name + " section has " + std::to_string(done) + " lines before " +
                                 quote(l.body) + "; expected " + std::to_string(count) + " (" +
                                 origin + ")");
      }
      each(l, split_ws(l.body));
      ++done;
    }
    if (done < count) {
      fail(path, raw.size(), name + " section ends at end of file after " +
                                 std::to_string(done) + " lines; expected " +
                                 std::to_string(count) + " (" + origin + ")");
    }
    for (; pos < lines.size(); ++pos) {
      const DataLine& l = lines[pos];
      if (l.body.empty()) continue;
      if (starts_numeric(l.body)) {
        fail(path, l.number, "more than " + std::to_string(count) + " lines in " + name +
                                 " section: found " + quote(l.body) +
                                 "; expected a section keyword or end of file (" + origin + ")");
      }
      break;
    }
  };

  const std::string atoms_origin = "header: " + std::to_string(n) + " atoms";
  while (pos < lines.size()) {
    const DataLine& l = lines[pos];
    if (l.body.empty()) {
      ++pos;
      continue;
    }
    const std::string name(l.body);
    auto once = [&](bool& flag) {
      if (flag) fail(path, l.number, "second " + quote(name) + " section; expected one");
      flag = true;
    };
    if (name == "Atoms") {
      once(have_atoms);
      if (!l.hint.empty() && split_ws(l.hint)[0] != "sphere") {
        fail(path, l.number, "Atoms section style hint " + quote("# " + std::string(l.hint)) +
                                 "; expected '# sphere' or none (this reader handles atom_style "
                                 "sphere)");
      }
      // At most one atom per line: a header count far beyond the file (1e12 atoms) must end in
      // the "section ends at end of file" refusal, not in a reservation of terabytes.
      c.id.reserve(std::min(n, lines.size()));
      read_section("Atoms", n, atoms_origin,
                   [&](const DataLine& al, const std::vector<std::string_view>& t) {
        if (t.size() != 7 && t.size() != 10) {
          fail(path, al.number, "Atoms line " + quote(al.body) + " has " +
                                    std::to_string(t.size()) + " columns; expected " +
                                    k_atoms_columns);
        }
        const std::int64_t id = parse_int(path, al.number, t[0], "atom id");
        if (id <= 0) {
          fail(path, al.number, "atom id " + std::to_string(id) + "; expected a positive id");
        }
        const std::int64_t type = parse_int(path, al.number, t[1], "atom type");
        if (type < 1 || type > *ntypes) {
          fail(path, al.number, "atom type " + std::to_string(type) + "; expected 1.." +
                                    std::to_string(*ntypes) + " (header: atom types)");
        }
        const double diameter = parse_real(path, al.number, t[2], "diameter");
        if (diameter == 0.0) {
          fail(path, al.number, "diameter 0 (a point particle in atom_style sphere); expected a "
                                "sphere with diameter > 0");
        }
        if (diameter < 0.0) {
          fail(path, al.number, "diameter " + std::string(t[2]) + "; expected > 0");
        }
        const double density = parse_real(path, al.number, t[3], "density");
        if (!(density > 0.0)) {
          fail(path, al.number, "density " + std::string(t[3]) + "; expected > 0");
        }
        double x[3];
        static const char* const axis[3] = {"x", "y", "z"};
        for (int k = 0; k < 3; ++k) x[k] = parse_real(path, al.number, t[4 + k], axis[k]);
        if (t.size() == 10) {
          // Unwrap in file units first: one conversion afterwards keeps exact inputs exact.
          static const char* const flag[3] = {"image flag ix", "image flag iy", "image flag iz"};
          for (int k = 0; k < 3; ++k) {
            const std::int64_t img = parse_int(path, al.number, t[7 + k], flag[k]);
            // Flag 0 leaves x alone even where the span overflows (0 * inf would be NaN).
            if (img != 0) x[k] += static_cast<double>(img) * span[k];
            if (!std::isfinite(x[k])) {
              fail(path, al.number, std::string(flag[k]) + " " + std::to_string(img) +
                                        " unwraps the position past the range of doubles; "
                                        "expected a finite unwrapped position");
            }
          }
        }
        const double diameter_si = length_to_si(diameter, cgs);
        const double density_si = density_to_si(density, cgs);
        if (!(diameter_si > 0.0) || !std::isfinite(density_si)) {
          fail(path, al.number, "diameter " + std::string(t[2]) + " and density " + std::string(t[3]) +
                                    " leave the range of doubles in SI units; expected a diameter > 0 "
                                    "and a finite density after conversion");
        }
        const auto [it, fresh] = index_of.emplace(id, c.id.size());
        if (!fresh) {
          fail(path, al.number, "duplicate atom id " + std::to_string(id) + " (first on line " +
                                    std::to_string(atom_line[it->second]) +
                                    "); expected unique ids");
        }
        atom_line.push_back(al.number);
        c.id.push_back(id);
        c.type.push_back(static_cast<std::int32_t>(type));
        c.diameter.push_back(diameter_si);
        c.density.push_back(density_si);
        for (int k = 0; k < 3; ++k) c.position.push_back(length_to_si(x[k], cgs));
      });
    } else if (name == "Velocities") {
      once(have_velocities);
      if (!have_atoms) {
        fail(path, l.number, "Velocities section before the Atoms section; expected Atoms first");
      }
      c.velocity.assign(3 * n, 0.0);
      c.omega.assign(3 * n, 0.0);
      std::vector<std::size_t> vel_line(n, 0);
      read_section("Velocities", n, atoms_origin,
                   [&](const DataLine& vl, const std::vector<std::string_view>& t) {
        if (t.size() != 7) {
          fail(path, vl.number, "Velocities line " + quote(vl.body) + " has " +
                                    std::to_string(t.size()) +
                                    " columns; expected 7 (id vx vy vz wx wy wz)");
        }
        const std::int64_t id = parse_int(path, vl.number, t[0], "atom id");
        const auto it = index_of.find(id);
        if (it == index_of.end()) {
          fail(path, vl.number, "Velocities line for unknown atom id " + std::to_string(id) +
                                    "; expected an id from the Atoms section");
        }
        const std::size_t i = it->second;
        if (vel_line[i] != 0) {
          fail(path, vl.number, "duplicate Velocities line for atom id " + std::to_string(id) +
                                    " (first on line " + std::to_string(vel_line[i]) +
                                    "); expected one per atom");
        }
        vel_line[i] = vl.number;
        static const char* const what[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
        for (int k = 0; k < 3; ++k) {
          c.velocity[3 * i + k] = length_to_si(parse_real(path, vl.number, t[1 + k], what[k]), cgs);
          // Angular velocity is rad/s in both systems.
          c.omega[3 * i + k] = parse_real(path, vl.number, t[4 + k], what[3 + k]);
        }
      });
    } else if (name == "Masses") {
      // atom_style sphere takes masses from diameter and density; read_data ignores them too.
      once(have_masses);
      read_section("Masses", static_cast<std::size_t>(*ntypes), "header: atom types",
                   [](const DataLine&, const std::vector<std::string_view>&) {});
    } else if (name == "Pair Coeffs") {
      once(have_pair);
      read_section("Pair Coeffs", static_cast<std::size_t>(*ntypes), "header: atom types",
                   [](const DataLine&, const std::vector<std::string_view>&) {});
    } else if (name == "PairIJ Coeffs") {
      once(have_pairij);
      const auto k = static_cast<std::size_t>(*ntypes);
      read_section("PairIJ Coeffs", k * (k + 1) / 2, "header: atom types",
                   [](const DataLine&, const std::vector<std::string_view>&) {});
    } else {
      fail(path, l.number, "section " + quote(name) +
                               "; expected Atoms, Velocities, Masses, Pair Coeffs or PairIJ "
                               "Coeffs (atom_style sphere)");
    }
  }
  if (!have_atoms && n > 0) {
    fail(path, raw.size(), "no Atoms section; expected one (" + atoms_origin + ")");
  }
  if (!have_velocities) {
    c.velocity.assign(3 * n, 0.0);
    c.omega.assign(3 * n, 0.0);
  }
  return c;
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
  static const char* const bound_names[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
  for (int k = 0; k < 3; ++k) {
    put(s, length_from_si(c.lo[k], cgs));
    put(s, length_from_si(c.hi[k], cgs));
    s += ' ';
    s += bound_names[k];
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

// ---------------------------------------------------------------------------------------
// Extended XYZ.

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

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& ch : out) {
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  }
  return out;
}

// The comment line as key -> value, keys lower-cased (ASE and OVITO treat Lattice and
// Properties case-insensitively). Values may be "quoted" with backslash escapes; a bare key
// is a flag with value "T", as in the extxyz specification.
std::map<std::string, std::string> parse_comment_line(const std::string& path,
                                                      std::string_view s) {
  std::map<std::string, std::string> kv;
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !is_space(s[j]) && s[j] != '=') ++j;
    std::string key = lower(s.substr(i, j - i));
    while (j < s.size() && is_space(s[j])) ++j;
    if (j >= s.size() || s[j] != '=') {
      kv.insert_or_assign(std::move(key), std::string(1, 'T'));
      i = j;
      continue;
    }
    ++j;
    while (j < s.size() && is_space(s[j])) ++j;
    std::string value;
    if (j < s.size() && (s[j] == '"' || s[j] == '{')) {
      const char close = s[j] == '"' ? '"' : '}';
      ++j;
      bool closed = false;
      while (j < s.size()) {
        if (s[j] == '\\' && j + 1 < s.size()) {
          value += s[j + 1];
          j += 2;
          continue;
        }
        if (s[j] == close) {
          closed = true;
          ++j;
          break;
        }
        value += s[j++];
      }
      if (!closed) {
        fail(path, 2, "value of key " + quote(key) + " opens a quote that never closes; "
                      "expected a closing " + std::string(1, close));
      }
    } else {
      std::size_t k = j;
      while (k < s.size() && !is_space(s[k])) ++k;
      value = std::string(s.substr(j, k - j));
      j = k;
    }
    kv[key] = value;
    i = j;
  }
  return kv;
}

std::vector<double> parse_reals(const std::string& path, std::size_t line, const std::string& v,
                                std::size_t count, const std::string& key) {
  const auto tok = split_ws(v);
  if (tok.size() != count) {
    fail(path, line, key + "=\"" + v + "\" has " + std::to_string(tok.size()) +
                         " numbers; expected " + std::to_string(count));
  }
  std::vector<double> out;
  for (auto t : tok) out.push_back(parse_real(path, line, t, key));
  return out;
}

// Most columns an atom line of Properties may have (a million: far beyond any real file).
constexpr std::size_t k_max_columns = 1000000;

struct Column {
  std::string name;
  char type;        // S, R, I or L
  std::size_t width;
  std::size_t first;  // index of its first token on an atom line
};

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

std::string escape_quoted(const std::string& s) {
  std::string out;
  for (char ch : one_line(s)) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

}  // namespace

StartConfig read_extxyz(const std::string& path) {
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) fail(path, 1, "empty file; expected the atom count on line 1");
  const auto count_tok = split_ws(lines[0]);
  std::optional<std::int64_t> count;
  if (count_tok.size() == 1) count = to_int64(count_tok[0]);
  if (!count || *count < 0) {
    fail(path, 1, "found " + quote(trim(lines[0])) + "; expected the atom count (an integer >= 0)");
  }
  const auto n = static_cast<std::size_t>(*count);
  if (lines.size() < 2) fail(path, 2, "file ends after line 1; expected the comment line");
  const auto kv = parse_comment_line(path, lines[1]);
  auto get = [&](const char* key) -> const std::string* {
    const auto it = kv.find(key);
    return it == kv.end() ? nullptr : &it->second;
  };

  bool cgs = false;
  if (const auto* u = get("units")) {
    if (*u == "cgs") {
      cgs = true;
    } else if (*u != "si") {
      fail(path, 2, "units=" + quote(*u) + "; expected 'si' or 'cgs'");
    }
  }

  StartConfig c;
  const auto* lattice = get("lattice");
  if (!lattice) {
    fail(path, 2, "no Lattice key; expected the box as Lattice=\"Lx 0 0 0 Ly 0 0 0 Lz\"");
  }
  const auto cell = parse_reals(path, 2, *lattice, 9, "Lattice");
  double origin[3] = {0.0, 0.0, 0.0};
  if (const auto* o = get("origin")) {
    const auto v = parse_reals(path, 2, *o, 3, "Origin");
    std::copy(v.begin(), v.end(), origin);
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (a != b && cell[3 * a + b] != 0.0) {
        fail(path, 2, "Lattice=\"" + *lattice +
                          "\" is not orthorhombic; expected zero off-diagonal entries");
      }
    }
    if (!(cell[4 * a] > 0.0)) {
      fail(path, 2, "Lattice=\"" + *lattice + "\" has edge " + std::to_string(a + 1) +
                        " of length " + fmt17(cell[4 * a]) + "; expected > 0");
    }
    // Box edges in file units first, then one conversion each, as for LAMMPS files.
    c.lo[a] = length_to_si(origin[a], cgs);
    c.hi[a] = length_to_si(origin[a] + cell[4 * a], cgs);
    // An edge lost in the rounding of a far origin (1e20 + 1) or one that overflows it.
    if (!std::isfinite(c.hi[a]) || !(c.lo[a] < c.hi[a])) {
      fail(path, 2, "Origin=\"" + (get("origin") ? *get("origin") : std::string("0 0 0")) + "\" and Lattice edge " +
                        std::to_string(a + 1) + " " + fmt17(cell[4 * a]) + " give the box bounds " +
                        fmt17(c.lo[a]) + " " + fmt17(c.hi[a]) + "; expected finite bounds with lo < hi");
    }
  }

  // Properties=name:type:width:...; the extxyz default is species:S:1:pos:R:3.
  const std::string props = get("properties") ? *get("properties") : "species:S:1:pos:R:3";
  std::vector<Column> cols;
  {
    std::vector<std::string> parts;
    std::stringstream ss(props);
    std::string part;
    while (std::getline(ss, part, ':')) parts.push_back(part);
    if (parts.empty() || parts.size() % 3 != 0) {
      fail(path, 2, "Properties=" + props + " is not a list of name:type:columns triples");
    }
    std::size_t first = 0;
    for (std::size_t k = 0; k < parts.size(); k += 3) {
      const auto w = to_int64(parts[k + 2]);
      const bool known_type =
          parts[k + 1].size() == 1 && std::string_view("SRIL").find(parts[k + 1][0]) !=
                                          std::string_view::npos;
      if (!known_type || !w || *w < 1) {
        fail(path, 2, "Properties entry " + parts[k] + ":" + parts[k + 1] + ":" + parts[k + 2] +
                          "; expected name:T:n with T one of S, R, I, L and n >= 1");
      }
      // No atom line can hold that many tokens; the bound also keeps the sum of the widths
      // from wrapping around (which made column indices point past the line).
      if (static_cast<std::uint64_t>(*w) > k_max_columns - first) {
        fail(path, 2, "Properties=" + props + " declares more than " + std::to_string(k_max_columns) +
                          " columns; expected a width an atom line can hold");
      }
      cols.push_back({parts[k], parts[k + 1][0], static_cast<std::size_t>(*w), first});
      first += static_cast<std::size_t>(*w);
    }
  }
  const std::size_t width = cols.back().first + cols.back().width;
  auto find_col = [&](const std::string& name, const std::string& types,
                      std::size_t w) -> const Column* {
    for (const auto& col : cols) {
      if (col.name != name) continue;
      if (types.find(col.type) == std::string::npos || col.width != w) {
        fail(path, 2, "Properties column " + col.name + ":" + col.type + ":" +
                          std::to_string(col.width) + "; expected " + name + ":" +
                          types.substr(0, 1) + ":" + std::to_string(w));
      }
      return &col;
    }
    return nullptr;
  };
  const Column* pos_col = find_col("pos", "R", 3);
  const Column* radius_col = find_col("radius", "R", 1);
  const Column* diameter_col = find_col("diameter", "R", 1);
  const Column* type_col = find_col("type", "IS", 1);
  const Column* species_col = find_col("species", "SI", 1);
  const Column* id_col = find_col("id", "I", 1);
  const Column* velo_col = find_col("velo", "R", 3);
  const Column* omega_col = find_col("omega", "R", 3);
  const Column* density_col = find_col("density", "R", 1);
  const Column* mass_col = find_col("mass", "R", 1);
  if (!pos_col) fail(path, 2, "Properties=" + props + " has no pos column; expected pos:R:3");
  if (!radius_col && !diameter_col) {
    fail(path, 2, "Properties=" + props + " has neither radius:R:1 nor diameter:R:1; expected one");
  }
  // An integer column wins (rule 1); a string column goes through the species rules.
  const Column* int_type_col = nullptr;
  const Column* name_col = nullptr;
  for (const Column* col : {type_col, species_col}) {
    if (col && col->type == 'I' && !int_type_col) int_type_col = col;
  }
  if (!int_type_col) name_col = species_col ? species_col : type_col;
  if (!int_type_col && !name_col) {
    fail(path, 2, "Properties=" + props + " has no species:S:1 or type:I:1 column; expected one");
  }

  if (lines.size() < 2 + n) {
    fail(path, lines.size() + 1, "file ends after " + std::to_string(lines.size() - 2) +
                                     " atom lines; expected " + std::to_string(n) +
                                     " (count on line 1)");
  }
  c.id.resize(n);
  c.type.resize(n);
  c.diameter.resize(n);
  c.density.assign(n, 0.0);
  c.position.resize(3 * n);
  c.velocity.assign(3 * n, 0.0);
  c.omega.assign(3 * n, 0.0);
  std::vector<std::string> names(name_col ? n : 0);
  std::unordered_map<std::int64_t, std::size_t> line_of_id;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t ln = i + 3;
    const auto t = split_ws(lines[i + 2]);
    if (t.size() != width) {
      fail(path, ln, "atom line has " + std::to_string(t.size()) + " columns; expected " +
                         std::to_string(width) + " from Properties=" + props);
    }
    auto real = [&](const Column* col, std::size_t k) {
      return parse_real(path, ln, t[col->first + k], col->name);
    };
    for (int k = 0; k < 3; ++k) c.position[3 * i + k] = length_to_si(real(pos_col, k), cgs);
    const double size = radius_col ? real(radius_col, 0) : real(diameter_col, 0);
    if (!(size > 0.0)) {
      fail(path, ln, (radius_col ? "radius " : "diameter ") + fmt17(size) + "; expected > 0");
    }
    // Doubling is exact, so radius files round-trip bit for bit.
    c.diameter[i] = length_to_si(radius_col ? 2.0 * size : size, cgs);
    if (!std::isfinite(c.diameter[i]) || !(c.diameter[i] > 0.0)) {
      fail(path, ln, (radius_col ? "radius " : "diameter ") + fmt17(size) +
                         " leaves the range of doubles as a diameter in SI units; expected a "
                         "finite diameter > 0 after conversion");
    }
    if (id_col) {
      c.id[i] = parse_int(path, ln, t[id_col->first], "id");
      const auto [it, fresh] = line_of_id.emplace(c.id[i], ln);
      if (!fresh) {
        fail(path, ln, "duplicate id " + std::to_string(c.id[i]) + " (first on line " +
                           std::to_string(it->second) + "); expected unique ids");
      }
    } else {
      c.id[i] = static_cast<std::int64_t>(i + 1);
    }
    if (int_type_col) {
      const std::int64_t ty = parse_int(path, ln, t[int_type_col->first], int_type_col->name);
      if (ty < 1 || ty > std::numeric_limits<std::int32_t>::max()) {
        fail(path, ln, int_type_col->name + " " + std::to_string(ty) + "; expected >= 1");
      }
      c.type[i] = static_cast<std::int32_t>(ty);
    } else {
      names[i] = std::string(t[name_col->first]);
    }
    if (velo_col) {
      for (int k = 0; k < 3; ++k) c.velocity[3 * i + k] = length_to_si(real(velo_col, k), cgs);
    }
    if (omega_col) {
      for (int k = 0; k < 3; ++k) c.omega[3 * i + k] = real(omega_col, k);
    }
    if (density_col) {
      const double rho = real(density_col, 0);
      if (!(rho > 0.0)) fail(path, ln, "density " + fmt17(rho) + "; expected > 0");
      c.density[i] = density_to_si(rho, cgs);
    } else if (mass_col) {
      const double m = real(mass_col, 0);
      if (!(m > 0.0)) fail(path, ln, "mass " + fmt17(m) + "; expected > 0");
      const double d = c.diameter[i];
      c.density[i] = mass_to_si(m, cgs) / (std::numbers::pi / 6.0 * d * d * d);
    }
    if (!std::isfinite(c.density[i]) || ((density_col || mass_col) && !(c.density[i] > 0.0))) {
      fail(path, ln, std::string(density_col ? "density " : "mass ") +
                         std::string(t[(density_col ? density_col : mass_col)->first]) +
                         " gives the density " + fmt17(c.density[i]) +
                         " kg/m^3 in SI units; expected a finite density > 0");
    }
  }
  // What follows the frame must be nothing or the next frame's count: anything else means
  // line 1 undercounts the atoms.
  for (std::size_t k = 2 + n; k < lines.size(); ++k) {
    const auto t = split_ws(lines[k]);
    if (t.empty()) continue;
    if (t.size() == 1 && to_int64(t[0])) break;
    fail(path, k + 1, "more lines than the " + std::to_string(n) +
                          " atoms declared on line 1: found " + quote(trim(lines[k])) +
                          "; expected end of file or the next frame's atom count");
  }

  if (name_col) {
    std::map<std::string, std::int32_t> table;
    if (const auto* st = get("species_types")) {  // rule 2
      for (auto entry : split_ws(*st)) {
        const auto colon = entry.rfind(':');
        std::optional<std::int64_t> ty;
        if (colon != std::string_view::npos) ty = to_int64(entry.substr(colon + 1));
        if (!ty || *ty < 1 || *ty > std::numeric_limits<std::int32_t>::max()) {
          fail(path, 2, "species_types entry " + quote(entry) + "; expected name:type, type >= 1");
        }
        table[std::string(entry.substr(0, colon))] = static_cast<std::int32_t>(*ty);
      }
      for (std::size_t i = 0; i < n; ++i) {
        const auto it = table.find(names[i]);
        if (it == table.end()) {
          fail(path, i + 3, "species " + quote(names[i]) +
                                " is not in species_types on line 2; expected one of its names");
        }
        c.type[i] = it->second;
      }
    } else {
      const bool all_numeric = std::all_of(names.begin(), names.end(), [](const std::string& s) {
        const auto v = to_int64(s);
        return v && *v >= 1 && *v <= std::numeric_limits<std::int32_t>::max();
      });
      std::int32_t next = 1;
      for (std::size_t i = 0; i < n; ++i) {
        if (all_numeric) {  // rule 3
          c.type[i] = static_cast<std::int32_t>(*to_int64(names[i]));
        } else {  // rule 4
          const auto [it, fresh] = table.emplace(names[i], next);
          if (fresh) ++next;
          c.type[i] = it->second;
        }
      }
    }
  }
  return c;
}

void write_extxyz(const std::string& path, const StartConfig& c, const std::string& comment) {
  check_config(c, path);
  const std::size_t n = c.size();
  std::vector<bool> used(k_max_element + 1, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (c.type[i] > k_max_element) {
      throw std::invalid_argument("cannot write '" + path + "': type " +
                                  std::to_string(c.type[i]) + " of particle " +
                                  std::to_string(i) + " has no element symbol; expected 1.." +
                                  std::to_string(k_max_element));
    }
    used[c.type[i]] = true;
  }
  std::string species_types;
  for (int t = 1; t <= k_max_element; ++t) {
    if (!used[t]) continue;
    if (!species_types.empty()) species_types += ' ';
    species_types += std::string(k_elements[t]) + ":" + std::to_string(t);
  }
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
