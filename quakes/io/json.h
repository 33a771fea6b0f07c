// quakes/io/json.h -- a minimal JSON writer (RFC 8259) for the toolkit's outputs.
//
// Doubles are written as the shortest text that reads back as the same double;
// NaN and infinities, which JSON cannot hold, are written as null. Keys keep insertion
// order, so the same results always give the same text.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace quakes {

class JsonWriter {
 public:
  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(const std::string& k);
  JsonWriter& value(double v);
  JsonWriter& value(std::int64_t v);
  JsonWriter& value(std::size_t v) { return value(static_cast<std::int64_t>(v)); }
  JsonWriter& value(int v) { return value(static_cast<std::int64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(const std::string& v);
  JsonWriter& value(const char* v) { return value(std::string(v)); }
  JsonWriter& null();
  template <class T>
  JsonWriter& field(const std::string& k, const T& v) {
    key(k);
    return value(v);
  }
  JsonWriter& array(const std::vector<double>& v);

  const std::string& str() const { return m_out; }

 private:
  void separate();
  std::string m_out;
  std::vector<bool> m_first;  // per open container: no element written yet
  bool m_after_key = false;
};

std::string json_escape(const std::string& s);

}  // namespace quakes
