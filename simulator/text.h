// simulator/text.h -- numbers in messages: short (6 significant digits) or exact (17).
#pragma once

#include <sstream>
#include <string>

namespace sim {

inline std::string num(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

inline std::string exact(double v) { return num(v, 17); }

}  // namespace sim
