// Right of way at priority junctions (SUMO's MSLink::opened for major and minor links, with the
// internal junction of a main-road left turn). A link is closed while a vehicle occupies one of its
// blocking lanes (a foe already inside the junction); a minor link is also closed while a vehicle
// approaching one of its must-yield links has a time window within 1 s of its own. Approaching a minor
// link from beyond the visibility distance of 4.5 m, a vehicle slows just enough to be able to stop
// within that distance (SUMO's couldBrakeForMinor) and so arrives at the link at a moderate speed.
#pragma once
#include "sim/step/world.hpp"

namespace fastsim {

// Whether `link` is open for vehicle `self` now.
bool priority_link_open(const World& w, int self, int link);

// Junction decision for a vehicle approaching its announced priority link: v_safe, or the stop speed at
// the stop line when it must wait.
double priority_speed(const World& w, int self, double v_safe);

constexpr double kMinorVisibility_m = 4.5;  // SUMO: a minor link's foes are visible from this close

// The highest speed at which a vehicle may reach a minor link it cannot see past yet: able to stop
// within the visibility distance, then accelerating over it (SUMO's maxArrivalSpeed).
double minor_arrival_speed(const VehicleType& t, double dt);

// The highest speed now, `dist` before a minor link, that still reaches it at minor_arrival_speed.
double minor_approach_speed(const VehicleType& t, double dist, double dt);

// The leaders inside the junction bound the speed a vehicle announces for leaving its link: the speed
// it could follow them at from its current speed (SUMO's adaptLeaveSpeed with each junction leader's
// vsafe, which includes the step's acceleration bound: a standing vehicle with a merging vehicle inside
// announces a slow crossing, so a long window). kNoCap when there are none.
double priority_leave_cap(const World& w, int self);

// Planning, inside a priority junction on the internal lane entered by `link`: follow the vehicle ahead
// on a lane merging into the same target lane, by distance to the merge point (SUMO's link leaders).
// *blocked_by_waiting becomes true when a junction leader that has waited over 5 s stops us.
double priority_inside_speed(const World& w, int self, int link, double v_safe, bool* blocked_by_waiting);

}  // namespace fastsim
