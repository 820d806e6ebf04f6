// Outputs are written atomically: into a temporary file beside the target, renamed on commit.
// An interrupted run leaves the previous file (or none), never a half-written one.
#pragma once
#include <fstream>
#include <string>

namespace fastsim {

class AtomicFile {
 public:
  explicit AtomicFile(const std::string& path);  // throws InputError if the file cannot be created
  ~AtomicFile();                                 // an uncommitted file is removed
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  std::ofstream& stream() { return out_; }
  void commit();  // flush, close, rename onto the target; throws InputError on failure

 private:
  std::string path_, tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace fastsim
