// Priority junctions after SUMO 1.15's MSLink::opened / blockedByFoe with jmTimegapMinor = 1 s.
#include "sim/priority.hpp"

#include <algorithm>

#include "sim/approach.hpp"

namespace fastsim {
namespace {

constexpr double kTimegapMinor_s = 1.0;     // SUMO's jmTimegapMinor (MSLink::myLookaheadTime)
constexpr double kMinorVisibility_m = 4.5;  // SUMO: a minor link's foes are visible from this close

// A junction lane is occupied by a vehicle on it, or by one whose back still hangs over it from the
// lane it leads to (SUMO's partial occupation).
bool lane_occupied(const World& w, int lane, int self) {
  for (int o : w.lane_vehicles[lane])
    if (o != self) return true;
  for (int l : w.net.lanes[lane].links)
    for (int o : w.lane_vehicles[w.net.links[l].next_lane]) {
      if (w.pos_m[o] - w.length_m[o] >= 0.0) break;  // sorted back first: the rest are clear too
      if (o != self) return true;
    }
  return false;
}

}  // namespace

int link_target_lane(const Network& net, int link) {
  int lane = net.links[link].next_lane;
  for (int guard = 0; guard < 8 && net.lanes[lane].internal && !net.lanes[lane].links.empty(); ++guard)
    lane = net.links[net.lanes[lane].links.front()].next_lane;
  return lane;
}

bool priority_link_open(const World& w, int self, int link) {
  const Link& lk = w.net.links[link];
  for (int lane : lk.blocking_lanes)
    if (lane_occupied(w, lane, self)) return false;
  if (lk.state != LinkState::Minor) return true;
  const int target = link_target_lane(w.net, link);
  for (int fl : lk.must_yield) {
    const bool same_target = link_target_lane(w.net, fl) == target;
    for (int f : w.lane_vehicles[w.net.links[fl].from_lane])
      if (f != self && w.approach_link[f] == fl && w.v_pass_mps[f] > 0.0 &&
          approach_windows_conflict(w, self, f, kTimegapMinor_s, same_target))
        return false;
  }
  return true;
}

double priority_speed(const World& w, int self, double v_safe) {
  const int link = w.approach_link[self];
  const double v_stop = w.approach_v_stop_mps[self];
  if (!priority_link_open(w, self, link)) return std::min(v_safe, v_stop);
  // An open minor link is only taken from close to the stop line (SUMO's visibility distance).
  if (w.net.links[link].state == LinkState::Minor && w.approach_dist_m[self] > kMinorVisibility_m)
    return std::min(v_safe, v_stop);
  return v_safe;
}

}  // namespace fastsim
