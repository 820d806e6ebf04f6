// Priority junctions after SUMO 1.15's MSLink::opened / blockedByFoe with jmTimegapMinor = 1 s.
#include "sim/junctions/priority.hpp"

#include <algorithm>
#include <cmath>

#include "sim/junctions/approach.hpp"
#include "sim/models/braking.hpp"
#include "sim/junctions/crossing_leaders.hpp"
#include "sim/net/junction_conflicts.hpp"

namespace fastsim {
namespace {

constexpr double kTimegapMinor_s = 1.0;        // SUMO's jmTimegapMinor (MSLink::myLookaheadTime)
constexpr double kTimeToImpatience_s = 180.0;  // SUMO 1.15's --time-to-impatience

// A junction lane is occupied by a vehicle on it, or by one that came from it and whose back still
// hangs over it from the lane it leads to (SUMO's partial occupation; a vehicle that entered that lane
// from another junction lane hangs over that one).
bool lane_occupied(const World& w, int lane, int self) {
  double front = 0.0;
  return rearmost_occupant(w, lane, self, &front) >= 0;
}

// A Close conflict keeps our link shut while its lane is occupied, except by a vehicle whose back is
// past the crossing point by our lane's width (SUMO's link leaders ignore such a foe: pastTheCrossingPoint).
// The rearmost occupant has the rearmost back: if it is past, so are the others.
bool close_conflict_occupied(const World& w, const Link& lk, size_t k, int self) {
  const Conflict& c = lk.conflicts[k];
  double front = 0.0;
  const int f = rearmost_occupant(w, lk.blocking_lanes[k], self, &front);
  if (f < 0) return false;
  if (c.foe_m < 0.0 || c.own_m < 0.0) return true;  // the shapes do not cross: any occupant closes it
  return front - w.length_m[f] <= c.foe_m + w.net.lanes[lk.next_lane].width_m;
}

// The normal lane a lane leads to (itself when normal).
int lane_target(const Network& net, int lane) {
  return net.lanes[lane].internal ? net.links[net.lanes[lane].entered_by_link].target_lane : lane;
}

}  // namespace

double minor_arrival_speed(const VehicleType& t, double dt) {
  const double v_vis = safe_stop_speed_euler(kMinorVisibility_m, t.decel_mps2, 0.0, dt);
  return speed_after_distance(kMinorVisibility_m, v_vis, t.accel_mps2);
}

double minor_approach_speed(const VehicleType& t, double dist, double dt) {
  const double v_arr = minor_arrival_speed(t, dt);
  return speed_after_distance(std::max(0.0, dist - kMinorVisibility_m), v_arr, t.decel_mps2);
}

double priority_inside_speed(const World& w, int self, int link, double v_safe, bool* blocked_by_waiting) {
  const Lane& own = w.net.lanes[w.lane[self]];
  const int target = lane_target(w.net, w.lane[self]);
  const double my_merge = own.length_m - w.pos_m[self];
  const double min_gap = w.type_of(self).min_gap_m;
  // Waiting at a split left turn's internal junction, the merging vehicles beyond it are its approach
  // link's junction leaders (priority_speed), floored by stopping at that internal junction.
  const bool before_internal_junction =
      w.net.internal_junction_link(link) >= 0 && w.lane[self] == w.net.links[link].next_lane;
  const Link& lk = w.net.links[link];
  for (size_t k = 0; k < lk.blocking_lanes.size(); ++k) {
    const int lane = lk.blocking_lanes[k];
    if (before_internal_junction || lane == w.lane[self] || !merges_into(w.net, lane, target)) continue;
    const double len = w.net.lanes[lane].length_m;
    const bool follow_conflict = lk.conflicts[k].kind == ConflictKind::Follow;
    const double overlap_from = follow_conflict ? lk.conflicts[k].foe_m : len;
    const double own_overlap_from = follow_conflict ? lk.conflicts[k].own_m : own.length_m;
    // Every vehicle on (or with its back over) that lane that leads us by SUMO's order inside the
    // junction is followed by its back's distance to the merge point; one that leads but is not ahead
    // makes us stop (SUMO: the in-lapping leader occupies the lane ahead).
    auto consider = [&](int f, double back_on_lane) {
      if (f == self) return;
      const double back_dist = len - back_on_lane;  // from its back to the merge point
      // Nearer the merge point than our front and into the stretch where the lanes overlap, it is in our
      // way whatever the order (SUMO's inTheWay: past the conflict point of the two lanes).
      const double front_on_lane = back_on_lane + w.length_m[f];
      const bool in_the_way = front_on_lane > overlap_from && len - front_on_lane < my_merge;
      // Whoever is ahead in that stretch is not held by the one behind (else each waits for the other).
      const bool we_in_its_way = w.pos_m[self] > own_overlap_from && my_merge < len - front_on_lane;
      if (!in_the_way && (we_in_its_way || !foe_leads_inside(w, self, f, lane))) return;
      const double gap = my_merge - min_gap - back_dist;
      const double v_leader = junction_leader_speed(w, self, f, gap, -1.0, -w.pos_m[self]);
      if (blocked_by_long_waiter(w, f, v_leader)) *blocked_by_waiting = true;
      v_safe = std::min(v_safe, v_leader);
    };
    for (int f : w.lane_vehicles[lane]) consider(f, w.pos_m[f] - w.length_m[f]);
    for (int l : w.net.lanes[lane].links)
      for (int f : w.lane_vehicles[w.net.links[l].next_lane]) {
        if (w.pos_m[f] - w.length_m[f] >= 0.0) break;  // sorted back first: the rest are clear of it
        if (w.back_lane[f] == lane) consider(f, len + w.pos_m[f] - w.length_m[f]);
      }
  }
  // Vehicles crossing our path that entered before us (or are in our way) are braked for up to the
  // crossing point (the first internal lane of a link from a normal lane).
  if (w.lane[self] == w.net.links[link].next_lane && !w.net.lanes[w.net.links[link].from_lane].internal)
    v_safe = crossing_leaders_speed(w, self, link, -w.pos_m[self], v_safe, blocked_by_waiting);
  return v_safe;
}

bool priority_link_open(const World& w, int self, int link) {
  const Link& lk = w.net.links[link];
  const int target = w.net.links[link].target_lane;
  // Vehicles merging into our target lane are followed and crossing ones braked for (priority_speed),
  // not waited for; a left turn waiting at its internal junction, and any conflict of a link out of
  // one, close the link until they have left the conflict lane.
  for (size_t k = 0; k < lk.blocking_lanes.size(); ++k)
    if (lk.conflicts[k].kind == ConflictKind::Close && close_conflict_occupied(w, lk, k, self)) return false;
  if (lk.state != LinkState::Minor) return true;
  const double impatience = std::min(1.0, w.waiting_s[self] / kTimeToImpatience_s);
  for (int fl : lk.must_yield) {
    // A split left turn waiting at its internal junction (first internal lane) has not reached the
    // conflict lane yet but may move on in this very step: the minor link yields to it as to a vehicle
    // inside the junction (else both enter crossing lanes at once).
    for (int lane = w.net.links[fl].next_lane; w.net.lanes[lane].internal && !w.net.lanes[lane].links.empty();) {
      const int next = w.net.links[w.net.lanes[lane].links.front()].next_lane;
      if (!w.net.lanes[next].internal) break;
      if (lane_occupied(w, lane, self)) return false;
      lane = next;
    }
    const bool same_target = w.net.links[fl].target_lane == target;
    for (int f : w.lane_vehicles[w.net.links[fl].from_lane])
      if (f != self && w.approach_link[f] == fl && w.v_pass_mps[f] > 0.0 &&
          approach_windows_conflict(w, self, f, kTimegapMinor_s, same_target, impatience))
        return false;
  }
  return true;
}

// Junction leaders: vehicles inside the junction on lanes merging into our target lane are followed
// by their distance to the merge point (SUMO's link leaders).
double merge_leaders_speed(const World& w, int self, int link, double v_safe) {
  const int target = w.net.links[link].target_lane;
  const double my_merge = w.approach_dist_m[self] + w.net.internal_length(link);
  for (int lane : w.net.links[link].blocking_lanes) {
    if (!merges_into(w.net, lane, target)) continue;
    double front = 0.0;
    const int f = rearmost_occupant(w, lane, self, &front);
    if (f < 0) continue;
    const double foe_merge = w.net.lanes[lane].length_m - front;
    v_safe =
        std::min(v_safe, cf_follow_speed(w.cf_of(self), w.speed_mps[self], w.speed_mps[f], w.type_of(f).decel_mps2,
                                         my_merge - foe_merge - w.length_m[f], w.follow_v0(self), w.cfg.step_length_s));
  }
  return v_safe;
}

double priority_leave_cap(const World& w, int self) {
  const int link = w.approach_link[self];
  const Link& lk = w.net.links[link];
  double cap = merge_leaders_speed(w, self, link, kNoCap);
  if (!w.net.lanes[lk.from_lane].internal) cap = crossing_leaders_speed(w, self, link, w.approach_dist_m[self], cap);
  // The rearmost vehicle on our internal lane, followed from here.
  if (w.net.lanes[lk.next_lane].internal && !w.lane_vehicles[lk.next_lane].empty()) {
    const int f = w.lane_vehicles[lk.next_lane].front();
    if (f != self)
      cap = std::min(cap, cf_follow_speed(w.cf_of(self), w.speed_mps[self], w.speed_mps[f], w.type_of(f).decel_mps2,
                                          w.approach_dist_m[self] + w.pos_m[f] - w.length_m[f], w.follow_v0(self),
                                          w.cfg.step_length_s));
  }
  return cap;
}

double priority_speed(const World& w, int self, double v_safe) {
  const int link = w.approach_link[self];
  const double v_stop = w.approach_v_stop_mps[self];
  // Leaders inside the junction brake us at most down to stopping before our link (SUMO checks them at
  // the links out of internal lanes, each floored by the wait speed at the link before: "at least we can
  // drive up to the previous link and stop there"). A split left turn meets the merging ones only beyond
  // its internal junction, and v_safe already holds stopping there (plan_speeds).
  const double floor_before_link = std::min(v_safe, v_stop);
  if (w.net.internal_junction_link(link) < 0)
    v_safe = std::min(v_safe, std::max(merge_leaders_speed(w, self, link, v_safe), floor_before_link));
  if (!priority_link_open(w, self, link)) return std::min(v_safe, v_stop);
  // Open: vehicles crossing our path inside the junction bound the speed of passing (vLinkPass).
  if (!w.net.lanes[w.net.links[link].from_lane].internal)
    v_safe = std::min(v_safe, std::max(crossing_leaders_speed(w, self, link, w.approach_dist_m[self], v_safe),
                                       floor_before_link));
  // Open now, but a minor link's foes are not yet in sight (farther than the visibility distance): as
  // SUMO's processLinkApproaches, the vehicle stays ready to stop at it (vLinkWait) while it still can.
  const double dist = w.approach_dist_m[self], v = w.speed_mps[self], dt = w.cfg.step_length_s;
  const double b = w.type_of(self).decel_mps2;
  const bool can_brake = dist > brake_gap_euler(v, b, 0.0, dt) || v < b * dt;
  if (w.net.links[link].state == LinkState::Minor && dist > kMinorVisibility_m && can_brake)
    return std::min(v_safe, v_stop);
  return v_safe;
}

}  // namespace fastsim
