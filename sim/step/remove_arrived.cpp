// Phase 6: vehicles that passed the end of their route leave the map.
#include "sim/step/phases.hpp"

namespace fastsim {

void remove_arrived(World& w) {
  w.released_last_step.clear();
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i] || !w.arrived[i]) continue;
    w.trips.exit_s[w.trip[i]] = w.time_s + w.cfg.step_length_s;
    w.released_last_step.push_back(w.trip[i]);
    w.arrived[i] = 0;
    w.remove_vehicle(i);
    ++w.stats.left;
  }
}

}  // namespace fastsim
