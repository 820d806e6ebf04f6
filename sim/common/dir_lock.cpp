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
  held_ = flock(fd_, LOCK_EX | LOCK_NB) == 0;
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
  // The note is best effort: without it the lock still holds, only another process's refusal
  // message cannot name the holder.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (ftruncate(fd_, 0) == 0) (void)!pwrite(fd_, pid.data(), pid.size(), 0);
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
