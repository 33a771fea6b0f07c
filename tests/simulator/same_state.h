// tests/simulator/same_state.h -- two checkpoints, or two records, of the same run, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "formats/checkpoint.h"
#include "formats/record.h"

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

// Two records of the same run: the same sample rows, step for step and value for value, in
// every observable.
inline void expect_same_series(const std::string& path_a, const std::string& path_b) {
  formats::RecordReader ra(path_a), rb(path_b);
  ASSERT_EQ(ra.n_samples(), rb.n_samples());
  for (const auto& spec : formats::kObservables) {
    const auto sa = ra.observable(spec.name), sb = rb.observable(spec.name);
    EXPECT_EQ(sa.step, sb.step) << spec.name;
    EXPECT_EQ(sa.value, sb.value) << spec.name;
  }
}
