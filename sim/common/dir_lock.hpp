// An exclusive lock on a directory for as long as a process works in it: flock on DIR/lock. The
// kernel releases it when the holder exits or dies, so a killed program never leaves a stale lock;
// the holder's pid is written into the file so that the refusal can name it.
#pragma once
#include <string>

namespace fastsim {

class DirLock {
 public:
  enum class Mode { Fail, Try };
  // Creates `dir` if needed and locks it. Fail: throws InputError naming the directory, `what` is
  // done there and the holder's pid; Try: held() says whether it was taken (a caller that waits
  // polls, so that its own stop signals still end the wait).
  DirLock(const std::string& dir, const std::string& what, Mode mode = Mode::Fail);
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  bool held() const { return held_; }
  // The lock's file descriptor (close-on-exec); a child given a duplicate without that flag keeps
  // the lock held for as long as it runs, even if this process dies first.
  int fd() const { return fd_; }
  // "pid N" of the holder as its file says (or "another process" if it names none).
  std::string holder() const;

 private:
  std::string path_;
  int fd_ = -1;
  bool held_ = false;
};

}  // namespace fastsim
