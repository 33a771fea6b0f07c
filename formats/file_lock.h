// formats/file_lock.h -- one writer per output file: an exclusive lock on "<file>.lock",
// taken before the file is opened for writing and held until the writer is done.
//
// The lock is flock(2) on the lock file, so the kernel releases it when its process ends in
// any way (a kill, a crash): a lock file left by a dead process is stale and the next writer
// takes it at once. The file holds the holder's pid, host, start time and command, which the
// refusal quotes. On release the file is removed while still locked; a writer that had opened
// the same name before the removal sees that its open file is no longer the one at the path
// and tries again, so two writers never both hold a lock.
#pragma once

#include <stdexcept>
#include <string>

namespace formats {

// Another live process holds the lock: the message names the file and the holder.
struct LockHeld : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class FileLock {
 public:
  FileLock() = default;
  // Locks target + ".lock" for `what` (the option that names target, for the message) and
  // writes this process's description into it. Throws LockHeld when another process holds
  // it, FormatError when the lock file cannot be made.
  FileLock(const std::string& target, const std::string& what, const std::string& command);
  ~FileLock();
  FileLock(FileLock&& o) noexcept;
  FileLock& operator=(FileLock&& o) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

  static std::string lock_path(const std::string& target) { return target + ".lock"; }
  bool held() const { return m_fd >= 0; }

 private:
  void release() noexcept;
  int m_fd = -1;
  std::string m_path;
};

}  // namespace formats
