// Text helpers shared by the LAMMPS data and extended XYZ readers and writers; see text_fields.h.
#include "simulator/start/text_fields.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>

namespace sim::start_detail {

void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw StartFileError(path + ":" + std::to_string(line) + ": " + what);
}

void fail_write(const std::string& path, const std::string& what) {
  throw std::invalid_argument("cannot write '" + path + "': " + what);
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw StartFileError("cannot open '" + path + "' for reading: " + std::strerror(errno));
  }
  // Read with limits: a start file of 10^6 spheres is about 100 MB with lines of a few hundred
  // bytes, and a device or pipe that never ends (/dev/zero) must be refused, not read until
  // memory runs out.
  constexpr std::size_t kMaxLine = std::size_t{1} << 20, kMaxBytes = std::size_t{1} << 30;
  std::vector<std::string> lines;
  std::string s;
  std::size_t total = 0;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    const std::size_t n = static_cast<std::size_t>(in.gcount());
    total += n;
    if (total > kMaxBytes) throw StartFileError("'" + path + "' is larger than 1 GiB, the most a start file may be");
    for (std::size_t k = 0; k < n; ++k) {
      if (buf[k] != '\n') {
        s.push_back(buf[k]);
        if (s.size() > kMaxLine)
          fail(path, lines.size() + 1, "line longer than 1 MiB (not a text start file?)");
        continue;
      }
      // Files from Windows tools end lines with CR LF; the CR is not part of any value.
      if (!s.empty() && s.back() == '\r') s.pop_back();
      lines.push_back(std::move(s));
      s.clear();
    }
  }
  if (in.bad()) throw StartFileError("error while reading '" + path + "'");
  if (!s.empty()) {
    if (s.back() == '\r') s.pop_back();
    lines.push_back(std::move(s));
  }
  return lines;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

Tokens split_ws(std::string_view s) {
  Tokens out;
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

namespace {

// Strict number parsing: the whole token must be the number, as LAMMPS's own
// utils::numeric insists; from_chars also accepts "inf"/"nan", which parse_real refuses.
template <class T>
std::optional<T> whole_number(std::string_view t) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  T v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> to_double(std::string_view t) { return whole_number<double>(t); }

std::optional<std::int64_t> to_int64(std::string_view t) { return whole_number<std::int64_t>(t); }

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

std::string fmt17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void put(std::string& s, double v) { s += ' ' + fmt17(v); }

void put(std::string& s, std::int64_t i) { s += ' ' + std::to_string(i); }

namespace {

void check_lengths(const StartConfig& c, const std::string& path) {
  const std::size_t n = c.id.size();
  auto check_len = [&](std::size_t got, std::size_t want, const char* name, bool may_be_empty) {
    if (got != want && !(may_be_empty && got == 0)) {
      fail_write(path, std::string(name) + " has " + std::to_string(got) + " entries; expected " +
                           std::to_string(want) + (may_be_empty ? " or none" : ""));
    }
  };
  check_len(c.type.size(), n, "type", false);
  check_len(c.diameter.size(), n, "diameter", false);
  check_len(c.density.size(), n, "density", false);
  check_len(c.position.size(), 3 * n, "position", false);
  check_len(c.velocity.size(), 3 * n, "velocity", true);
  check_len(c.omega.size(), 3 * n, "omega", true);
}

// Particle i, whose arrays check_lengths has found long enough.
void check_particle(const StartConfig& c, const std::string& path, std::size_t i,
                    std::unordered_map<std::int64_t, std::size_t>& seen) {
  const std::string at = " of particle " + std::to_string(i) + " (id " +
                         std::to_string(c.id[i]) + ")";
  if (c.id[i] <= 0) fail_write(path, "id" + at + " must be positive");
  if (!seen.emplace(c.id[i], i).second) fail_write(path, "duplicate id" + at);
  if (c.type[i] < 1) {
    fail_write(path, "type" + at + " must be >= 1 (got " + std::to_string(c.type[i]) + ")");
  }
  if (!std::isfinite(c.diameter[i]) || !(c.diameter[i] > 0.0)) {
    fail_write(path, "diameter" + at + " must be finite and > 0 (got " + fmt17(c.diameter[i]) + ")");
  }
  if (!std::isfinite(c.density[i]) || !(c.density[i] > 0.0)) {
    fail_write(path, "density" + at + " must be finite and > 0 (got " + fmt17(c.density[i]) + ")");
  }
  for (int k = 0; k < 3; ++k) {
    const double p = c.position[3 * i + k];
    const double v = c.velocity.empty() ? 0.0 : c.velocity[3 * i + k];
    const double w = c.omega.empty() ? 0.0 : c.omega[3 * i + k];
    if (!std::isfinite(p) || !std::isfinite(v) || !std::isfinite(w)) {
      fail_write(path, "non-finite position, velocity or omega" + at);
    }
  }
}

}  // namespace

void check_config(const StartConfig& c, const std::string& path) {
  check_lengths(c, path);
  for (int k = 0; k < 3; ++k) {
    if (!std::isfinite(c.lo[k]) || !std::isfinite(c.hi[k]) || !(c.lo[k] < c.hi[k])) {
      fail_write(path, "box bounds in dimension " + std::to_string(k) +
                           " must be finite with lo < hi (got " + fmt17(c.lo[k]) + " " +
                           fmt17(c.hi[k]) + ")");
    }
  }
  std::unordered_map<std::int64_t, std::size_t> seen;
  for (std::size_t i = 0; i < c.id.size(); ++i) check_particle(c, path, i, seen);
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

}  // namespace sim::start_detail
