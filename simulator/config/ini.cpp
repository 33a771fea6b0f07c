// simulator/config/ini.cpp -- see ini.h.
#include "simulator/config/ini.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "common/po_message.h"

namespace po = boost::program_options;

namespace sim {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

}  // namespace

std::string po_message(const std::exception& e) { return common::po_message(e); }

std::vector<IniEntry> read_ini(const std::string& text, const std::string& source) {
  std::vector<IniEntry> out;
  std::map<std::string, int> first_line;
  std::istringstream in(text.rfind("\xEF\xBB\xBF", 0) == 0 ? text.substr(3) : text);
  std::string raw, section;
  for (int n = 1; std::getline(in, raw); ++n) {
    const std::string where = source + " line " + std::to_string(n) + ": ";
    std::string s = raw;
    if (const auto h = s.find('#'); h != std::string::npos) s.erase(h);
    s = trim(s);
    if (s.empty()) continue;
    if (s.front() == '[') {
      if (s.back() != ']' || s.size() < 3)
        throw std::invalid_argument(where + "'" + s + "' is not a [section] line");
      section = trim(s.substr(1, s.size() - 2)) + ".";
      continue;
    }
    const auto eq = s.find('=');
    if (eq == std::string::npos || trim(s.substr(0, eq)).empty())
      throw std::invalid_argument(where + "'" + s + "' is neither key = value, a [section] nor a # comment");
    IniEntry e{section + trim(s.substr(0, eq)), trim(s.substr(eq + 1)), n};
    if (const auto it = first_line.find(e.key); it != first_line.end())
      throw std::invalid_argument(where + e.key + " is given again (first on line " + std::to_string(it->second) + ")");
    first_line[e.key] = n;
    out.push_back(std::move(e));
  }
  return out;
}

void store_ini(const std::vector<IniEntry>& entries, const po::options_description& desc, po::variables_map& vm,
               const std::string& source) {
  for (const IniEntry& e : entries) {
    const std::string where = source + " line " + std::to_string(e.line) + ": ";
    if (!desc.find_nothrow(e.key, false)) {
      std::string hint;
      if (e.key.find('.') == std::string::npos)
        for (const auto& o : desc.options())
          if (const std::string& name = o->long_name(); name.size() > e.key.size() + 1 &&
              name.compare(name.size() - e.key.size() - 1, std::string::npos, "." + e.key) == 0)
            hint = " (did you mean " + name + ", under [" + name.substr(0, name.find('.')) + "]?)";
      throw std::invalid_argument(where + "unknown option '" + e.key + "'" + hint);
    }
    po::option o(e.key, {e.value});
    o.original_tokens = {e.key, e.value};
    po::parsed_options one(&desc);
    one.options.push_back(std::move(o));
    try {
      po::store(one, vm);
    } catch (const std::exception& x) {
      throw std::invalid_argument(where + po_message(x));
    }
  }
}

std::string read_config_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw std::invalid_argument("--config: '" + path + "' is a directory, not an INI file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("--config: cannot open '" + path + "': " + std::strerror(errno));
  // read with a limit: a scene is a few kB, and /dev/zero or a runaway pipe never ends
  constexpr std::size_t kMaxBytes = std::size_t{1} << 20;
  std::string text(kMaxBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw std::invalid_argument("--config: cannot read '" + path + "': " + std::strerror(errno));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxBytes)
    throw std::invalid_argument("--config: '" + path + "' is larger than 1 MiB, the most an INI scene may be");
  return text;
}

}  // namespace sim
