// The bounds of the numbers a user gives, shared by the command lines (examples/cli_common.hpp) and
// the files that hold the same quantities (grid files, scenario files, run descriptions), so that a
// value is refused, with its bound in the message, wherever it is written.
#pragma once

namespace fastsim {

// Durations of an episode: at most ~116 days, so that the step count stays far below 2^31 at 0.1 s.
constexpr double kMaxDurationS = 1e7;
// OpenMP threads: far more than any machine's cores, far below the thread count whose stacks and
// per-thread buffers exhaust memory (100000 crashed every program).
constexpr int kMaxThreads = 256;
// Input rates: above about 3600 veh/h per entry lane vehicles only queue at the entry, and the
// episode generator's fixed headways cannot represent much more; every map's rates are below 5000.
constexpr double kMaxDemandVph = 20000;

}  // namespace fastsim
