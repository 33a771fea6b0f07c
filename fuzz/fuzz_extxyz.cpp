// fuzz/fuzz_extxyz.cpp -- read_extxyz (simulator/start/start_file.h).
//
// The reader refuses malformed input with std::runtime_error; anything else that escapes, a
// sanitizer report, or an accepted file that breaks start_config_check.h is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz/start_config_check.h"
#include "fuzz/temp_file.h"
#include "simulator/start/start_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const fuzz::RemoveAtExit cleanup{fuzz::temp_path(".xyz")};
  const std::string path = fuzz::write_temp(data, size, ".xyz");
  try {
    const sim::StartConfig c = sim::read_extxyz(path);
    fuzz::check_start_config(c, "extxyz", false);  // density 0 = unknown (no density or mass column)
  } catch (const std::runtime_error&) {
    // a clean refusal
  }
  return 0;
}
