// Typed errors of the simulator library. Library code throws; the mains print one line and exit 1.
#pragma once
#include <stdexcept>
#include <string>

namespace fastsim {

// Bad input: a file, a field or a value the user gave. The message names the file and the problem.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(what) {}
};

// A broken internal invariant (a bug, not bad input).
class InvariantError : public std::logic_error {
 public:
  explicit InvariantError(const std::string& what) : std::logic_error(what) {}
};

}  // namespace fastsim
