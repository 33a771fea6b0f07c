// simulator/config/option_table.h -- the one list of shearsim's options (internal to config/).
//
// Each entry names an option (section.key), the Config field it sets, its unit, its allowed
// range and its help text; --help, the INI reader, the resolved INI text and the record's
// /parameters all walk this list. Defaults are the values already in Config. The law names
// come from the law list (contact/scenes.h).
#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "simulator/config/config.h"

namespace sim {

using Target = std::variant<double*, std::int64_t*, std::int32_t*, std::string*, bool*>;

struct OptionSpec {
  const char* name;   // section.key
  Target target;
  const char* unit;
  const char* range;
  const char* help;
};

// Every option, bound to the fields of c.
std::vector<OptionSpec> option_table(Config& c);

}  // namespace sim
