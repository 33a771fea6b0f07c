// simulator/protocol/rng.h -- the seeded random generator of the placement.
//
// std::mt19937_64 (its sequence is fixed by the C++ standard) with uniform doubles made from
// its raw 64-bit output, (u >> 11) 2^-53 in [0, 1), so placement is the same on every
// platform and compiler. The state is saved as text in checkpoints.
#pragma once

#include <random>
#include <sstream>
#include <string>

namespace sim {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : m_engine(seed) {}
  double uniform() { return static_cast<double>(m_engine() >> 11) * 0x1.0p-53; }
  std::string state() const {
    std::ostringstream s;
    s << m_engine;
    return s.str();
  }
  void set_state(const std::string& text) {
    std::istringstream s(text);
    s >> m_engine;
    if (!s) throw std::runtime_error("random generator state in the checkpoint is unreadable");
  }

 private:
  std::mt19937_64 m_engine;
};

}  // namespace sim
