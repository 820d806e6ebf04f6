// Approach announcements at junction links and their time windows (SUMO's ApproachingVehicleInformation):
// every vehicle announces, for the next link ahead that needs a decision, when it arrives and leaves and
// at which speeds; junction decisions compare these windows.
#pragma once
#include "sim/world.hpp"

namespace fastsim {

// SUMO's MSCFModel::getMinimalArrivalTime: time to cover `dist` from speed v reaching `arrival_speed`
// (accelerating or braking as late as possible, then cruising; cruising at least at 0.1 m/s).
double minimal_arrival_time_s(double dist, double v, double arrival_speed, double accel, double decel);

// Planning: announces the vehicle's approach to its next decision link, zipper or priority (SUMO's
// setApproaching): arrival speed from the speed planned so far `v_link` accelerating over the distance, bounded by the
// lane's limit and by `link_cap` (the follow speeds of leaders before the link: a queued vehicle arrives at its current
// pace), the minimal arrival time, and leave time and speed over the internal lane.
void announce_approach(World& w, int self, double v_link, double link_cap);

// SUMO's blockedByFoe: whether foe f's announced window conflicts with self's, given the junction's
// look-ahead (1 s at priority links, 4 s at zipper links); following or leading a foe only conflicts
// when both enter the same lane (then within the look-ahead or at speeds that could not be braked for).
// `impatience` in [0, 1] (SUMO: waiting time / 180 s) makes the foe's arrival later if it could stop.
bool approach_windows_conflict(const World& w, int self, int f, double lookahead_s, bool same_target,
                               double impatience = 0.0);

}  // namespace fastsim
