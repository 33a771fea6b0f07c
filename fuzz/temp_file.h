// fuzz/temp_file.h -- the readers under test take a path, so each input goes through a file.
//
// One file per process (the pid in its name), rewritten for every input: libFuzzer runs
// inputs one after another, and parallel jobs (-jobs=N) are separate processes.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace fuzz {

inline std::string temp_path(const char* suffix) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir && *dir ? dir : "/tmp") + "/shearsim-fuzz-" + std::to_string(getpid()) + suffix;
}

// Writes the input as the whole file; aborts if it cannot (a broken harness, not a finding).
inline std::string write_temp(const std::uint8_t* data, std::size_t size, const char* suffix) {
  const std::string path = temp_path(suffix);
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(path.c_str());
    std::abort();
  }
  return path;
}

// Removes the temporary file when the process exits normally.
struct RemoveAtExit {
  std::string path;
  ~RemoveAtExit() { std::remove(path.c_str()); }
};

}  // namespace fuzz
