// Temp-file-and-rename writing.
#include "sim/atomic_file.hpp"

#include <unistd.h>

#include <cstdio>

#include "sim/error.hpp"

namespace fastsim {

AtomicFile::AtomicFile(const std::string& path) : path_(path), tmp_(path + ".tmp" + std::to_string(::getpid())) {
  out_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  if (!out_) throw InputError(path + ": cannot create output file");
}

AtomicFile::~AtomicFile() {
  if (!committed_) {
    out_.close();
    std::remove(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  const bool ok = static_cast<bool>(out_);
  out_.close();
  if (!ok || std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    std::remove(tmp_.c_str());
    throw InputError(path_ + ": could not write output file");
  }
  committed_ = true;
}

}  // namespace fastsim
