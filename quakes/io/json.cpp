#include "quakes/io/json.h"

#include "quakes/analysis/errors.h"

#include <charconv>
#include <cmath>

namespace quakes {
namespace {

void write(const Json& v, std::string& out);

void write_double(double x, std::string& out) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  out += exact_text(x);
}

// A string, integer, boolean or null as nlohmann writes it.
void write_scalar(const Json& v, std::string& out) { out += v.dump(-1, ' ', false, Json::error_handler_t::replace); }

void write_object(const Json& v, std::string& out) {
  out += '{';
  bool first = true;
  for (const auto& [key, value] : v.items()) {
    if (!first) out += ',';
    first = false;
    write_scalar(Json(key), out);
    out += ':';
    write(value, out);
  }
  out += '}';
}

void write_array(const Json& v, std::string& out) {
  out += '[';
  bool first = true;
  for (const Json& value : v) {
    if (!first) out += ',';
    first = false;
    write(value, out);
  }
  out += ']';
}

void write(const Json& v, std::string& out) {
  if (v.is_object()) write_object(v, out);
  else if (v.is_array()) write_array(v, out);
  else if (v.is_number_float()) write_double(v.get<double>(), out);
  else write_scalar(v, out);
}

}  // namespace

std::string json_text(const Json& v) {
  std::string out;
  write(v, out);
  return out;
}

}  // namespace quakes
