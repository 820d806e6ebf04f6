// Phase 1: speed planning from the previous state (SUMO's planMove).
#include <algorithm>
#include <cmath>

#include "sim/phases.hpp"

namespace fastsim {
namespace {

// The nearest vehicle on a zipper link's foe approach that is ahead of us in merge order (closer to
// the merge point), projected onto our path. Ties go to the link with the lower request index.
// Returns the bumper gap to it through `gap_out` and its speed through `speed_out`.
bool zipper_virtual_leader(const World& w, int self, int link, double dist_to_merge, double* gap_out,
                           double* speed_out) {
  const Link& lk = w.net.links[link];
  const Link& foe = w.net.links[lk.foes.front()];
  const int foe_from = foe.from_lane, foe_via = foe.next_lane;
  const double via_len = w.net.lanes[foe_via].length_m, from_len = w.net.lanes[foe_from].length_m;
  const bool foe_first_on_tie = foe.request_index < lk.request_index;
  auto ahead = [&](double d) { return d < dist_to_merge || (d == dist_to_merge && foe_first_on_tie); };
  int best = -1;
  double best_d = -1.0;
  // On the foe's approach lane: the vehicle with the largest distance that is still ahead of us.
  const std::vector<int>& lf = w.lane_vehicles[foe_from];
  for (int o : lf) {  // back of the lane first = largest distance first
    if (o == self || w.arrived[o]) continue;
    const double d = from_len - w.pos_m[o] + via_len;
    if (d > dist_to_merge + w.cfg.zipper_visibility_m) continue;
    if (w.routes.step(w.route[o], foe_from).link != lk.foes.front()) continue;
    if (ahead(d)) {
      best = o;
      best_d = d;
      break;
    }
  }
  if (best < 0) {
    const std::vector<int>& lv = w.lane_vehicles[foe_via];
    for (int o : lv) {
      const double d = via_len - w.pos_m[o];
      if (ahead(d)) {
        best = o;
        best_d = d;
        break;
      }
    }
  }
  if (best < 0) return false;
  *gap_out = dist_to_merge - best_d - w.length_m[best];
  *speed_out = w.speed_mps[best];
  return true;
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

    auto zipper = [&](int link, double dist_to_merge) {
      double gap = 0.0, v_foe = 0.0;
      if (zipper_virtual_leader(w, i, link, dist_to_merge, &gap, &v_foe)) v_pass = std::min(v_pass, follow(gap, v_foe));
    };
    // Already on a zipper's internal lane: keep the merge order up to the merge point.
    const int entered_by = w.net.lanes[lane].entered_by_link;
    if (entered_by >= 0 && w.net.links[entered_by].state == LinkState::Zipper)
      zipper(entered_by, w.net.lanes[lane].length_m - w.pos_m[i]);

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
        zipper(st.link, seen + w.net.lanes[st.next_lane].length_m);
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
          zipper(st.link, seen + w.net.lanes[next].length_m);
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
