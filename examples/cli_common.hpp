// Shared pieces of the command-line programs: one-line errors and exit codes.
#pragma once
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "sim/common/atomic_file.hpp"
#include "sim/common/error.hpp"
#include "sim/common/limits.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace fastsim {

// glibc returns every freed block above 128 KiB to the kernel (mmap/munmap, heap trimming), so that each
// Eigen product's packing buffer and each attention matrix of 180+ vehicles came back as fresh pages
// to be faulted in and zeroed: forward + backward at 200 vehicles took 11.3 ms instead of 2.5 ms, and
// the 256^3 GEMM ran at a fifth of its rate (fastsim-bench --only nn, with and without). Blocks up to
// 64 MiB are kept in the heap instead, and up to 256 MiB of free heap is kept mapped.
inline void keep_freed_memory() {
#if defined(__GLIBC__)
  constexpr int kMmapThresholdBytes = 64 << 20, kTrimThresholdBytes = 256 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes);
  mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes);
#endif
}

// The whole text as a finite number (strtod's own forms; no trailing characters, no inf or nan).
inline bool parse_finite(const std::string& text, double* x) {
  char* end = nullptr;
  errno = 0;
  *x = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && errno == 0 && std::isfinite(*x);
}

// A number check with a readable message (CLI11's NonNegativeNumber and PositiveNumber print the
// largest double in full): "must be a finite number >= 0, got '-5'".
inline CLI::Validator number_at_least(double lower, bool strict) {
  const std::string bound = std::string(strict ? "> " : ">= ") + CLI::detail::to_string(lower);
  return CLI::Validator(
      [lower, strict, bound](std::string& text) -> std::string {
        double x = 0.0;
        if (!parse_finite(text, &x) || !(strict ? x > lower : x >= lower))
          return "must be a finite number " + bound + ", got '" + text + "'";
        return {};
      },
      "NUMBER " + bound);
}
inline CLI::Validator non_negative_number() { return number_at_least(0.0, false); }
inline CLI::Validator positive_number() { return number_at_least(0.0, true); }
// A finite number in [lower, upper]: "must be a finite number in [1, 10000], got '1e9'".
inline CLI::Validator number_within(double lower, double upper) {
  const std::string range = "[" + CLI::detail::to_string(lower) + ", " + CLI::detail::to_string(upper) + "]";
  return CLI::Validator(
      [lower, upper, range](std::string& text) -> std::string {
        double x = 0.0;
        if (!parse_finite(text, &x) || !(x >= lower && x <= upper))
          return "must be a finite number in " + range + ", got '" + text + "'";
        return {};
      },
      "NUMBER in " + range);
}

// A whole number in [lower, upper] written as digits (no sign for >= 0, no exponent, no fraction):
// "must be an integer in [0, 9], got '-1'". Empty text is refused, never read as 0.
inline bool parse_integer(const std::string& text, long double lower, long double upper, long double* out) {
  if (text.empty() || text.size() > 40) return false;
  size_t i = text[0] == '-' ? 1 : 0;
  if (i == text.size()) return false;
  long double x = 0;
  for (; i < text.size(); ++i) {
    if (text[i] < '0' || text[i] > '9') return false;
    x = x * 10 + (text[i] - '0');
  }
  if (text[0] == '-') x = -x;
  *out = x;
  return x >= lower && x <= upper;
}
inline CLI::Validator integer_within(long long lower, unsigned long long upper) {
  const std::string range = "[" + std::to_string(lower) + ", " + std::to_string(upper) + "]";
  return CLI::Validator(
      [lower, upper, range](std::string& text) -> std::string {
        long double x = 0;
        if (!parse_integer(text, static_cast<long double>(lower), static_cast<long double>(upper), &x))
          return "must be an integer in " + range + ", got '" + text + "'";
        return {};
      },
      "INTEGER in " + range);
}
// Seeds: any 64-bit value, exactly (a larger one must not saturate to 2^64-1).
inline CLI::Validator seed_number() { return integer_within(0, UINT64_MAX); }
inline CLI::Validator thread_count() { return integer_within(0, kMaxThreads); }
// Text options whose empty value would silently mean a default.
inline CLI::Validator non_empty() {
  return CLI::Validator(
      [](std::string& text) -> std::string { return text.empty() ? "must not be empty" : std::string(); }, "TEXT");
}

// Two outputs on one path would overwrite each other: refused, naming both options. /dev/null may
// take any number of them.
inline void refuse_shared_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  namespace fs = std::filesystem;
  auto resolved = [](const std::string& p) {
    if (p == "-") return std::string("/dev/stdout");
    std::error_code ec;
    const fs::path r = fs::weakly_canonical(fs::absolute(p, ec), ec);
    return ec ? p : r.string();
  };
  for (size_t a = 0; a < outputs.size(); ++a)
    for (size_t b = a + 1; b < outputs.size(); ++b) {
      if (outputs[a].second.empty() || outputs[b].second.empty()) continue;
      const std::string pa = resolved(outputs[a].second);
      if (pa == resolved(outputs[b].second) && pa != "/dev/null")
        throw InputError(outputs[a].first + " and " + outputs[b].first + " name the same file '" +
                         outputs[a].second + "'; give each its own path");
    }
}

// An output written once per episode (or rate) gets a file of its own for each, named after the
// path; a device, FIFO or standard output cannot be split that way (its name plus a suffix would be
// a new regular file beside it, e.g. /dev/full_ep0).
inline void check_one_file_each(const std::string& option, const std::string& path, int count,
                                const std::string& count_option) {
  if (path.empty() || count <= 1) return;
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (path == "-" || (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)))
    throw InputError(option + " " + path + ": " + std::to_string(count) + " " + count_option +
                     " need a file each, named after a regular file path; '" + path +
                     "' is not a regular file");
}

// Standard output that never reached its destination (a full disk, a closed pipe) is an error, not a
// result: flushed and checked before the exit status is given; one line and status 1 if it failed.
inline int checked_stdout(const std::string& name, int status) {
  std::cout.flush();
  errno = 0;
  const bool flush_failed = std::fflush(stdout) != 0;
  const int err = errno;
  if (flush_failed || std::ferror(stdout) || !std::cout) {
    std::fprintf(stderr, "%s: error: standard output: write error%s%s\n", name.c_str(), err ? ": " : "",
                 err ? std::strerror(err) : "");
    return 1;
  }
  return status;
}

// Parses and runs `body`, turning every error into one line on stderr and exit status 1
// (2 for bad command-line usage). --help prints the help and exits 0.
inline int run_cli(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string name = app.get_name();
  keep_freed_memory();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return checked_stdout(name, 0);
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return checked_stdout(name, 0);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", name.c_str(), e.what());
    return 2;
  }
  remove_temp_files_on_signals();
  try {
    return checked_stdout(name, body());
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", name.c_str(), e.what());
  }
  return 1;
}

}  // namespace fastsim
