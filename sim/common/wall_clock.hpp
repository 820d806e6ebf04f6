// Wall time of a program's parts (training's time split, the benchmarks): a monotonic clock.
#pragma once
#include <chrono>

namespace fastsim {

using WallClock = std::chrono::steady_clock;
inline double seconds_since(WallClock::time_point t0) {
  return std::chrono::duration<double>(WallClock::now() - t0).count();
}

}  // namespace fastsim
