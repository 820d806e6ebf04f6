// Temp-file-and-rename writing for regular files; devices, FIFOs and standard output written through.
#include "sim/common/atomic_file.hpp"

#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "sim/common/error.hpp"

namespace fastsim {
namespace fs = std::filesystem;

namespace {

constexpr int kMaxSymlinkDepth = 40;  // as the kernel's ELOOP limit

// The temporary files being written, readable from a signal handler (no locks, no allocation there).
constexpr int kMaxTempFiles = 256;
std::array<std::atomic<const char*>, kMaxTempFiles> g_temp_files{};

void register_temp(const char* path) {
  for (auto& slot : g_temp_files) {
    const char* none = nullptr;
    if (slot.compare_exchange_strong(none, path)) return;
  }  // all taken: this file is still removed by its destructor, only not on a signal
}

void unregister_temp(const char* path) {
  for (auto& slot : g_temp_files) {
    const char* mine = path;
    if (slot.compare_exchange_strong(mine, nullptr)) return;
  }
}

extern "C" void remove_temps_and_die(int sig) {
  for (auto& slot : g_temp_files)
    if (const char* p = slot.load()) unlink(p);
  std::signal(sig, SIG_DFL);
  raise(sig);
}

// The path a chain of symlinks ends at (which need not exist yet); the path itself if it is no link.
fs::path follow_symlinks(fs::path p, const std::string& given) {
  std::error_code ec;
  for (int depth = 0; fs::is_symlink(fs::symlink_status(p, ec)); ++depth) {
    if (depth == kMaxSymlinkDepth) throw InputError(given + ": too many levels of symbolic links");
    const fs::path link = fs::read_symlink(p, ec);
    if (ec) throw InputError(given + ": cannot read the symbolic link");
    p = link.is_absolute() ? link : p.parent_path() / link;
  }
  return p;
}

}  // namespace

void remove_temp_files_on_signals() {
  std::signal(SIGINT, remove_temps_and_die);
  std::signal(SIGTERM, remove_temps_and_die);
}

AtomicFile::AtomicFile(const std::string& path) : path_(path) {
  if (path == "-" || path == "/dev/stdout") {
    mode_ = Mode::Stdout;
    out_.rdbuf(std::cout.rdbuf());
    return;
  }
  const fs::path target = follow_symlinks(path, path);
  std::error_code ec;
  const fs::file_status st = fs::status(target, ec);
  if (fs::is_directory(st)) throw InputError(path + ": is a directory, not a file");
  target_ = target.string();
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    // A device, FIFO or socket: renaming a file onto it would replace the node itself.
    mode_ = Mode::WriteThrough;
    file_.open(target_, std::ios::out | std::ios::binary);
  } else {
    tmp_ = target_ + ".tmp" + std::to_string(::getpid());
    register_temp(tmp_.c_str());
    file_.open(tmp_, std::ios::out | std::ios::trunc | std::ios::binary);
  }
  if (!file_) {
    if (mode_ == Mode::Replace) unregister_temp(tmp_.c_str());
    throw InputError(path + ": cannot create output file");
  }
  out_.rdbuf(file_.rdbuf());
}

AtomicFile::~AtomicFile() {
  if (!committed_ && mode_ == Mode::Replace) {
    file_.close();
    std::remove(tmp_.c_str());
    unregister_temp(tmp_.c_str());
  }
}

void AtomicFile::commit() {
  out_.flush();
  bool ok = static_cast<bool>(out_);
  if (mode_ != Mode::Stdout) {
    file_.close();
    ok = ok && static_cast<bool>(file_);
  }
  if (mode_ == Mode::Replace && (!ok || std::rename(tmp_.c_str(), target_.c_str()) != 0)) {
    std::remove(tmp_.c_str());
    ok = false;
  }
  if (mode_ == Mode::Replace) unregister_temp(tmp_.c_str());
  if (!ok) throw InputError(path_ + ": could not write output file");
  committed_ = true;
}

}  // namespace fastsim
