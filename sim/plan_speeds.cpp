// Phase 1: speed planning from the previous state (SUMO's planMove).
#include <algorithm>
#include <cmath>

#include "sim/phases.hpp"
#include "sim/zipper.hpp"

namespace fastsim {
namespace {

constexpr double kLeaderStopMarginFactor = 0.5;  // keep minGap / 2 (SPEC 2's gap invariant)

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
    const double v0 = w.follow_v0(self);
    return std::min(v_safe, cf_follow_speed(w.cf_of(self), w.speed_mps[self], w.speed_mps[f], w.type_of(f).decel_mps2,
                                            my_merge - d - w.length_m[f], v0, w.cfg.step_length_s));
  }
  return v_safe;
}

}  // namespace

void plan_speeds(World& w) {
  const double dt = w.cfg.step_length_s;
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (const int i : on_lane) {
      const VehicleType& type = w.type_of(i);
      const CarFollowParams& p = w.cf_of(i);
      const int lane = w.lane[i];
      const double v = w.speed_mps[i];
      const double v_max = w.max_speed(i);
      const double cap = w.speed_cap_mps[i];
      const double v0 = w.follow_v0(i);
      const double comfortable_floor = std::max(0.0, v - type.decel_mps2 * dt);

      double v_pass = kNoCap;
      double v_stop_at_link = kNoCap;
      int wait_link = -1;
      bool followed = false;  // an interaction term bounds the speed: the free road term cannot bind
      auto follow = [&](double gap, int leader) {
        followed = true;
        const double v_lead = w.speed_mps[leader];
        // Our one addition to the models: end the step at least minGap / 2 behind the leader even if it
        // stops as hard as it can (emergencyDecel) during the step. It binds only below a ~1 s time
        // gap, where SUMO's IDM and Krauss can collide after a chain of emergency stops.
        const double v_survive = (gap - kLeaderStopMarginFactor * type.min_gap_m) / dt +
                                 std::max(0.0, v_lead - w.type_of(leader).emergency_decel_mps2 * dt);
        return std::min(cf_follow_speed(p, v, v_lead, w.type_of(leader).decel_mps2, gap, v0, dt),
                        std::max(0.0, v_survive));
      };

      // A zipper link ahead: follow vehicles already on the foe's internal lane now; the foes still
      // approaching are a junction decision (decide_junctions), as in SUMO.
      int zipper_link = -1;
      double zipper_dist = 0.0;
      double zipper_cap = kNoCap;  // leaders before the link bound the announced arrival speed
      auto zipper = [&](int link, double dist_to_link) {
        if (zipper_link >= 0) return;
        zipper_link = link;
        zipper_dist = dist_to_link;
        v_pass = zipper_junction_leader_speed(w, i, link, dist_to_link, v_pass);
        zipper_cap = v_pass;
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
        v_pass = std::min(v_pass, follow(w.pos_m[j] - w.length_m[j] - w.pos_m[i], j));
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
            followed = true;
            v_pass = std::min(v_pass, cf_stop_speed(p, v, seen, v0, dt));
            break;
          }
          const Link& link = w.net.links[st.link];
          const int next = st.next_lane;
          if (w.link_red[st.link] && wait_link < 0) {
            constexpr double kStoplineGap_m = 1.0;  // SUMO's jmStoplineGap for major / signalled links
            wait_link = st.link;
            v_stop_at_link = cf_stop_speed(p, v, seen - kStoplineGap_m, v0, dt);
          }
          if (link.state == LinkState::Zipper && seen <= w.cfg.zipper_visibility_m) zipper(st.link, seen);
          // A slower lane ahead: arrive there at its limit (braking with decel over the distance seen).
          const double v_lim_next = w.net.lanes[next].speed_mps * w.speed_factor[i];
          if (v_lim_next < v)
            v_pass = std::min(v_pass, std::sqrt(v_lim_next * v_lim_next + 2.0 * type.decel_mps2 * seen));
          const std::vector<int>& nv = w.lane_vehicles[next];
          if (!nv.empty()) {
            const int j = nv.front();
            v_pass = std::min(v_pass, follow(seen + w.pos_m[j] - w.length_m[j], j));
            break;
          }
          seen += w.net.lanes[next].length_m;
          cur = next;
          if (seen > look_ahead) break;
        }
      }
      // Free road towards min(desired, cap); a cap below the current speed brakes comfortably. With a
      // leader the follow speed (same v0, an extra braking term) is never above the free speed.
      if (!followed || cap < v_max) {
        double v_free = cf_free_speed(p, v, std::min(v_max, cap), dt);
        if (cap < v) v_free = std::max(v_free, comfortable_floor);
        v_pass = std::min(v_pass, v_free);
      }
      // The cap is a hard target: never above it, except while braking down to it comfortably.
      v_pass = std::min(v_pass, std::max(cap, comfortable_floor));
      // An urgent lane changer asked us to open a gap: blend its request by our cooperativeness.
      if (w.coop_speed_mps[i] < kNoCap) {
        const double c = type.lc_cooperative;
        v_pass = std::min(v_pass, std::max(comfortable_floor, c * w.coop_speed_mps[i] + (1.0 - c) * v_pass));
      }
      // We are blocked from an urgent change by the target-lane leader: fall in behind it.
      const int m = w.merge_leader[i];
      if (m >= 0 && w.alive[m] && w.net.lanes[w.lane[m]].edge == w.net.lanes[lane].edge && w.lane[m] != lane)
        v_pass = std::min(v_pass, std::max(comfortable_floor, follow(w.pos_m[m] - w.length_m[m] - w.pos_m[i], m)));
      w.coop_speed_mps[i] = kNoCap;
      w.merge_leader[i] = -1;

      // SUMO's finalizeSpeed: never brake harder than the emergency deceleration, never below 0.
      const double floor_v = std::max(0.0, v - type.emergency_decel_mps2 * dt);
      w.v_pass_mps[i] = std::max(v_pass, floor_v);
      w.v_wait_mps[i] = std::max(std::min(v_pass, v_stop_at_link), floor_v);
      w.wait_link[i] = wait_link;
      w.zipper_link[i] = zipper_link;
      w.zipper_dist_m[i] = zipper_dist;
      if (zipper_link >= 0) {
        // SUMO announces the approach with the speed planned up to the link (leaders beyond it and the
        // junction decision not yet applied).
        const double v_link = std::min(zipper_cap, cf_free_speed(p, v, std::min(v_max, cap), dt));
        announce_zipper_approach(w, i, std::max(v_link, floor_v), zipper_cap);
      }
    }
}

}  // namespace fastsim
