// simulator/app/outputs.cpp -- the run's written files, their conflicts and their locks.
#include "simulator/app/outputs.h"

#include <sys/stat.h>

#include <filesystem>
#include <stdexcept>

#include "simulator/record/recorder.h"

namespace sim {
namespace {

// The path as it will be opened: absolute, with "." and ".." and every symbolic link of its
// existing part resolved.
std::string resolved(const std::string& p) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(p, ec);
  if (ec) return p;
  const std::filesystem::path c = std::filesystem::weakly_canonical(abs, ec);
  return (ec ? abs.lexically_normal() : c).string();
}

bool same_file(const std::string& a, const std::string& b) {
  if (resolved(a) == resolved(b)) return true;
  struct stat x {}, y {};
  return stat(a.c_str(), &x) == 0 && stat(b.c_str(), &y) == 0 && x.st_dev == y.st_dev && x.st_ino == y.st_ino;
}

void add_with_tmp(std::vector<OutputFile>& out, const std::string& path, const std::string& what) {
  out.push_back({path, what});
  out.push_back({path + ".tmp", what + "'s temporary"});
}

}  // namespace

std::vector<OutputFile> written_files(const Config& c, bool recording) {
  std::vector<OutputFile> out;
  if (recording) {
    out.push_back({c.output, "output.file"});
    out.push_back({c.output + ".resume.tmp", "output.file's resume copy"});
    out.push_back({formats::FileLock::lock_path(c.output), "output.file's lock file"});
  }
  const std::string& k = c.checkpoint;
  add_with_tmp(out, k, "output.checkpoint");
  out.push_back({formats::FileLock::lock_path(k), "output.checkpoint's lock file"});
  for (int slot = 0; slot < 2; ++slot) add_with_tmp(out, Recorder::held_path(k, slot), "output.checkpoint's held snapshots");
  out.push_back({Recorder::held_path_v1(k), "output.checkpoint's held snapshots (version 1)"});
  const std::string failed = k + ".failed.h5";
  add_with_tmp(out, failed, "output.checkpoint's failure state");
  add_with_tmp(out, Recorder::held_path(failed, 0), "output.checkpoint's failure state's held snapshots");
  return out;
}

void check_output_paths(const Config& c, bool recording, const std::string& config_file, const std::string& resume) {
  const std::vector<OutputFile> w = written_files(c, recording);
  for (std::size_t a = 0; a < w.size(); ++a)
    for (std::size_t b = a + 1; b < w.size(); ++b)
      if (same_file(w[a].path, w[b].path))
        throw std::invalid_argument(w[a].what + " '" + w[a].path + "' and " + w[b].what + " '" + w[b].path +
                                    "' are the same file; choose output.file and output.checkpoint so that no file of "
                                    "one is a file of the other");
  std::vector<OutputFile> inputs;
  if (!config_file.empty()) inputs.push_back({config_file, "--config"});
  if (!c.start_file.empty()) inputs.push_back({c.start_file, "start.file"});
  if (!resume.empty()) inputs.push_back({resume, "--resume"});
  for (const OutputFile& in : inputs)
    for (const OutputFile& out : w) {
      if (in.what == "--resume" && out.what == "output.checkpoint") continue;  // a run continues its own checkpoint
      if (same_file(in.path, out.path))
        throw std::invalid_argument(out.what + " '" + out.path + "' is the input " + in.what + " '" + in.path +
                                    "': the run would overwrite it; choose another " +
                                    (out.what.rfind("output.file", 0) == 0 ? "output.file" : "output.checkpoint"));
    }
}

std::vector<formats::FileLock> lock_outputs(const Config& c, bool recording, const std::string& command) {
  std::vector<formats::FileLock> locks;
  if (recording) locks.emplace_back(c.output, "output.file", command);
  locks.emplace_back(c.checkpoint, "output.checkpoint", command);
  return locks;
}

}  // namespace sim
