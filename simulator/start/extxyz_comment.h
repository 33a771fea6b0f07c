// Internal to extxyz.cpp: the extended XYZ comment line (line 2), key=value pairs whose values
// may be quoted. Not part of the public API in start_file.h.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace sim::start_detail {

using KeyValues = std::map<std::string, std::string>;

// The comment line as key -> value, keys lower-cased (ASE and OVITO treat Lattice and
// Properties case-insensitively). Values may be "quoted" with backslash escapes; a bare key
// is a flag with value "T", as in the extxyz specification. A quote that never closes is
// refused (StartFileError naming path, line 2).
KeyValues parse_comment_line(const std::string& path, std::string_view s);

// The value v of `key` as exactly `count` finite reals, refused (naming path and line) otherwise.
std::vector<double> parse_reals(const std::string& path, std::size_t line, const std::string& v,
                                std::size_t count, const std::string& key);

// s on one line, with '"' and '\' escaped: what parse_comment_line reads back from "...".
std::string escape_quoted(const std::string& s);

}  // namespace sim::start_detail
