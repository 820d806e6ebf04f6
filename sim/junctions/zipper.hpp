// Zipper merging (SUMO 1.15's MSLink::getZipperSpeed): two lanes merging into one take turns without a
// stop line. Vehicles approaching a zipper link adapt to every foe approaching the other merging link
// that arrives first, spreading the deceleration over the time to the link.
#pragma once
#include "sim/junctions/approach.hpp"
#include "sim/step/world.hpp"

namespace fastsim {

// SUMO's unsafeLinkAhead: after changing to `target`, the vehicle would reach that lane's zipper link within
// its braking distance (and 100 m) while a foe's approach window there conflicts with its own.
bool zipper_unsafe_after_change(const World& w, int self, int target);

// Whether zipper_speed may slow vehicle `self` if it were on `lane`: the lane's link on its route is a
// zipper and `self` within the link's visibility (where its approach is announced).
bool zipper_may_brake_on(const World& w, int self, int lane);

// Junction decision for a vehicle `dist` before zipper `link`: the speed that keeps the merge order with
// the foes approaching the other link whose announced time windows conflict with its own (SUMO's
// blockedByFoe with the 4 s zipper look-ahead; only foes whose planned speed is > 0 request to pass).
double zipper_speed(const World& w, int self, int link, double dist, double v_safe);

// Planning: follow the rearmost vehicle already on the foe's internal lane (it merges first).
double zipper_junction_leader_speed(const World& w, int self, int link, double dist, double v_safe);

}  // namespace fastsim
