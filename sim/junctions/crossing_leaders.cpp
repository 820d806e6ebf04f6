// Link leaders on crossing internal lanes after SUMO 1.15 (see crossing_leaders.hpp).
#include "sim/junctions/crossing_leaders.hpp"

#include <algorithm>
#include <limits>
#include <string>

namespace fastsim {
namespace {

constexpr double kPositionEps_m = 0.1;      // SUMO's POSITION_EPS
constexpr double kHaltingSpeed_mps = 0.1;   // SUMO_const_haltingSpeed

// The link by which the vehicle on `lane` entered its junction (from a normal lane).
int entry_link_of(const Network& net, int lane) {
  int link = net.lanes[lane].entered_by_link;
  for (int guard = 0; guard < 8 && net.lanes[net.links[link].from_lane].internal; ++guard)
    link = net.lanes[net.links[link].from_lane].entered_by_link;
  return link;
}

bool responds(const Link& link, int foe_link) {
  return std::find(link.responds_to.begin(), link.responds_to.end(), foe_link) != link.responds_to.end();
}

}  // namespace

bool blocked_by_long_waiter(const World& w, int leader, double v_leader) {
  constexpr double kJunctionBlockage_s = 5.0;  // SUMO's JUNCTION_BLOCKAGE_TIME
  return v_leader < kHaltingSpeed_mps && w.waiting_s[leader] > kJunctionBlockage_s;
}

bool foe_leads_inside(const World& w, int self, int foe, int foe_lane) {
  if (w.lane[foe] != foe_lane || !w.net.lanes[foe_lane].internal) return true;  // only its back is inside
  const int own_entry = entry_link_of(w.net, w.lane[self]), foe_entry = entry_link_of(w.net, foe_lane);
  const Link &own = w.net.links[own_entry], &fl = w.net.links[foe_entry];
  // A vehicle that withdrew its request inside no longer counts its entry (SUMO: SUMOTime_MAX).
  auto entry = [&](int v) { return w.entry_yielded[v] ? kNotYet_s : w.junction_entry_s[v]; };
  auto conflict_entry = [&](int v) { return w.entry_yielded[v] ? kNotYet_s : w.conflict_entry_s[v]; };
  double ego_t = conflict_entry(self), foe_t = entry(foe);
  if (own.from_lane == fl.from_lane) {  // from the same lane: who entered first (never yielded)
    ego_t = w.junction_entry_s[self];
    foe_t = w.junction_entry_s[foe];
  } else {
    const bool response = own.has_priority != fl.has_priority ? !own.has_priority : responds(own, foe_entry);
    const bool response2 = own.has_priority != fl.has_priority ? !fl.has_priority : responds(fl, own_entry);
    if (!response) {  // we have the right of way: its entry into the conflict area against ours into the junction
      foe_t = conflict_entry(foe);
      ego_t = entry(self);
    } else if (response2) {  // both yield: who reached the conflict area first
      foe_t = conflict_entry(foe);
    }
  }
  if (ego_t != foe_t) return ego_t > foe_t;
  // Same time: the faster one first, then SUMO's order of the ids (strings, as SUMO compares them).
  if (w.speed_mps[self] != w.speed_mps[foe]) return w.speed_mps[self] < w.speed_mps[foe];
  return std::to_string(w.trip[self]) < std::to_string(w.trip[foe]);
}

double junction_leader_speed(const World& w, int self, int leader, double gap, double dist_to_crossing,
                             double dist_to_link) {
  const CarFollowParams& p = w.cf_of(self);
  const double v = w.speed_mps[self], v0 = w.follow_v0(self), dt = w.cfg.step_length_s;
  const double min_gap = w.type_of(self).min_gap_m;
  double v_safe = 0.0;  // SUMO's Euler update starts from 0
  if (gap >= 0.0)
    v_safe = cf_follow_speed(p, v, w.speed_mps[leader], w.type_of(leader).decel_mps2, gap + min_gap, v0, dt);
  else  // it occupies the crossing already: stop before entering our internal lane
    v_safe = cf_stop_speed(p, v, std::max(0.0, dist_to_link - kPositionEps_m), v0, dt, false);
  if (dist_to_crossing >= 0.0) {
    // Reach the crossing point just after the leader has passed it, but never beyond minGap before it.
    const double v_stop = cf_stop_speed(p, v, std::max(0.0, dist_to_crossing - min_gap), v0, dt, false);
    const double leader_dist = dist_to_crossing - gap;
    const double past_s = leader_dist / std::max(w.speed_mps[leader], kHaltingSpeed_mps);
    const double v_final = std::max(v, 2.0 * (dist_to_crossing - min_gap) / past_s - v);
    const double v2 = v + (v_final - v) / past_s * dt;
    v_safe = std::max(v_safe, std::min(v2, v_stop));
  }
  return v_safe;
}

double crossing_leaders_speed(const World& w, int self, int link, double dist_to_link, double v_pass,
                              bool* blocked_by_waiting) {
  const Link& lk = w.net.links[link];
  const bool on_junction = dist_to_link <= 0.0;
  const double own_width = w.net.lanes[lk.next_lane].width_m;
  for (size_t k = 0; k < lk.blocking_lanes.size(); ++k) {
    const Conflict& c = lk.conflicts[k];
    if (c.kind != ConflictKind::Cross) continue;
    const int foe_lane = lk.blocking_lanes[k];
    const Lane& fl = w.net.lanes[foe_lane];
    const double dist_to_crossing = dist_to_link + c.own_m;
    if (dist_to_crossing + fl.width_m < 0.0) continue;  // we are past the crossing point
    // Its vehicles, and those whose back still hangs over it from the lane it leads to.
    auto consider = [&](int f, double back_on_foe_lane) {
      if (f == self) return;
      const double back_dist = c.foe_m - back_on_foe_lane;
      if (back_dist + own_width < 0.0) return;  // it has cleared the crossing point
      const bool in_the_way = dist_to_crossing > 0.0 && back_dist < w.length_m[f];
      if (on_junction) {
        if (dist_to_crossing < -kPositionEps_m && !in_the_way) return;  // we are in the conflict area
        if (!in_the_way && !foe_leads_inside(w, self, f, foe_lane)) return;
      }
      const double gap = dist_to_crossing - w.type_of(self).min_gap_m - back_dist - own_width;
      const double v_leader = junction_leader_speed(w, self, f, gap, dist_to_crossing, dist_to_link);
      if (blocked_by_waiting && on_junction && blocked_by_long_waiter(w, f, v_leader)) *blocked_by_waiting = true;
      v_pass = std::min(v_pass, v_leader);
    };
    for (int f : w.lane_vehicles[foe_lane]) consider(f, w.pos_m[f] - w.length_m[f]);
    for (int l : fl.links)
      for (int f : w.lane_vehicles[w.net.links[l].next_lane]) {
        if (w.pos_m[f] - w.length_m[f] >= 0.0) break;  // sorted back first: the rest are clear of it
        if (w.back_lane[f] == foe_lane) consider(f, fl.length_m + w.pos_m[f] - w.length_m[f]);
      }
  }
  return v_pass;
}

}  // namespace fastsim
