// Phase 1: speed planning from the previous state (SUMO's planMove).
#include <algorithm>
#include <cmath>

#include "sim/phases.hpp"

namespace fastsim {
namespace {

constexpr double kZipperAdaptTime_s = 10.0;  // SUMO: foes are ignored beyond 10 s and 100 m of the link
constexpr double kZipperLookahead_s = 4.0;   // SUMO: myLookaheadTimeZipper for time-window conflicts

// Time to cover `dist` accelerating from v towards v_max (SUMO's estimate via the average speed).
double arrival_time_s(double dist, double v, double v_max, double accel, double* v_end) {
  *v_end = std::min(v_max, std::sqrt(v * v + 2.0 * accel * dist));
  return dist / std::max(kIdmNumericalEps, 0.5 * (v + *v_end));
}

// SUMO's couldBrakeForLeader: the follower is behind and could brake for 1 s to stay behind.
bool could_brake_for(double follow_dist, double leader_dist, double v_follow, double b_follow, double v_leader) {
  return follow_dist > leader_dist && follow_dist - leader_dist > v_follow - b_follow - v_leader;
}

// Zipper merging (SUMO's MSLink::getZipperSpeed): adapt to every foe approaching the other merging link
// that will arrive first, spreading the needed deceleration over the time to the link; follow vehicles
// already on the foe's internal lane. `dist` is our distance to the link, `via_len` our internal lane.
double zipper_speed(const World& w, int self, int link, double dist, double via_len, double v_safe) {
  const double dt = w.cfg.step_length_s;
  const Link& lk = w.net.links[link];
  const int foe_link = lk.foes.front();
  const Link& foe = w.net.links[foe_link];
  const VehicleType& t = w.type_of(self);
  const IdmParams& p = w.idm_of(self);
  const double v = w.speed_mps[self];
  const double v_max = w.max_speed(self);
  const double v0 = std::min(v_max, w.speed_cap_mps[self]);
  double v_end_ego = 0.0;
  const double t_ego = arrival_time_s(dist, v, v_max, t.accel_mps2, &v_end_ego);
  // Vehicles already inside the junction on the foe's internal lane: follow the rearmost if it merges first.
  const std::vector<int>& on_via = w.lane_vehicles[foe.next_lane];
  if (!on_via.empty()) {
    const int f = on_via.front();
    const double foe_merge = w.net.lanes[foe.next_lane].length_m - w.pos_m[f];
    const double gap = dist + via_len - foe_merge - w.length_m[f];
    v_safe = std::min(v_safe, idm_next_speed(p, v, w.speed_mps[f], gap, v0, dt, true));
  }
  if (t_ego > kZipperAdaptTime_s && dist > w.cfg.zipper_visibility_m) return v_safe;
  const int foe_lane = foe.from_lane;
  const double foe_lane_len = w.net.lanes[foe_lane].length_m;
  const std::vector<int>& approaching = w.lane_vehicles[foe_lane];
  for (auto it = approaching.rbegin(); it != approaching.rend(); ++it) {
    const int f = *it;
    if (w.arrived[f] || w.routes.step(w.route[f], foe_lane).link != foe_link) continue;
    const double foe_dist = foe_lane_len - w.pos_m[f];
    if (foe_dist > std::max(w.cfg.zipper_visibility_m, dist + w.cfg.zipper_visibility_m)) break;
    const VehicleType& ft = w.type_of(f);
    const double u = w.speed_mps[f];
    const double u_max = w.max_speed(f);
    double u_end = 0.0;
    const double t_foe = arrival_time_s(foe_dist, u, u_max, ft.accel_mps2, &u_end);
    // SUMO collects a foe only when the junction time windows come within the zipper look-ahead.
    const double ego_leave = t_ego + (via_len + w.length_m[self]) / std::max(kIdmNumericalEps, v_end_ego);
    const double foe_leave = t_foe + (w.net.lanes[foe.next_lane].length_m + w.length_m[f]) / std::max(kIdmNumericalEps, u_end);
    const bool windows_close = foe_leave < t_ego ? t_ego - foe_leave < kZipperLookahead_s : t_foe <= ego_leave + kZipperLookahead_s;
    if (!windows_close) continue;
    const bool foe_later = t_foe > t_ego;
    if ((foe_later && !could_brake_for(dist, foe_dist, v, t.decel_mps2, u)) ||
        could_brake_for(foe_dist, dist, u, ft.decel_mps2, v) ||
        (t_foe == t_ego && foe_dist == dist && w.net.lanes[w.lane[self]].index < w.net.lanes[foe_lane].index))
      continue;
    const double u_avg = 0.5 * (u + u_end);
    const double tf = std::max(1.0, std::ceil(foe_dist / std::max(kIdmNumericalEps, u_avg) / dt) * dt);
    const double v_end = std::min(v_end_ego, u_end);
    const double v_avg = 0.5 * (v + v_end);
    const double te = std::max(1.0, std::ceil(dist / std::max(kIdmNumericalEps, v_avg) / dt) * dt);
    const double net_gap = dist - w.length_m[f] - t.min_gap_m - foe_dist;
    const double safe_gap = idm_secure_gap(p, v_end, u_end);
    const double delta_gap = net_gap + tf * u_avg - safe_gap - v_avg * tf;
    const double v_safe_gap = v + 2.0 * delta_gap / (tf * tf) * dt;
    const double v_follow = idm_next_speed(p, v, u, net_gap + t.min_gap_m, v0, dt, true);
    const double wgt = std::min(1.0, te / 10.0);
    const double max_decel = wgt * t.decel_mps2 + (1.0 - wgt) * t.emergency_decel_mps2;
    const double v_zipper = std::max({v_follow, v - max_decel * dt, wgt * v_safe_gap + (1.0 - wgt) * v_follow});
    v_safe = std::min(v_safe, v_zipper);
  }
  return v_safe;
}

// Already on a zipper's internal lane: follow the vehicle on the foe internal lane that is closest
// behind the merge point among those that merge before us.
double zipper_inside_speed(const World& w, int self, int link, double v_safe) {
  const Link& foe = w.net.links[w.net.links[link].foes.front()];
  const double my_merge = w.net.lanes[w.lane[self]].length_m - w.pos_m[self];
  const double foe_len = w.net.lanes[foe.next_lane].length_m;
  const bool foe_first_on_tie = foe.request_index < w.net.links[link].request_index;
  for (int f : w.lane_vehicles[foe.next_lane]) {  // back first: largest distance to the merge first
    const double d = foe_len - w.pos_m[f];
    if (d > my_merge || (d == my_merge && !foe_first_on_tie)) continue;
    const double v0 = std::min(w.max_speed(self), w.speed_cap_mps[self]);
    return std::min(v_safe, idm_next_speed(w.idm_of(self), w.speed_mps[self], w.speed_mps[f],
                                           my_merge - d - w.length_m[f], v0, w.cfg.step_length_s, true));
  }
  return v_safe;
}

}  // namespace

void plan_speeds(World& w) {
  const double dt = w.cfg.step_length_s;
  for (int i = 0; i < w.capacity; ++i) {
    if (!w.alive[i]) continue;
    const VehicleType& type = w.type_of(i);
    const IdmParams& p = w.idm_of(i);
    const int lane = w.lane[i];
    const double v = w.speed_mps[i];
    const double v_max = w.max_speed(i);
    const double v0 = std::min(v_max, w.speed_cap_mps[i]);
    const double comfortable_floor = std::max(0.0, v - type.decel_mps2 * dt);

    double v_pass = idm_free_speed(p, v, v0, dt);
    if (w.speed_cap_mps[i] < v) v_pass = std::max(v_pass, comfortable_floor);  // a cap brakes comfortably
    double v_stop_at_link = kNoCap;
    int wait_link = -1;
    auto follow = [&](double gap, double v_lead) { return idm_next_speed(p, v, v_lead, gap, v0, dt, true); };

    auto zipper = [&](int link, double dist_to_link) {
      v_pass = zipper_speed(w, i, link, dist_to_link, w.net.lanes[w.net.links[link].next_lane].length_m, v_pass);
    };
    // Already on a zipper's internal lane: keep the merge order up to the merge point.
    const int entered_by = w.net.lanes[lane].entered_by_link;
    if (entered_by >= 0 && w.net.links[entered_by].state == LinkState::Zipper)
      v_pass = zipper_inside_speed(w, i, entered_by, v_pass);

    const std::vector<int>& lv = w.lane_vehicles[lane];
    const int k = w.rank[i];
    const bool has_lane_leader = k + 1 < static_cast<int>(lv.size());
    if (has_lane_leader) {
      const int j = lv[k + 1];
      v_pass = std::min(v_pass, follow(w.pos_m[j] - w.length_m[j] - w.pos_m[i], w.speed_mps[j]));
      // The leader shields us from lane ends and links, but not from zipper foes that merge between us.
      const RouteStep& st = w.routes.step(w.route[i], lane);
      const double seen = w.net.lanes[lane].length_m - w.pos_m[i];
      if (st.link >= 0 && w.net.links[st.link].state == LinkState::Zipper && seen <= w.cfg.zipper_visibility_m)
        zipper(st.link, seen);
    } else {
      // Walk the route ahead: lane ends, links, the first vehicle on a later lane.
      const double look_ahead =
          std::max(v_max * dt + brake_gap_euler(v_max, type.decel_mps2, type.tau_s, dt), w.cfg.zipper_visibility_m);
      double seen = w.net.lanes[lane].length_m - w.pos_m[i];
      int cur = lane;
      while (true) {
        const RouteStep& st = w.routes.step(w.route[i], cur);
        if (st.next_lane == kRouteExit) break;
        if (st.next_lane < 0) {  // dead end for this route: stop at the lane end and wait to change lanes
          v_pass = std::min(v_pass, idm_stop_speed(p, v, seen, v0, dt));
          break;
        }
        const Link& link = w.net.links[st.link];
        const int next = st.next_lane;
        if (w.link_red[st.link] && wait_link < 0) {
          constexpr double kStoplineGap_m = 1.0;  // SUMO's jmStoplineGap for major / signalled links
          wait_link = st.link;
          v_stop_at_link = idm_stop_speed(p, v, seen - kStoplineGap_m, v0, dt);
        }
        if (link.state == LinkState::Zipper && seen <= w.cfg.zipper_visibility_m)
          zipper(st.link, seen);
        // A slower lane ahead: arrive there at its limit (braking with decel over the distance seen).
        const double v_lim_next = w.net.lanes[next].speed_mps * w.speed_factor[i];
        if (v_lim_next < v) v_pass = std::min(v_pass, std::sqrt(v_lim_next * v_lim_next + 2.0 * type.decel_mps2 * seen));
        const std::vector<int>& nv = w.lane_vehicles[next];
        if (!nv.empty()) {
          const int j = nv.front();
          v_pass = std::min(v_pass, follow(seen + w.pos_m[j] - w.length_m[j], w.speed_mps[j]));
          break;
        }
        seen += w.net.lanes[next].length_m;
        cur = next;
        if (seen > look_ahead) break;
      }
    }
    // An urgent lane changer asked us to open a gap: blend its request by our cooperativeness.
    if (w.coop_speed_mps[i] < kNoCap) {
      const double c = type.lc_cooperative;
      v_pass = std::min(v_pass, std::max(comfortable_floor, c * w.coop_speed_mps[i] + (1.0 - c) * v_pass));
    }
    // We are blocked from an urgent change by the target-lane leader: fall in behind it.
    const int m = w.merge_leader[i];
    if (m >= 0 && w.alive[m] && w.net.lanes[w.lane[m]].edge == w.net.lanes[lane].edge && w.lane[m] != lane)
      v_pass = std::min(v_pass, std::max(comfortable_floor, follow(w.pos_m[m] - w.length_m[m] - w.pos_m[i], w.speed_mps[m])));
    w.coop_speed_mps[i] = kNoCap;
    w.merge_leader[i] = -1;

    // SUMO's finalizeSpeed: never brake harder than the emergency deceleration, never below 0.
    const double floor_v = std::max(0.0, v - type.emergency_decel_mps2 * dt);
    w.v_pass_mps[i] = std::max(v_pass, floor_v);
    w.v_wait_mps[i] = std::max(std::min(v_pass, v_stop_at_link), floor_v);
    w.wait_link[i] = wait_link;
  }
}

}  // namespace fastsim
