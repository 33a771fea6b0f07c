// Internal to the start-file readers and writers (lammps_data.cpp, extxyz.cpp): line and token
// splitting, strict number parsing, the one error path of each kind, number formatting and
// unit conversion. Not part of the public API in start_file.h.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "simulator/start/start_file.h"

namespace sim::start_detail {

using Tokens = std::vector<std::string_view>;

// Throws StartFileError "path:line: what": every refusal of a malformed input goes here.
[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what);

// Throws std::invalid_argument "cannot write 'path': what": every refusal of a writer.
[[noreturn]] void fail_write(const std::string& path, const std::string& what);

// The file's lines, without a trailing CR; StartFileError if it cannot be read.
std::vector<std::string> read_lines(const std::string& path);

bool is_space(char c);
std::string_view trim(std::string_view s);
Tokens split_ws(std::string_view s);
std::string quote(std::string_view s);  // 's'

// The whole token as a number (an optional leading '+'), or nothing.
std::optional<double> to_double(std::string_view t);
std::optional<std::int64_t> to_int64(std::string_view t);

// As to_double / to_int64, refusing (with `what` and the line) a token that is no finite number.
double parse_real(const std::string& path, std::size_t line, std::string_view tok,
                  const std::string& what);
std::int64_t parse_int(const std::string& path, std::size_t line, std::string_view tok,
                       const std::string& what);

// %.17g: enough digits that strtod gives back the same double.
std::string fmt17(double v);

// Appends " <v>" (%.17g) or " <i>": the writers' only way of producing numbers.
void put(std::string& s, double v);
void put(std::string& s, std::int64_t i);

// Conversions to SI are one correctly rounded operation each (x / 100, rho * 1000) so that a
// value given exactly in the file (e.g. 0.5 cm) becomes the double nearest to its exact SI
// value, the same double as the SI literal (0.005).
inline double length_to_si(double v, bool cgs) { return cgs ? v / 100.0 : v; }
inline double density_to_si(double v, bool cgs) { return cgs ? v * 1000.0 : v; }
inline double mass_to_si(double v, bool cgs) { return cgs ? v / 1000.0 : v; }
inline double length_from_si(double v, bool cgs) { return cgs ? v * 100.0 : v; }
inline double density_from_si(double v, bool cgs) { return cgs ? v / 1000.0 : v; }

// Checks the arrays of a configuration before writing it (fail_write on the first fault);
// writing garbage would only move the failure into the other program.
void check_config(const StartConfig& c, const std::string& path);

// Writes text to path (replacing it); StartFileError if that fails.
void write_file(const std::string& path, const std::string& text);

// s with line breaks turned into spaces.
std::string one_line(std::string s);

}  // namespace sim::start_detail
