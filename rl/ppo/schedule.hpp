// Linear schedules of the learning rate and the entropy coefficient over a run's iterations.
#pragma once
#include <optional>

namespace fastsim::rl {

// The value for the iteration that follows `done` finished iterations of a run of `iterations`: `start`
// at the first, `end` at the last, linear in between; constant at `start` without an end.
inline double linear_schedule(double start, const std::optional<double>& end, int done, int iterations) {
  if (!end || iterations <= 1) return start;
  const double f = static_cast<double>(done) / (iterations - 1);
  return start + (*end - start) * (f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f);
}

}  // namespace fastsim::rl
