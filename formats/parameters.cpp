#include "formats/parameters.h"

#include <map>
#include <utility>

namespace formats {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string parameter_problem(const std::vector<Parameter>& parameters) {
  std::map<std::pair<std::string, std::string>, int> seen;
  for (const auto& p : parameters) {
    if (p.section.empty() || p.section == "." || p.section == ".." || p.section.find('/') != std::string::npos)
      return "parameter section '" + p.section + "' is not a valid group name (non-empty, no '/')";
    if (p.key.empty() || p.key.find('/') != std::string::npos || ends_with(p.key, kUnitSuffix))
      return "parameter key '" + p.key + "' in [" + p.section + "] is not allowed (non-empty, no '/', not ending in '" +
             kUnitSuffix + "')";
    if (++seen[{p.section, p.key}] > 1) return "parameter [" + p.section + "] " + p.key + " given twice";
  }
  return "";
}

std::vector<Parameter> read_parameter_groups(const h5::Group& params) {
  std::vector<Parameter> out;
  for (const std::string& section : params.child_names()) {
    h5::Group g = params.open_group(section);
    for (const std::string& key : g.attribute_names()) {
      if (ends_with(key, kUnitSuffix)) continue;
      Parameter p;
      p.section = section;
      p.key = key;
      p.value = g.string_attr(key);
      const std::string unit_name = key + kUnitSuffix;
      p.unit = g.has_attribute(unit_name) ? g.string_attr(unit_name) : "";
      out.push_back(std::move(p));
    }
  }
  return out;
}

}  // namespace formats
