// quakes/analysis/params.h -- how an analysis's parameters are declared once.
//
// Each parameter struct (IncrementParams, DetectParams, ...) names its section in kSection
// and lists its fields in one static function, fields(self, f), which calls
// f(key, field, unit, description) per field in the stored order. From that one list come the
// stored entries (CSV headers, JSON "parameters", catalog attributes: param_entries) and the
// command-line options of quakes (quakes/app/options.cpp), so the option name, the stored key
// and the description cannot drift apart.
#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "quakes/analysis/errors.h"

namespace quakes {

// One stored parameter or derived number: printed in CSV headers, JSON "parameters"
// objects and the catalog's /parameters/<section> attributes.
struct ParamEntry {
  std::string section;
  std::string key;
  std::string value;  // textual, doubles as exact_text
  std::string unit;   // "1" dimensionless, "" text
  std::string description;
};

// The stored text of a parameter value: exact_text for doubles, decimal integers,
// true/false, strings as they are, lists comma-separated.
inline std::string param_text(double v) { return exact_text(v); }
inline std::string param_text(bool v) { return v ? "true" : "false"; }
inline std::string param_text(const std::string& v) { return v; }
template <class T>
  requires(std::is_integral_v<T> && !std::is_same_v<T, bool>)
std::string param_text(T v) {
  return std::to_string(v);
}
inline std::string param_text(const std::vector<double>& v) {
  std::string s;
  for (double t : v) {
    if (!s.empty()) s += ',';
    s += exact_text(t);
  }
  return s;
}

template <class Params>
std::vector<ParamEntry> param_entries(const Params& p) {
  std::vector<ParamEntry> e;
  Params::fields(p, [&](const char* key, const auto& field, const char* unit, const char* description) {
    e.push_back({Params::kSection, key, param_text(field), unit, description});
  });
  return e;
}


}  // namespace quakes
