// Zipper merging after SUMO 1.15's MSLink::getZipperSpeed.
#include "sim/junctions/zipper.hpp"

#include <algorithm>
#include <cmath>

#include "sim/junctions/approach.hpp"

namespace fastsim {
namespace {

constexpr double kZipperAdaptTime_s = 10.0;  // SUMO: foes are ignored beyond 10 s and 100 m of the link
constexpr double kZipperLookahead_s = 4.0;   // SUMO: myLookaheadTimeZipper for time-window conflicts

// SUMO's couldBrakeForLeader: the follower is behind and could brake for 1 s to stay behind.
bool could_brake_for(double follow_dist, double leader_dist, double v_follow, double b_follow, double v_leader) {
  return follow_dist > leader_dist && follow_dist - leader_dist > v_follow - b_follow - v_leader;
}

// Whether vehicle f on `lane` may have announced the link at the lane's end: a zipper link is announced
// only within the zipper visibility (plan_speeds, same distance expression), so going from the front
// backwards every vehicle after the first one beyond it is too far as well.
bool announced_within_visibility(const World& w, int f, int lane) {
  return !(w.net.lanes[lane].length_m - w.pos_m[f] > w.cfg.zipper_visibility_m);
}

}  // namespace

bool zipper_unsafe_after_change(const World& w, int self, int target) {
  if (w.approach_link[self] < 0) return false;  // no approach announced (SUMO: no drive item, no check)
  const int link = w.routes.step(w.route[self], target).link;
  if (link < 0 || w.net.links[link].state != LinkState::Zipper) return false;
  const double seen = w.net.lanes[target].length_m - w.pos_m[self];
  const VehicleType& t = w.type_of(self);
  const double v = w.speed_mps[self];
  if (seen >= w.cfg.zipper_visibility_m || seen >= v * v / (2.0 * t.decel_mps2)) return false;
  const int foe_link = w.net.links[link].foes.front();
  const int foe_lane = w.net.links[foe_link].from_lane;
  const std::vector<int>& on_foe_lane = w.lane_vehicles[foe_lane];
  for (auto it = on_foe_lane.rbegin(); it != on_foe_lane.rend(); ++it) {
    const int f = *it;
    if (!announced_within_visibility(w, f, foe_lane)) break;
    if (f != self && w.approach_link[f] == foe_link && w.v_pass_mps[f] > 0.0 &&
        approach_windows_conflict(w, self, f, kZipperLookahead_s, true))
      return true;
  }
  return false;
}

bool zipper_may_brake_on(const World& w, int self, int lane) {
  const int link = w.routes.step(w.route[self], lane).link;
  if (link < 0 || w.net.links[link].state != LinkState::Zipper) return false;
  // plan_speeds announces a zipper (the only way to reach zipper_speed) within the visibility only.
  return w.net.lanes[lane].length_m - w.pos_m[self] <= w.cfg.zipper_visibility_m;
}

double zipper_speed(const World& w, int self, int link, double dist, double v_safe) {
  const double dt = w.cfg.step_length_s;
  const Link& lk = w.net.links[link];
  const int foe_link = lk.foes.front();
  const Link& foe = w.net.links[foe_link];
  const VehicleType& t = w.type_of(self);
  const CarFollowParams& p = w.cf_of(self);
  const double v = w.speed_mps[self];
  const double v_max = w.max_speed(self);
  const double v0 = w.follow_v0(self);
  const double t_ego = w.approach_arrival_s[self];
  if (t_ego > kZipperAdaptTime_s && dist > w.cfg.zipper_visibility_m) return v_safe;
  const double v_end_ego = std::min(v_max, speed_after_distance(dist, v, t.accel_mps2));
  const int foe_lane = foe.from_lane;
  const std::vector<int>& approaching = w.lane_vehicles[foe_lane];
  for (auto it = approaching.rbegin(); it != approaching.rend(); ++it) {
    const int f = *it;
    if (!announced_within_visibility(w, f, foe_lane)) break;
    // Only foes that announced an approach to the other link and request to pass (planned speed > 0).
    if (w.arrived[f] || w.approach_link[f] != foe_link || w.v_pass_mps[f] <= 0.0) continue;
    const VehicleType& ft = w.type_of(f);
    if (!approach_windows_conflict(w, self, f, kZipperLookahead_s, true)) continue;
    const double t_foe = w.approach_arrival_s[f];
    const double foe_dist = w.approach_dist_m[f];
    const double u = w.speed_mps[f];
    // Ignore foes that arrive after us (unless ahead and easy to brake for), foes behind us that can
    // brake for us, and resolve exact ties by lane index.
    if ((t_foe > t_ego && !could_brake_for(dist, foe_dist, v, t.decel_mps2, u)) ||
        could_brake_for(foe_dist, dist, u, ft.decel_mps2, v) ||
        (t_foe == t_ego && foe_dist == dist && w.net.lanes[w.lane[self]].index < w.net.lanes[foe_lane].index))
      continue;
    const double u_end = std::min(w.max_speed(f), speed_after_distance(foe_dist, u, ft.accel_mps2));
    const double u_avg = 0.5 * (u + u_end);
    const double tf = std::max(1.0, std::ceil(foe_dist / std::max(kIdmNumericalEps, u_avg) / dt) * dt);
    // SUMO 1.15: vEnd = min(vMax, vAccel, max(uEnd, vDecel)), with vDecel from estimateSpeedAfterDistance
    // at +decel (as written there, so it is never below vAccel and the foe's speed never lowers vEnd).
    const double v_decel = speed_after_distance(dist, v, t.decel_mps2);
    const double v_end = std::min(v_end_ego, std::max(u_end, v_decel));
    const double v_avg = 0.5 * (v + v_end);
    const double te = std::max(1.0, std::ceil(dist / std::max(kIdmNumericalEps, v_avg) / dt) * dt);
    const double net_gap = dist - w.length_m[f] - t.min_gap_m - foe_dist;
    const double safe_gap = cf_secure_gap(p, v_end, u_end, ft.decel_mps2, dt);
    const double delta_gap = net_gap + tf * u_avg - safe_gap - v_avg * tf;
    const double v_safe_gap = v + 2.0 * delta_gap / (tf * tf) * dt;
    const double v_follow = cf_follow_speed(p, v, u, ft.decel_mps2, net_gap + t.min_gap_m, v0, dt);
    const double wgt = std::min(1.0, te / 10.0);
    const double max_decel = wgt * t.decel_mps2 + (1.0 - wgt) * t.emergency_decel_mps2;
    const double v_zipper = std::max({v_follow, v - max_decel * dt, wgt * v_safe_gap + (1.0 - wgt) * v_follow});
    v_safe = std::min(v_safe, v_zipper);
  }
  return v_safe;
}

double zipper_junction_leader_speed(const World& w, int self, int link, double dist, double v_safe) {
  const Link& foe = w.net.links[w.net.links[link].foes.front()];
  const std::vector<int>& on_via = w.lane_vehicles[foe.next_lane];
  if (on_via.empty()) return v_safe;
  const int f = on_via.front();  // the rearmost vehicle inside the junction on the foe lane
  const double via_len = w.net.lanes[w.net.links[link].next_lane].length_m;
  const double foe_merge = w.net.lanes[foe.next_lane].length_m - w.pos_m[f];
  const double gap = dist + via_len - foe_merge - w.length_m[f];
  const double v0 = w.follow_v0(self);
  return std::min(v_safe, cf_follow_speed(w.cf_of(self), w.speed_mps[self], w.speed_mps[f], w.type_of(f).decel_mps2,
                                          gap, v0, w.cfg.step_length_s));
}

}  // namespace fastsim
