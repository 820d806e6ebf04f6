// Running a grid's jobs: K at a time on this machine, or one by index (for a cluster scheduler). A job
// holds a lock on its directory while it runs, and so do its commands (so two runners never run it
// twice at once, even after one was killed), appends the output of its commands to its log, and is
// done once its eval.json is whole and its job.json records the grid's current options for it;
// finished jobs are skipped, interrupted ones continue (training resumes from its checkpoint) and
// jobs whose options changed run again (their old results kept aside).
#pragma once
#include <string>
#include <vector>

#include "harness/grid.hpp"

namespace fastsim::harness {

struct RunOptions {
  std::string bin_dir;   // where fastsim-train and fastsim-eval are
  std::string maps_dir;  // passed on to them ("" = their default)
  int jobs = 1;          // jobs at a time
  int threads = 1;       // OpenMP threads per job
  bool wait_for_busy = false;  // a job another runner holds: wait for it (true) or report it Busy
};

enum class JobOutcome { Done, AlreadyDone, Failed, Interrupted };

// Runs one job in the foreground (its commands' output to its log). A job another runner holds is waited
// for with wait_for_busy, an InputError naming the holder without.
JobOutcome run_job(const Grid& g, const Job& job, const RunOptions& o);

// Runs every job not done yet, o.jobs at a time, printing progress on stdout. Returns the number of
// jobs that failed or were left unfinished (0: the whole grid is done). SIGINT / SIGTERM stop the
// running jobs (training saves its state) and return.
int run_grid(const Grid& g, const std::vector<Job>& jobs, const RunOptions& o);

}  // namespace fastsim::harness
