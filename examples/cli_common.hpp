// Shared pieces of the command-line programs: one-line errors and exit codes.
#pragma once
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>

#include "sim/common/error.hpp"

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
// Durations of an episode: at most ~116 days, so that the step count stays far below 2^31 at 0.1 s.
constexpr double kMaxDurationS = 1e7;

// Parses and runs `body`, turning every error into one line on stderr and exit status 1
// (2 for bad command-line usage). --help prints the help and exits 0.
inline int run_cli(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string name = app.get_name();
  keep_freed_memory();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);
    return 0;
  } catch (const CLI::CallForAllHelp&) {
    std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", name.c_str(), e.what());
    return 2;
  }
  try {
    return body();
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", name.c_str(), e.what());
  }
  return 1;
}

}  // namespace fastsim
