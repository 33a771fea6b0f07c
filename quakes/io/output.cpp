#include "quakes/io/output.h"

#include "quakes/analysis/errors.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "formats/record.h"

namespace quakes {

OutputSet::~OutputSet() {
  std::error_code ec;
  for (const auto& t : m_temporaries) std::filesystem::remove(t, ec);
}

void OutputSet::add_text(const std::string& path, std::string content) { m_texts.emplace_back(path, std::move(content)); }

namespace {

void write_temporary(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw formats::FormatError(path + ": cannot create output: " + std::strerror(errno));
  const bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed) throw formats::FormatError(path + ": cannot write output: " + std::strerror(errno));
}

}  // namespace

void OutputSet::stage_text(const std::string& path, const std::string& content) {
  m_temporaries.push_back(path + ".tmp");
  write_temporary(path, content);
  m_staged.push_back(path);
}

void OutputSet::add_writer(const std::string& path, std::function<void(const std::string&)> write) {
  m_writers.emplace_back(path, std::move(write));
}

void OutputSet::commit() {
  for (const auto& [path, content] : m_texts) {
    m_temporaries.push_back(path + ".tmp");
    write_temporary(path, content);
    m_staged.push_back(path);
  }
  std::vector<std::string> written;
  try {
    for (const auto& [path, write] : m_writers) {
      write(path);
      written.push_back(path);
    }
  } catch (...) {
    std::error_code ec;
    for (const auto& p : written) std::filesystem::remove(p, ec);
    throw;
  }
  for (const auto& path : m_staged) {
    std::error_code ec;
    std::filesystem::rename(path + ".tmp", path, ec);
    if (ec) throw formats::FormatError(path + ": cannot move the output into place: " + ec.message());
  }
  m_temporaries.clear();
}

std::string csv_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return exact_text(v);
}

}  // namespace quakes
