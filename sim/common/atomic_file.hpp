// Outputs are written atomically: into a temporary file beside the target, renamed on commit. An
// interrupted run leaves the previous file (or none), never a half-written one. Only regular files
// are replaced that way: a symlink keeps pointing where it did (its target is replaced), a device or a
// FIFO (/dev/null, a named pipe) is written through, and "-" or /dev/stdout is standard output.
#pragma once
#include <fstream>
#include <ostream>
#include <string>

namespace fastsim {

// Installs SIGINT / SIGTERM handlers that remove every AtomicFile's temporary file, then end the
// process as the signal would have (a program that handles these signals itself replaces them and
// lets its AtomicFiles' destructors do it).
void remove_temp_files_on_signals();

class AtomicFile {
 public:
  // Throws InputError if the output cannot be created (or the path is a directory).
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();  // an uncommitted temporary file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ostream& stream() { return out_; }
  void commit();  // flush, close, rename onto the target; throws InputError on failure

 private:
  enum class Mode { Replace, WriteThrough, Stdout };
  std::string path_;    // as given, for messages
  std::string target_;  // the regular file replaced (symlinks followed), or the file written through
  std::string tmp_;
  Mode mode_ = Mode::Replace;
  std::ofstream file_;
  std::ostream out_{nullptr};
  bool committed_ = false;
};

}  // namespace fastsim
