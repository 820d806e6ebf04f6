// Shared pieces of the command-line programs: one-line errors and exit codes.
#pragma once
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <string>

#include "sim/error.hpp"

namespace fastsim {

// A number check with a readable message (CLI11's NonNegativeNumber and PositiveNumber print the
// largest double in full): "must be a number >= 0, got '-5'".
inline CLI::Validator number_at_least(double lower, bool strict) {
  const std::string bound = std::string(strict ? "> " : ">= ") + CLI::detail::to_string(lower);
  return CLI::Validator(
      [lower, strict, bound](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double x = std::strtod(text.c_str(), &end);
        const bool parsed = !text.empty() && end == text.c_str() + text.size() && errno == 0;
        if (!parsed || !(strict ? x > lower : x >= lower)) return "must be a number " + bound + ", got '" + text + "'";
        return {};
      },
      "NUMBER " + bound);
}
inline CLI::Validator non_negative_number() { return number_at_least(0.0, false); }
inline CLI::Validator positive_number() { return number_at_least(0.0, true); }

// Parses and runs `body`, turning every error into one line on stderr and exit status 1
// (2 for bad command-line usage). --help prints the help and exits 0.
inline int run_cli(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  const std::string name = app.get_name();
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
