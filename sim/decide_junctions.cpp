// Phase 2: junction decisions. A vehicle whose first closed link ahead is within reach uses its wait
// speed. Links close by signal commands; priority (yield) links join here with the intersection maps.
#include "sim/phases.hpp"

namespace fastsim {

void decide_junctions(World& w) {
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i]) continue;
    const int link = w.wait_link[i];
    const bool closed = link >= 0 && w.link_red[link];
    w.v_next_mps[i] = closed ? w.v_wait_mps[i] : w.v_pass_mps[i];
  }
}

}  // namespace fastsim
