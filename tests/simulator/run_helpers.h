// tests/simulator/run_helpers.h -- what the whole-run tests share: the scene files, a scratch
// folder per test binary and process, and a command line from a list of words.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "simulator/config/config.h"

namespace testrun {

inline const std::string kTinyScene = std::string(SOURCE_DIR) + "/simulator/scenes/tiny.ini";
inline const std::string kPaperScene = std::string(SOURCE_DIR) + "/simulator/scenes/paper.ini";

// <tmp>/<prefix><pid>/<name>, the folder made if missing.
inline std::filesystem::path scratch_in(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d / name;
}

// parse_command_line of these words; args[0] is the program name.
inline sim::Cli command_line(const std::vector<std::string>& args) {
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return sim::parse_command_line(static_cast<int>(argv.size()), argv.data());
}

}  // namespace testrun
