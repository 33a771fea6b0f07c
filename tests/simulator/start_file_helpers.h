// tests/simulator/start_file_helpers.h -- what test_lammps_data.cpp and test_extxyz.cpp share:
// a scratch folder per test, text files from lines, bitwise comparison of configurations, an
// awkward packing for round trips, and the check that a reader refuses an input.
#pragma once

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "simulator/start/start_file.h"

namespace startfile_test {

namespace fs = std::filesystem;
using sim::StartConfig;

// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    std::string templ = (fs::temp_directory_path() / "test_start_file_XXXXXX").string();
    if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
    m_path = templ;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  std::string file(const std::string& name) const { return (m_path / name).string(); }
  const fs::path& path() const { return m_path; }

 private:
  fs::path m_path;
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Bit equality: distinguishes -0 from 0 and would catch a last-bit difference that == hides
// nowhere else.
inline bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

inline void expect_same_bits(const std::vector<double>& a, const std::vector<double>& b, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(same_bits(a[i], b[i])) << what << "[" << i << "]: " << a[i] << " vs " << b[i];
  }
}

inline void expect_identical(const StartConfig& a, const StartConfig& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.type, b.type);
  expect_same_bits(a.diameter, b.diameter, "diameter");
  expect_same_bits(a.density, b.density, "density");
  expect_same_bits(a.position, b.position, "position");
  expect_same_bits(a.velocity, b.velocity, "velocity");
  expect_same_bits(a.omega, b.omega, "omega");
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(same_bits(a.lo[k], b.lo[k])) << "lo[" << k << "]";
    EXPECT_TRUE(same_bits(a.hi[k], b.hi[k])) << "hi[" << k << "]";
  }
}

// A packing with values that have no short decimal form, out-of-order ids, negative zero and
// a box that does not start at the origin: what a round trip must survive.
inline StartConfig awkward_config(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  StartConfig c;
  c.lo[0] = -0.0123456789012345;
  c.lo[1] = 0.1 / 3.0;
  c.lo[2] = -0.005;
  c.hi[0] = 0.12 + 1.0 / 7.0;
  c.hi[1] = 0.08 + 0.1 / 3.0;
  c.hi[2] = 0.13312;
  for (std::size_t i = 0; i < n; ++i) {
    c.id.push_back(static_cast<std::int64_t>((i * 7919) % n + 1));
    c.type.push_back(static_cast<std::int32_t>(1 + i % 4));
    c.diameter.push_back(0.01 * (0.9 + 0.2 * u(rng)));
    c.density.push_back(1e-3 / (std::numbers::pi / 6.0 * std::pow(c.diameter.back(), 3)));
    for (int k = 0; k < 3; ++k) {
      c.position.push_back(c.lo[k] + (c.hi[k] - c.lo[k]) * u(rng));
      c.velocity.push_back(1e-3 * (u(rng) - 0.5));
      c.omega.push_back(0.3 * (u(rng) - 0.5));
    }
  }
  c.velocity[1] = -0.0;
  c.omega[2] = 1e-300;
  return c;
}

// Expects f() to throw E with each of `parts` in its message; `accepted` is the failure
// message if it returns instead.
template <class E>
void expect_refusal(const std::function<void()>& f, const std::vector<std::string>& parts,
                    const std::string& accepted) {
  try {
    f();
    FAIL() << accepted;
  } catch (const E& e) {
    for (const auto& s : parts) EXPECT_THAT(e.what(), ::testing::HasSubstr(s));
  }
}

using EditLines = std::function<void(std::vector<std::string>&)>;

// One refused input: an edit of a good file and what the message must contain.
struct BadData {
  const char* name;
  EditLines edit;
  std::vector<std::string> expected;  // substrings of the message
};

// Edits that replace lines, or append to one; line numbers are 1-based, as in the messages.
inline EditLines set_lines(std::vector<std::pair<std::size_t, std::string>> lines) {
  return [lines](std::vector<std::string>& l) {
    for (const auto& [number, text] : lines) l.at(number - 1) = text;
  };
}
inline EditLines set_line(std::size_t number, std::string text) { return set_lines({{number, std::move(text)}}); }
inline EditLines append_to_line(std::size_t number, std::string text) {
  return [number, text](std::vector<std::string>& l) { l.at(number - 1) += text; };
}

// Writes `good` after bad.edit to a file called `name` in a fresh folder and expects read to
// refuse it with a std::runtime_error naming the file and every expected substring.
inline void expect_refused(const std::string& name, std::vector<std::string> good, const BadData& bad,
                           const std::function<void(const std::string&)>& read) {
  const TempDir dir;
  const std::string path = dir.file(name);
  bad.edit(good);
  write_text(path, join(good));
  std::vector<std::string> parts{path};
  parts.insert(parts.end(), bad.expected.begin(), bad.expected.end());
  expect_refusal<std::runtime_error>([&] { read(path); }, parts, "accepted:\n" + join(good));
}

inline std::string bad_data_name(const ::testing::TestParamInfo<BadData>& info) { return info.param.name; }

}  // namespace startfile_test
