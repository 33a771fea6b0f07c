// simulator/app/outputs.h -- every file a run writes, checked against each other and against
// its inputs before anything is opened, and locked for the run's whole life (one writer per
// record and checkpoint).
#pragma once

#include <string>
#include <vector>

#include "formats/file_lock.h"
#include "simulator/config/config.h"

namespace sim {

// A file a run may write, with the option that names it (for messages).
struct OutputFile {
  std::string path;
  std::string what;
};

// The record (when `recording`) and its resume copy, the checkpoint and its temporary, its
// two held-snapshot slots and their temporaries, the failure checkpoint and its held file,
// and the lock files of the record and the checkpoint.
std::vector<OutputFile> written_files(const Config& c, bool recording);

// Throws std::invalid_argument naming both options when two written files are one file (after
// resolving the paths, whether they exist or not: ./a.h5 and a.h5, symbolic and hard links),
// or when a written file is an input: the --config file, start.file, or the checkpoint given
// to --resume (which may only be the run's own checkpoint).
void check_output_paths(const Config& c, bool recording, const std::string& config_file, const std::string& resume);

// Locks the record (when recording) and the checkpoint for this process; throws
// formats::LockHeld naming the holder when another run writes either.
std::vector<formats::FileLock> lock_outputs(const Config& c, bool recording, const std::string& command);

}  // namespace sim
