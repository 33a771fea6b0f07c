// quakes/io/output.h -- output files that appear whole or not at all.
//
// Every output is first written to "<path>.tmp" and renamed over <path> only after all of a
// command's outputs were written, so that a failure (or bad input found late) leaves no
// half-written or mismatched set of files behind.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace quakes {

class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();  // removes temporaries of an uncommitted set

  // Text written to <path>.tmp at commit.
  void add_text(const std::string& path, std::string content);
  // Text written to <path>.tmp now and renamed at commit with the rest: for a command that
  // writes many large files (quakes export), so that their text need not be held at once.
  // Throws formats::FormatError naming the file.
  void stage_text(const std::string& path, const std::string& content);
  // A file produced by a callback that writes it (atomically) itself, e.g. the HDF5 catalog;
  // it runs after the text temporaries are written and before they are renamed.
  void add_writer(const std::string& path, std::function<void(const std::string& path)> write);
  // Throws formats::FormatError naming the file on failure, after removing what it wrote.
  void commit();

 private:
  std::vector<std::pair<std::string, std::string>> m_texts;
  std::vector<std::string> m_staged;  // paths whose <path>.tmp is already written
  std::vector<std::pair<std::string, std::function<void(const std::string&)>>> m_writers;
  std::vector<std::string> m_temporaries;
};

// The shortest exact text (std::to_chars), "nan", "inf" or "-inf": a CSV number that
// reads back as the same double.
std::string csv_number(double v);

}  // namespace quakes
