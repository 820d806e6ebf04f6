// Link leaders on crossing internal lanes after SUMO 1.15 (see crossing_leaders.hpp).
#include "sim/crossing_leaders.hpp"

#include <algorithm>
#include <limits>

namespace fastsim {
namespace {

constexpr double kPositionEps_m = 0.1;      // SUMO's POSITION_EPS
constexpr double kHaltingSpeed_mps = 0.1;   // SUMO_const_haltingSpeed

// Inside the junction the vehicle that entered first goes first (SUMO's isLeader by junction entry
// time); in the same step the link that does not yield, then the lower link index.
bool foe_leads_inside(const World& w, int self, int own_link, int foe, int foe_lane) {
  if (w.junction_entry_s[foe] != w.junction_entry_s[self]) return w.junction_entry_s[foe] < w.junction_entry_s[self];
  const int foe_link = w.net.lanes[foe_lane].entered_by_link;
  const bool own_minor = w.net.links[own_link].state == LinkState::Minor;
  const bool foe_minor = w.net.links[foe_link].state == LinkState::Minor;
  if (own_minor != foe_minor) return own_minor;
  return foe_link < own_link;
}

}  // namespace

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

double crossing_leaders_speed(const World& w, int self, int link, double dist_to_link, double v_pass) {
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
        if (!in_the_way && !foe_leads_inside(w, self, link, f, foe_lane)) return;
      }
      const double gap = dist_to_crossing - w.type_of(self).min_gap_m - back_dist - own_width;
      v_pass = std::min(v_pass, junction_leader_speed(w, self, f, gap, dist_to_crossing, dist_to_link));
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
