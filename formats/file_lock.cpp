// formats/file_lock.cpp -- FileLock: flock(2) on "<file>.lock".
#include "formats/file_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>

#include "formats/record.h"

namespace formats {
namespace {

std::string holder_text(int fd) {
  char buf[1024];
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  if (n <= 0) return "a process that has not yet written its name";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string self_text(const std::string& command) {
  char host[256] = "?";
  gethostname(host, sizeof host - 1);
  host[sizeof host - 1] = 0;
  char when[32] = "?";
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  if (gmtime_r(&t, &tm)) std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return "pid " + std::to_string(getpid()) + " on host " + host + " since " + when + " (" + command + ")\n";
}

}  // namespace

FileLock::FileLock(const std::string& target, const std::string& what, const std::string& command)
    : m_path(lock_path(target)) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = open(m_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw FormatError(m_path + ": cannot create the lock file of " + what + ": " + std::strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      const std::string holder = err == EWOULDBLOCK ? holder_text(fd) : std::string();
      close(fd);
      if (err == EWOULDBLOCK)
        throw LockHeld(what + " '" + target + "' is being written by another run: " + holder + "; wait for it to end, " +
                       "or choose another " + what + " (lock file " + m_path + ")");
      throw FormatError(m_path + ": cannot lock: " + std::strerror(err));
    }
    // The holder before us may have removed the file after we opened it: then our lock is on
    // a file nobody else sees, and we start again.
    struct stat a {}, b {};
    if (fstat(fd, &a) == 0 && stat(m_path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
      const std::string me = self_text(command);
      if (ftruncate(fd, 0) != 0 || pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
        const int err = errno;
        close(fd);
        throw FormatError(m_path + ": cannot write the lock file: " + std::strerror(err));
      }
      m_fd = fd;
      return;
    }
    close(fd);
  }
  throw FormatError(m_path + ": the lock file keeps being replaced; is another program removing it?");
}

void FileLock::release() noexcept {
  if (m_fd < 0) return;
  unlink(m_path.c_str());  // while still locked: see the header
  close(m_fd);
  m_fd = -1;
}

FileLock::~FileLock() { release(); }

FileLock::FileLock(FileLock&& o) noexcept : m_fd(o.m_fd), m_path(std::move(o.m_path)) { o.m_fd = -1; }

FileLock& FileLock::operator=(FileLock&& o) noexcept {
  if (this != &o) {
    release();
    m_fd = o.m_fd;
    m_path = std::move(o.m_path);
    o.m_fd = -1;
  }
  return *this;
}

}  // namespace formats
