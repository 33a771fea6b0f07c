// simulator/config/ini.h -- INI text as shearsim reads it: Boost.Program_options' syntax, read
// line by line so that every refusal names its source and line.
#pragma once

#include <exception>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace sim {

// One key = value line of an INI text, its key prefixed by the section, and its line number.
struct IniEntry {
  std::string key, value;
  int line;
};

// [section] lines prefix the keys after them with "section.", '#' starts a comment, blanks
// around keys and values are dropped, a leading UTF-8 byte-order mark is skipped; a line of
// another form and a key given twice are refused (std::invalid_argument naming source and line).
std::vector<IniEntry> read_ini(const std::string& text, const std::string& source);
// Stores the entries into vm one by one, so that a refusal names its line; keys already in vm
// (command-line overrides, stored first) keep their values, as with Boost's own parser. An
// unknown key is refused with a hint when it is a known key without its section.
void store_ini(const std::vector<IniEntry>& entries, const boost::program_options::options_description& desc,
               boost::program_options::variables_map& vm, const std::string& source);
// The message of a Boost.Program_options error, safe from its placeholder loop (a value or key
// holding "%value%" made Boost's what() run forever).
std::string po_message(const std::exception& e);
// The text of a --config file; refuses (naming --config and the path) one that cannot be
// opened or read, or is a directory.
std::string read_config_file(const std::string& path);

}  // namespace sim
