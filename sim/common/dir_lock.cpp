// flock-based directory locks.
#include "sim/common/dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "sim/common/error.hpp"

namespace fastsim {

DirLock::DirLock(const std::string& dir, const std::string& what, Mode mode) : path_(dir + "/lock") {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the directory: " + ec.message());
  fd_ = open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path_ + ": cannot open the lock file: " + std::strerror(errno));
  int rc;
  while ((rc = flock(fd_, mode == Mode::Wait ? LOCK_EX : LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
  }  // a signal during a wait: wait on (a program that stops on signals polls with Mode::Try instead)
  held_ = rc == 0;
  if (!held_) {
    const int err = errno;
    if (mode == Mode::Try && err == EWOULDBLOCK) return;
    const std::string who = holder();
    close(fd_);
    fd_ = -1;
    if (err == EWOULDBLOCK)
      throw InputError(dir + ": in use by " + who + " (" + what + " there); wait for it to end or choose another directory");
    throw InputError(path_ + ": cannot lock: " + std::strerror(err));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) != static_cast<ssize_t>(pid.size())) {
    // The lock holds without its note; only the refusal message of another process is the poorer.
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) close(fd_);
}

std::string DirLock::holder() const {
  char buf[32] = {};
  const ssize_t n = fd_ >= 0 ? pread(fd_, buf, sizeof buf - 1, 0) : -1;
  long pid = 0;
  for (ssize_t i = 0; i < n && buf[i] >= '0' && buf[i] <= '9'; ++i) pid = pid * 10 + (buf[i] - '0');
  return pid > 0 ? "pid " + std::to_string(pid) : std::string("another process");
}

}  // namespace fastsim
