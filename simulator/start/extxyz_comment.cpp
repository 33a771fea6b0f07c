// The extended XYZ comment line; see extxyz_comment.h.
#include "simulator/start/extxyz_comment.h"

#include "simulator/start/text_fields.h"

namespace sim::start_detail {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& ch : out) {
    if (ch >= 'A' && ch <= 'Z') ch = static_cast<char>(ch - 'A' + 'a');
  }
  return out;
}

// The value of `key` opened by the quote or brace at s[j], with backslash escapes undone;
// leaves j after the closing character.
std::string quoted_value(const std::string& path, const std::string& key, std::string_view s,
                         std::size_t& j) {
  const char close = s[j] == '"' ? '"' : '}';
  ++j;
  std::string value;
  while (j < s.size()) {
    if (s[j] == '\\' && j + 1 < s.size()) {
      value += s[j + 1];
      j += 2;
      continue;
    }
    if (s[j] == close) {
      ++j;
      return value;
    }
    value += s[j++];
  }
  fail(path, 2, "value of key " + quote(key) + " opens a quote that never closes; "
                "expected a closing " + std::string(1, close));
}

}  // namespace

KeyValues parse_comment_line(const std::string& path, std::string_view s) {
  KeyValues kv;
  std::size_t i = 0;
  while (true) {
    while (i < s.size() && is_space(s[i])) ++i;
    if (i >= s.size()) break;
    std::size_t j = i;
    while (j < s.size() && !is_space(s[j]) && s[j] != '=') ++j;
    std::string key = lower(s.substr(i, j - i));
    while (j < s.size() && is_space(s[j])) ++j;
    if (j >= s.size() || s[j] != '=') {
      kv.insert_or_assign(std::move(key), std::string(1, 'T'));
      i = j;
      continue;
    }
    ++j;
    while (j < s.size() && is_space(s[j])) ++j;
    std::string value;
    if (j < s.size() && (s[j] == '"' || s[j] == '{')) {
      value = quoted_value(path, key, s, j);
    } else {
      std::size_t k = j;
      while (k < s.size() && !is_space(s[k])) ++k;
      value = std::string(s.substr(j, k - j));
      j = k;
    }
    kv[key] = value;
    i = j;
  }
  return kv;
}

std::vector<double> parse_reals(const std::string& path, std::size_t line, const std::string& v,
                                std::size_t count, const std::string& key) {
  const auto tok = split_ws(v);
  if (tok.size() != count) {
    fail(path, line, key + "=\"" + v + "\" has " + std::to_string(tok.size()) +
                         " numbers; expected " + std::to_string(count));
  }
  std::vector<double> out;
  for (auto t : tok) out.push_back(parse_real(path, line, t, key));
  return out;
}

std::string escape_quoted(const std::string& s) {
  std::string out;
  for (char ch : one_line(s)) {
    if (ch == '"' || ch == '\\') out += '\\';
    out += ch;
  }
  return out;
}

}  // namespace sim::start_detail
