// simulator/contact/params.h -- the contact options of a scene (the [contact] section), as the
// laws in contact/scenes.h read them. Units SI.
#pragma once

#include <string>

namespace sim {

struct ContactParams {
  std::string model = "sh";  // the model name of a law in contact/scenes.h
  double k_n = 1.5e6;        // Pa
  double k_t = 1.5e6;        // Pa
  double tau = 1e-3;         // s
  double mu0 = 1.0;          // CH: mu0; SH: mu(0)
  double v_c = 0;            // m/s, laws with uses_v_c (SH)
  double alpha = 1.0;        // SH only
  bool limit_damping = false;
};

}  // namespace sim
