// tests/quakes/test_util.h -- temporary directories, running the `quakes` binary, reading
// files, and a small JSON reader to check what the CLI prints.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/temp_dir.h"

namespace testutil {

namespace fs = std::filesystem;

// <tmp>/quakes-<suite>-<test>-<pid>
struct TempDir : testsupport::TempDir {
  TempDir() : testsupport::TempDir("quakes-") {}
};

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CommandResult {
  int rc = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs a shell command line, capturing stdout and stderr separately.
inline CommandResult run(const std::string& cmd, const TempDir& dir) {
  const std::string out = dir.file("cmd.stdout"), err = dir.file("cmd.stderr");
  const int status = std::system((cmd + " >" + out + " 2>" + err).c_str());
  CommandResult r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

// A refused command: exit code rc, one line on stderr containing part, nothing on stdout.
inline void expect_one_line_error(const CommandResult& r, int rc, const std::string& part) {
  EXPECT_EQ(r.rc, rc) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

// ---------------------------------------------------------------------------------------
// JSON (RFC 8259) into a tree; enough to check the toolkit's outputs.

struct Json {
  enum Kind { kNull, kBool, kNumber, kString, kArray, kObject } kind = kNull;
  bool b = false;
  double num = 0;
  std::string str;
  std::vector<Json> items;
  std::vector<std::pair<std::string, Json>> fields;

  bool has(const std::string& k) const {
    for (const auto& f : fields)
      if (f.first == k) return true;
    return false;
  }
  const Json& operator[](const std::string& k) const {
    for (const auto& f : fields)
      if (f.first == k) return f.second;
    throw std::runtime_error("JSON: no key '" + k + "'");
  }
};

class JsonParser {
 public:
  explicit JsonParser(const std::string& s) : m_s(s) {}
  Json parse() {
    Json v = value();
    ws();
    if (m_i != m_s.size()) fail("trailing characters");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& what) {
    throw std::runtime_error("JSON parse error at " + std::to_string(m_i) + ": " + what);
  }
  void ws() {
    while (m_i < m_s.size() && std::isspace(static_cast<unsigned char>(m_s[m_i]))) ++m_i;
  }
  bool eat(const std::string& lit) {
    if (m_s.compare(m_i, lit.size(), lit) == 0) {
      m_i += lit.size();
      return true;
    }
    return false;
  }
  std::string string() {
    if (m_s[m_i] != '"') fail("expected a string");
    ++m_i;
    std::string out;
    while (m_i < m_s.size() && m_s[m_i] != '"') {
      if (m_s[m_i] == '\\') {
        ++m_i;
        const char c = m_s[m_i];
        if (c == 'n') out += '\n';
        else if (c == 't') out += '\t';
        else if (c == 'r') out += '\r';
        else if (c == 'u') {
          out += static_cast<char>(std::stoi(m_s.substr(m_i + 1, 4), nullptr, 16));
          m_i += 4;
        } else out += c;
        ++m_i;
      } else {
        out += m_s[m_i++];
      }
    }
    if (m_i >= m_s.size()) fail("unterminated string");
    ++m_i;
    return out;
  }
  Json value() {
    ws();
    if (m_i >= m_s.size()) fail("unexpected end");
    Json v;
    const char c = m_s[m_i];
    if (c == '{') {
      v.kind = Json::kObject;
      ++m_i;
      ws();
      if (eat("}")) return v;
      for (;;) {
        ws();
        std::string k = string();
        ws();
        if (!eat(":")) fail("expected ':'");
        v.fields.emplace_back(k, value());
        ws();
        if (eat("}")) return v;
        if (!eat(",")) fail("expected ',' or '}'");
      }
    }
    if (c == '[') {
      v.kind = Json::kArray;
      ++m_i;
      ws();
      if (eat("]")) return v;
      for (;;) {
        v.items.push_back(value());
        ws();
        if (eat("]")) return v;
        if (!eat(",")) fail("expected ',' or ']'");
      }
    }
    if (c == '"') {
      v.kind = Json::kString;
      v.str = string();
      return v;
    }
    if (eat("true")) {
      v.kind = Json::kBool;
      v.b = true;
      return v;
    }
    if (eat("false")) {
      v.kind = Json::kBool;
      return v;
    }
    if (eat("null")) return v;
    char* end = nullptr;
    v.num = std::strtod(m_s.c_str() + m_i, &end);
    if (end == m_s.c_str() + m_i) fail("unexpected character");
    v.kind = Json::kNumber;
    m_i = static_cast<std::size_t>(end - m_s.c_str());
    return v;
  }

  const std::string& m_s;
  std::size_t m_i = 0;
};

inline Json parse_json(const std::string& s) { return JsonParser(s).parse(); }

// The quakes binary, the tiny scene's record and the committed demo record
// (data-samples/demo/demo_series.h5), where the test target defines them.
#ifdef QUAKES_BIN
inline const std::string kQuakes = QUAKES_BIN;
#endif
#ifdef DEMO_RECORD
inline const std::string kDemoRecord = DEMO_RECORD;
#endif
#ifdef TINY_RECORD
inline const std::string kRecord = TINY_RECORD;
#endif

}  // namespace testutil
