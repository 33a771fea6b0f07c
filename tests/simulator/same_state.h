// tests/simulator/same_state.h -- two checkpoints of the same run, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include "formats/checkpoint.h"

// Step, strain, every sphere's state and force, the contact histories and the audit's
// accumulators must be identical (EXPECT_EQ on the arrays, no tolerance).
inline void expect_same_state(const formats::CheckpointData& a, const formats::CheckpointData& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(a.strain, b.strain);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.velocity, b.velocity);
  EXPECT_EQ(a.spin, b.spin);
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.torque, b.torque);
  EXPECT_EQ(a.hist_i, b.hist_i);
  EXPECT_EQ(a.hist_j, b.hist_j);
  EXPECT_EQ(a.hist_xi, b.hist_xi);
  EXPECT_EQ(a.accumulators, b.accumulators);
}
