// simulator/core/text.h -- numbers in messages: short (6 significant digits) or exact (17).
#pragma once

#include <sstream>
#include <string>

#include "common/text.h"

namespace sim {

inline std::string num(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

// The shortest text that reads back as the same double.
inline std::string exact(double v) { return common::exact_text(v); }

}  // namespace sim
