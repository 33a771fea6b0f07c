// fuzz/fuzz_ini.cpp -- the INI parser and option validation (simulator/config/config.h).
//
// Input: an INI text, optionally followed by a line "--" and one command-line override
// (section.key=value) per line, as shearsim --resume passes them. parse_ini_text must either
// return a validated Config or refuse with std::invalid_argument; any other exception
// escapes and is reported. An accepted configuration must also re-run exactly: its resolved
// INI (what records and checkpoints store) parses again to the same resolved INI.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "simulator/config/config.h"

namespace {

void split_input(const std::string& in, std::string& ini, std::vector<std::string>& overrides) {
  const std::string sep = "\n--\n";
  const auto at = in.find(sep);
  ini = in.substr(0, at);
  if (at == std::string::npos) return;
  std::size_t b = at + sep.size();
  while (b <= in.size()) {
    std::size_t e = in.find('\n', b);
    if (e == std::string::npos) e = in.size();
    if (e > b) overrides.push_back(in.substr(b, e - b));
    b = e + 1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string ini;
  std::vector<std::string> overrides;
  split_input(std::string(reinterpret_cast<const char*>(data), size), ini, overrides);
  std::string resolved;
  try {
    sim::parse_ini_text(ini, overrides, &resolved);
  } catch (const std::invalid_argument&) {
    return 0;  // a clean refusal
  }
  std::string again;
  try {
    sim::parse_ini_text(resolved, {}, &again);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "accepted, but its resolved INI is refused: %s\n--- resolved:\n%s", e.what(),
                 resolved.c_str());
    std::abort();
  }
  if (again != resolved) {
    std::fprintf(stderr, "resolved INI does not re-run exactly\n--- first:\n%s--- again:\n%s", resolved.c_str(),
                 again.c_str());
    std::abort();
  }
  return 0;
}
