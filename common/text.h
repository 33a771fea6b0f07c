// common/text.h -- the shortest text that reads back as the same double.
//
// std::to_chars without a precision writes it: 0.006 rather than 0.0060000000000000001, and
// still exact. Both tools store numbers as text this way (record parameters, catalogs, resolved
// configurations) and print them in messages, so that a printed value can be passed back.
#pragma once

#include <charconv>
#include <string>

namespace common {

inline std::string exact_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace common
