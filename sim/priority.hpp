// Right of way at priority junctions (SUMO's MSLink::opened for major and minor links, with the
// internal junction of a main-road left turn). A link is closed while a vehicle occupies one of its
// blocking lanes (a foe already inside the junction); a minor link is also closed while a vehicle
// approaching one of its must-yield links has a time window within 1 s of its own. A vehicle on a minor
// link approaches as if it had to stop and passes only from within the visibility distance of 4.5 m.
#pragma once
#include "sim/world.hpp"

namespace fastsim {

// Whether `link` is open for vehicle `self` now.
bool priority_link_open(const World& w, int self, int link);

// Junction decision for a vehicle approaching its announced priority link: v_safe, or the stop speed at
// the stop line when it must wait.
double priority_speed(const World& w, int self, double v_safe);

// The normal lane a link leads to (after its internal lanes).
int link_target_lane(const Network& net, int link);

}  // namespace fastsim
