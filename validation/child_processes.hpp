// Running commands in child processes, at most `jobs` at once (libsumo holds one simulation per
// process, so every SUMO case is a child). Each child's stdout and stderr go to its own log file.
#pragma once
#include <string>
#include <vector>

namespace fastsim::validation {

struct ChildJob {
  std::vector<std::string> argv;  // argv[0] is the program path
  std::string log_file;
};

// Runs every job, `jobs` at a time; returns the indices of the jobs that failed (exit status != 0 or a
// signal), after all have ended.
std::vector<int> run_children(const std::vector<ChildJob>& jobs, int parallel);

// This program's own executable (to re-run itself as a worker).
std::string self_executable();

}  // namespace fastsim::validation
