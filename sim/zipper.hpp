// Zipper merging (SUMO 1.15's MSLink::getZipperSpeed): two lanes merging into one take turns without a
// stop line. Vehicles approaching a zipper link adapt to every foe approaching the other merging link
// that arrives first, spreading the deceleration over the time to the link.
#pragma once
#include "sim/world.hpp"

namespace fastsim {

// Junction decision for a vehicle `dist` before zipper `link`: the speed that keeps the merge order with
// the foes still approaching the other link (only foes whose planned speed is > 0 request to pass).
double zipper_speed(const World& w, int self, int link, double dist, double via_len, double v_safe);

// Planning: follow the rearmost vehicle already on the foe's internal lane (it merges first).
double zipper_junction_leader_speed(const World& w, int self, int link, double dist, double v_safe);

}  // namespace fastsim
