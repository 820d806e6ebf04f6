// Vehicles crossing our path inside a junction (SUMO 1.15's link leaders on crossing internal lanes:
// MSLink::getLeaderInfo, MSVehicle::checkLinkLeader and adaptToJunctionLeader). A vehicle on a lane
// that crosses ours and has not cleared the crossing point bounds our speed: we may go on towards the
// point so as to arrive just after it has passed, and at worst stop minGap before the point. They do
// not close the link: a minor vehicle whose gap in the main road is good enters the junction while a
// foe is still crossing ahead of it, and waits inside if it must.
#pragma once
#include "sim/step/world.hpp"

namespace fastsim {

// The speed bound from the crossing leaders of `link` for vehicle `self`, `dist_to_link` from the start
// of the link's internal lane (<= 0 once on it: then only the foes that entered the junction before us,
// or that are in our way, lead).
// *blocked_by_waiting (if given) becomes true when, on the junction, a leader that has waited over 5 s
// stops us (see blocked_by_long_waiter).
double crossing_leaders_speed(const World& w, int self, int link, double dist_to_link, double v_pass,
                              bool* blocked_by_waiting = nullptr);

// SUMO's JUNCTION_BLOCKAGE_TIME: a junction leader that holds us at a standstill (v_leader, the speed it
// allows us) and has itself waited over 5 s makes us withdraw our request inside the junction, so that
// we stop counting as anyone's leader there (which breaks a circle of vehicles waiting for each other).
bool blocked_by_long_waiter(const World& w, int leader, double v_leader);

// Inside the junction, whether foe f (on or hanging over junction lane `foe_lane`) leads `self`
// (SUMO's MSVehicle::isLeader): from the same lane, the one that entered first; else the one with the
// right of way by the junction logic counts from its entry into the junction, the yielding one from its
// entry into the conflict area, and the earlier goes first; ties by speed, then by id. A vehicle whose
// front has left the junction always leads.
bool foe_leads_inside(const World& w, int self, int foe, int foe_lane);

// SUMO's adaptToJunctionLeader for one leader: `dist_to_crossing` from our front to the crossing point,
// `gap` the net gap on the superimposed lanes (our distance to the point less minGap, the leader's back
// distance to it and the width it needs), `dist_to_link` as above. Exposed for the hand-value tests.
double junction_leader_speed(const World& w, int self, int leader, double gap, double dist_to_crossing,
                             double dist_to_link);

// The rearmost vehicle occupying a junction lane other than `self`: the first one on it, or on an
// empty lane one whose back still hangs over it from the lane it leads to (SUMO's partial occupation,
// which its link leaders count). -1 if none; *front_m is its front in that lane's coordinates (beyond
// the lane's length for a partial occupant).
inline int rearmost_occupant(const World& w, int lane, int self, double* front_m) {
  for (int f : w.lane_vehicles[lane])
    if (f != self) {
      *front_m = w.pos_m[f];
      return f;
    }
  const Lane& l = w.net.lanes[lane];
  for (int link : l.links)
    for (int f : w.lane_vehicles[w.net.links[link].next_lane]) {
      if (w.pos_m[f] - w.length_m[f] >= 0.0) break;  // sorted back first: the rest are clear of it
      if (f != self && w.back_lane[f] == lane) {
        *front_m = l.length_m + w.pos_m[f];
        return f;
      }
    }
  return -1;
}

// Vehicles on the internal lanes of the other links from our lane that have not yet passed the point
// where those lanes part from ours (SUMO's same-source link leaders): followed on the superimposed
// lanes, by our distance to that point less theirs (the rearmost one of each lane). Calls
// follow(bumper_gap, leader); `dist_to_link` as above.
template <class Follow>
void for_each_sibling_leader(const World& w, int self, int link, double dist_to_link, Follow&& follow) {
  for (const Sibling& sb : w.net.links[link].siblings) {
    if (dist_to_link + sb.own_m < 0.0) continue;  // we are past the divergence point
    double front = 0.0;
    const int f = rearmost_occupant(w, sb.lane, self, &front);
    if (f < 0) continue;
    const double back_dist = sb.foe_m - (front - w.length_m[f]);
    if (back_dist < 0.0) continue;  // it has parted from our lane, and so have those ahead of it
    follow(dist_to_link + sb.own_m - back_dist, f);
  }
}

}  // namespace fastsim
