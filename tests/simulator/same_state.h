// tests/simulator/same_state.h -- two checkpoints, or two records, of the same run, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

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

// Every contact field of two row sets equal, bit for bit (each named in a failure with what).
inline void expect_same_rows(const formats::ContactRows& a, const formats::ContactRows& b, const std::string& what) {
  formats::for_each_contact_field(a, b, [&](formats::RecordDataset, const char* name, const auto& x, const auto& y) {
    EXPECT_EQ(x, y) << what << ": " << name;
  });
}

// Two records of the same run written with other output settings: the same header (but for
// the parameters and config_text lines of the keys in `differ`, "section.key", and the run
// identity run.run_id, which is every run's own), the same sample rows and the same
// snapshots, bit for bit.
inline void expect_same_record(const std::string& path_a, const std::string& path_b,
                               const std::vector<std::string>& differ) {
  expect_same_series(path_a, path_b);
  formats::RecordReader ra(path_a), rb(path_b);
  const formats::RecordHeader &ha = ra.header(), &hb = rb.header();
  EXPECT_EQ(ha.id, hb.id);
  EXPECT_EQ(ha.type, hb.type);
  EXPECT_EQ(ha.radius, hb.radius);
  EXPECT_EQ(ha.n_mobile, hb.n_mobile);
  EXPECT_EQ(ha.box_x, hb.box_x);
  EXPECT_EQ(ha.box_y, hb.box_y);
  auto kept = [&](const formats::RecordHeader& h) {
    std::vector<std::string> out;
    for (const auto& p : h.parameters)
      if (std::find(differ.begin(), differ.end(), p.section + "." + p.key) == differ.end() &&
          p.section + "." + p.key != "run.run_id")
        out.push_back(p.section + "." + p.key + " = " + p.value + " [" + p.unit + "]");
    std::istringstream in(h.config_text);
    std::string section;
    for (std::string line; std::getline(in, line);) {
      if (!line.empty() && line.front() == '[') section = line.substr(1, line.find(']') - 1);
      const std::string key = section + "." + line.substr(0, line.find(" = "));
      if (std::find(differ.begin(), differ.end(), key) == differ.end()) out.push_back("config: " + line);
    }
    return out;
  };
  EXPECT_EQ(kept(ha), kept(hb));
  EXPECT_EQ(ra.sample_stage(), rb.sample_stage());
  ASSERT_EQ(ra.snapshot_steps(), rb.snapshot_steps());
  for (std::size_t k = 0; k < ra.n_snapshots(); ++k) {
    const formats::Snapshot x = ra.snapshot(k), y = rb.snapshot(k);
    EXPECT_EQ(x.time, y.time) << "snapshot " << k;
    EXPECT_EQ(x.strain, y.strain) << "snapshot " << k;
    EXPECT_EQ(x.window, y.window) << "snapshot " << k;
    EXPECT_TRUE(x.position == y.position && x.velocity == y.velocity && x.spin == y.spin) << "snapshot " << k;
    expect_same_rows(x, y, "snapshot " + std::to_string(k));
  }
}
