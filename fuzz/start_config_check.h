// fuzz/start_config_check.h -- what every accepted start file must give (simulator/start/start_file.h):
// consistent array sizes and finite SI values, so that a packing the reader accepts cannot
// put infinities or NaN into a run. A violation aborts, which libFuzzer reports with the input.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "simulator/start/start_file.h"

namespace fuzz {

[[noreturn]] inline void violated(const char* format, const char* what) {
  std::fprintf(stderr, "accepted start file breaks the reader's contract: %s (%s)\n", what, format);
  std::abort();
}

inline void check_start_config(const sim::StartConfig& c, const char* format, bool density_known) {
  const std::size_t n = c.size();
  if (c.type.size() != n || c.diameter.size() != n || c.density.size() != n || c.position.size() != 3 * n ||
      c.velocity.size() != 3 * n || c.omega.size() != 3 * n)
    violated(format, "array sizes differ from the atom count");
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(c.lo[k]) || !std::isfinite(c.hi[k]) || !(c.lo[k] < c.hi[k]))
      violated(format, "box bounds not finite with lo < hi");
  for (std::size_t i = 0; i < n; ++i) {
    if (c.type[i] < 1) violated(format, "type < 1");
    if (!std::isfinite(c.diameter[i]) || !(c.diameter[i] > 0)) violated(format, "diameter not finite and > 0");
    if (!std::isfinite(c.density[i]) || (density_known ? !(c.density[i] > 0) : !(c.density[i] >= 0)))
      violated(format, "density not finite and > 0 (extxyz: >= 0)");
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(c.position[3 * i + k]) || !std::isfinite(c.velocity[3 * i + k]) ||
          !std::isfinite(c.omega[3 * i + k]))
        violated(format, "position, velocity or omega not finite");
  }
}

}  // namespace fuzz
