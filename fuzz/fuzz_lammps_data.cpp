// fuzz/fuzz_lammps_data.cpp -- read_lammps_data (simulator/start/start_file.h) in both unit systems.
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
  static const fuzz::RemoveAtExit cleanup{fuzz::temp_path(".data")};
  const std::string path = fuzz::write_temp(data, size, ".data");
  for (const sim::UnitSystem units : {sim::UnitSystem::si, sim::UnitSystem::cgs}) {
    try {
      const sim::StartConfig c = sim::read_lammps_data(path, units);
      fuzz::check_start_config(c, units == sim::UnitSystem::si ? "lammps si" : "lammps cgs", true);
    } catch (const std::runtime_error&) {
      // a clean refusal
    }
  }
  return 0;
}
