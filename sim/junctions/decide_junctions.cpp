// Phase 2: junction decisions, on the plans of all vehicles (synchronous). Zipper merging adapts each
// approaching vehicle to the foes of the other merging link; at priority junctions a vehicle waits at
// the stop line while its link is closed (sim/junctions/priority.hpp); a signal that stops the vehicle (red, or yellow while it can still stop) makes
// the vehicle use its wait speed.
#include <algorithm>

#include "sim/step/phases.hpp"
#include "sim/junctions/priority.hpp"
#include "sim/junctions/zipper.hpp"

namespace fastsim {

void decide_junctions(World& w) {
  const double dt = w.cfg.step_length_s;
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (const int i : on_lane) {
      double v = w.v_pass_mps[i];
      const int al = w.approach_link[i];
      if (al >= 0 && w.net.links[al].state == LinkState::Zipper) {
        v = zipper_speed(w, i, al, w.approach_dist_m[i], v);
      } else if (al >= 0) {
        v = priority_speed(w, i, v);
      }
      const int link = w.wait_link[i];
      if (link >= 0) v = std::min(v, w.v_wait_mps[i]);  // its signal stops us (plan_speeds decided)
      const double floor_v = std::max(0.0, w.speed_mps[i] - w.type_of(i).emergency_decel_mps2 * dt);
      v = std::max(v, floor_v);
      // Krauss dawdling comes after every safety bound, so it can only slow a vehicle down. The draws
      // follow the lane order: deterministic for the episode's seed.
      const CarFollowParams& cf = w.cf_of(i);
      if (cf.model == CarFollowModel::Krauss) v = krauss_dawdle(cf.krauss, w.speed_mps[i], v, w.rng.uniform(), dt);
      w.v_next_mps[i] = v;
      // Having withdrawn its request inside, its entry times stop counting from here (read next step).
      if (w.blocked_inside[i]) w.entry_yielded[i] = 1;
    }
}

}  // namespace fastsim
