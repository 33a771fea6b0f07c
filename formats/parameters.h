// formats/parameters.h -- the /parameters/<section> attribute layout shared by records and
// catalogs (schema.h: attribute <key> holds the value, <key> + kUnitSuffix its unit).
#pragma once

#include <string>
#include <vector>

#include "formats/h5.h"
#include "formats/record.h"

namespace formats {

bool ends_with(const std::string& s, const std::string& suffix);

// "" if the list can be stored, else what is wrong with it (bad section or key name, a
// (section, key) given twice).
std::string parameter_problem(const std::vector<Parameter>& parameters);

// Every parameter below a /parameters group, sections and keys in creation order.
std::vector<Parameter> read_parameter_groups(const h5::Group& params);

}  // namespace formats
