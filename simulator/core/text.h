// simulator/core/text.h -- numbers in messages: short (6 significant digits) or exact (17).
#pragma once

#include <charconv>
#include <sstream>
#include <string>

namespace sim {

inline std::string num(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// The shortest text that reads back as the same double.
inline std::string exact(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace sim
