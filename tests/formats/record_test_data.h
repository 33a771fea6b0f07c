// tests/formats/record_test_data.h -- the synthetic record the formats tests write: a header
// of 7 spheres and sample rows and snapshots that are functions of the step only.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "formats/record.h"

namespace formatstest::data {

using namespace formats;

constexpr std::size_t kN = 7;  // 5 mobile spheres, 1 per wall

inline RecordHeader make_header() {
  RecordHeader h;
  h.creator_version = "0.1.0+test";
  h.config_text = "[scene]\nphi = 0.671\n[contact]\nfriction = stribeck\n";
  h.parameters = {{"scene", "phi", "0.671", "1"},
                  {"scene", "box_x", "0.12", "m"},
                  {"contact", "friction", "stribeck", ""},
                  {"contact", "K_N", "1.5e6", "Pa"}};
  for (std::size_t k = 0; k < kN; ++k) {
    h.id.push_back(static_cast<std::int64_t>(100 + k));
    h.type.push_back(k < 5 ? static_cast<std::int32_t>(1 + k % 2) : static_cast<std::int32_t>(k - 2));
    h.radius.push_back(0.0045 + 0.001 * static_cast<double>(k));
  }
  h.n_mobile = 5;
  h.box_x = 0.12;
  h.box_y = 0.08;
  return h;
}

// Deterministic data, a function of the step only, so a resumed run can replay it.
inline double obs_value(std::int64_t step, std::size_t k) { return std::sin(0.1 * step + k) * (k + 1) + 1e-3 * step; }

inline std::array<double, kObsCount> sample_row(std::int64_t step) {
  std::array<double, kObsCount> v{};
  for (std::size_t k = 0; k < kObsCount; ++k) v[k] = obs_value(step, k);
  return v;
}

inline Snapshot make_snapshot(std::int64_t step) {
  Snapshot s;
  s.step = step;
  s.time = 1e-5 * step;
  s.strain = 1e-4 * step;
  for (std::size_t k = 0; k < 3 * kN; ++k) {
    s.position.push_back(0.01 * k + 1e-6 * step);
    s.velocity.push_back(-0.5 * k + 1e-3 * step);
    s.spin.push_back(std::cos(k + step));
  }
  const std::size_t m = static_cast<std::size_t>(step / 10) % 4;  // 0, 1, 2, 3, 0, ... contacts
  for (std::size_t c = 0; c < m; ++c) {
    s.ci.push_back(static_cast<std::int64_t>(c));
    s.cj.push_back(static_cast<std::int64_t>(c + 1 + step % 3));
    s.delta.push_back(1e-5 * (c + 1) + 1e-9 * step);
    s.f_n.push_back(0.3 * (c + 1) - 1e-4 * step);
    s.e_n.push_back(1e-7 * (c + 1));
    s.sliding.push_back(static_cast<std::uint8_t>((c + step) % 2));
    for (int d = 0; d < 3; ++d) {
      s.f_t.push_back(0.01 * (c + d) + 1e-6 * step);
      s.xi.push_back(1e-6 * (c + d + 1) * (step % 2 ? 1 : -1));
    }
  }
  return s;
}

// One step of a synthetic run: a sample every step, a snapshot every 10 steps, stage 0
// below step 30, 1 above.
template <class Writer>  // RecordWriter or AsyncRecordWriter
void write_step(Writer& w, std::int64_t step) {
  const auto row = sample_row(step);
  w.append_sample(step, 1e-5 * step, row.data(), step < 30 ? 0 : 1);
  if (step % 10 == 0) w.append_snapshot(make_snapshot(step));
}

inline void expect_snapshot_eq(const Snapshot& a, const Snapshot& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_EQ(a.ci, b.ci);
  EXPECT_EQ(a.cj, b.cj);
  EXPECT_EQ(a.delta, b.delta);
  EXPECT_EQ(a.f_n, b.f_n);
  EXPECT_EQ(a.f_t, b.f_t);
  EXPECT_EQ(a.xi, b.xi);
  EXPECT_EQ(a.e_n, b.e_n);
  EXPECT_EQ(a.sliding, b.sliding);
}

}  // namespace formatstest::data
