// quakes/io/json.h -- the toolkit's JSON outputs: built as nlohmann::ordered_json, whose keys
// keep insertion order (so the same results always give the same text), and written on one
// line by json_text.
//
// json_text writes doubles as the shortest text that reads back as the same double
// (std::to_chars: 3, 1e-04, -0), the form of every number in the CSV outputs and the stored
// parameters; nlohmann's dump() would write 3.0, 0.0001 and -0.0. NaN and infinities, which
// JSON cannot hold, are written as null (as dump() does). Everything else (strings, their
// escapes, integers, booleans) is nlohmann's; bytes that are not UTF-8 are replaced by U+FFFD.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

namespace quakes {

using Json = nlohmann::ordered_json;

std::string json_text(const Json& v);

}  // namespace quakes
