// Phase 1: speed planning from the previous state (SUMO's planMove).
#include <algorithm>
#include <cmath>

#include "sim/junctions/crossing_leaders.hpp"
#include "sim/step/phases.hpp"
#include "sim/junctions/priority.hpp"
#include "sim/junctions/signals.hpp"
#include "sim/junctions/zipper.hpp"

namespace fastsim {
namespace {

constexpr double kLeaderStopMarginFactor = 0.5;  // keep minGap / 2 (SPEC 2's gap invariant)
constexpr double kStoplineGap_m = 1.0;           // SUMO's jmStoplineGap: where a vehicle waits before a link
constexpr double kMinorStopOffset_m = 0.1;       // SUMO waits at a minor link POSITION_EPS before the lane end
constexpr double kApproachRange_m = 1000.0;      // announce every link of the look-ahead (SUMO's lfLinks)
constexpr double kSignalDistance_m = 100.0;      // a turn is signalled this far ahead of its link
constexpr double kRewindLookAheadLengths = 5.0;  // SUMO's CRLL_LOOK_AHEAD (vehicle lengths)

// The highest speed towards a slower lane `seen` ahead. IDM: brake down to its limit over the distance,
// and enter it within this step only at its limit. Krauss: SUMO's freeSpeed under the Euler update.
double slower_lane_speed(CarFollowModel model, double v_lim_next, double decel, double seen, double dt) {
  if (model == CarFollowModel::Krauss) return free_speed_towards_limit_euler(v_lim_next, decel, seen, dt);
  return std::min(std::sqrt(v_lim_next * v_lim_next + 2.0 * decel * seen), std::max(v_lim_next, seen / dt));
}

// Where a vehicle waits before a link: at a minor link right at the lane end, else the stop-line gap.
double stop_offset(const Link& link) { return link.state == LinkState::Minor ? kMinorStopOffset_m : kStoplineGap_m; }

// The turn signal for the route's next turn within the signalling distance (+1 left, -1 right, 0 none).
int8_t route_turn_signal(const World& w, int i) {
  double seen = w.net.lanes[w.lane[i]].length_m - w.pos_m[i];
  int cur = w.lane[i];
  for (int guard = 0; guard < 8 && seen <= kSignalDistance_m; ++guard) {
    const RouteStep& st = w.routes.step(w.route[i], cur);
    if (st.link < 0 || st.next_lane < 0) return 0;
    const TurnDir d = w.net.links[st.link].dir;
    if (d != TurnDir::Straight) return d == TurnDir::Left ? 1 : -1;
    cur = st.next_lane;
    seen += w.net.lanes[cur].length_m;
  }
  return 0;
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
    const double v0 = w.follow_v0(self);
    return std::min(v_safe, cf_follow_speed(w.cf_of(self), w.speed_mps[self], w.speed_mps[f], w.type_of(f).decel_mps2,
                                            my_merge - d - w.length_m[f], v0, w.cfg.step_length_s));
  }
  return v_safe;
}

// The car-following speed of every vehicle behind its lane leader, all integrated in batches first (the
// one term nearly every vehicle has).
void follow_lane_leaders(World& w) {
  FollowQueue queue(w.cf.data(), w.cfg.step_length_s);
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (size_t k = 0; k + 1 < on_lane.size(); ++k) {
      const int i = on_lane[k], j = on_lane[k + 1];
      queue.add(w.kind[i], w.speed_mps[i], w.speed_mps[j], w.type_of(j).decel_mps2,
                w.pos_m[j] - w.length_m[j] - w.pos_m[i], w.follow_v0(i), &w.lane_leader_follow_mps[i]);
    }
  queue.flush();
}

// SUMO announces an approach with the speed planned up to the link: the free-road speed, bounded by
// the leaders before the link (beyond it and the junction decision not yet applied). The free-road
// speeds of all announcing vehicles integrate together (an infinite gap is IDM's free road exactly).
void announce_approaches(World& w, const std::vector<int>& announcing) {
  const double dt = w.cfg.step_length_s;
  FollowQueue queue(w.cf.data(), dt);
  for (const int i : announcing) {
    const CarFollowParams& p = w.cf_of(i);
    const double v = w.speed_mps[i], v0 = std::min(w.max_speed(i), w.speed_cap_mps[i]);
    if (p.model == CarFollowModel::Idm) {
      queue.add(w.kind[i], v, v0, 0.0, kFreeRoadGap, v0, &w.scratch_mps[i]);
    } else {
      w.scratch_mps[i] = cf_free_speed(p, v, v0, dt);
    }
  }
  queue.flush();
  for (const int i : announcing) {
    const VehicleType& type = w.type_of(i);
    const double approach_cap = w.approach_cap_mps[i];
    const double v_link = std::min(approach_cap, w.scratch_mps[i]);
    const double floor_v = std::max(0.0, w.speed_mps[i] - type.emergency_decel_mps2 * dt);
    // A cautious approach to a minor link caps the announced arrival speed (SUMO's slowedDownForMinor).
    const bool cautious =
        w.net.links[w.approach_link[i]].state == LinkState::Minor && w.approach_dist_m[i] > kMinorVisibility_m;
    const bool priority = w.net.links[w.approach_link[i]].state != LinkState::Zipper;
    announce_approach(w, i, std::max(v_link, floor_v),
                      cautious ? std::min(approach_cap, minor_arrival_speed(type, dt)) : approach_cap,
                      priority ? priority_leave_cap(w, i) : kNoCap);
  }
}

}  // namespace

void plan_speeds(World& w) {
  const double dt = w.cfg.step_length_s;
  follow_lane_leaders(w);
  w.scratch.clear();  // the vehicles that announce an approach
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
      bool blocked_inside = false;  // a long-waiting junction leader stops us inside (priority_inside_speed)
      // The speed behind `leader` at `gap`, given the model's follow speed behind it.
      auto follow_given = [&](double gap, int leader, double follow_speed) {
        followed = true;
        // IDM only, our one addition to the model: end the step at least minGap / 2 behind the leader
        // even if it stops as hard as it can (emergencyDecel) during the step. It binds only below a ~1 s
        // time gap, where SUMO's IDM can collide after a chain of emergency stops. Krauss follows as
        // SUMO's (its safe speed already holds a leader braking at decel; the soak and the invariant
        // tests find no overlap without the margin, and with it a vehicle just inserted at SUMO's speed
        // lagged SUMO's by a step).
        if (p.model == CarFollowModel::Krauss) return follow_speed;
        const double v_lead = w.speed_mps[leader];
        const double v_survive = (gap - kLeaderStopMarginFactor * type.min_gap_m) / dt +
                                 std::max(0.0, v_lead - w.type_of(leader).emergency_decel_mps2 * dt);
        return std::min(follow_speed, std::max(0.0, v_survive));
      };
      auto follow = [&](double gap, int leader) {
        return follow_given(gap, leader,
                            cf_follow_speed(p, v, w.speed_mps[leader], w.type_of(leader).decel_mps2, gap, v0, dt));
      };

      // The first link ahead that needs a decision (zipper, yield, occupied conflict lanes) is announced
      // (SUMO's setApproaching) and decided in decide_junctions. At a zipper, vehicles already on the
      // foe's internal lane are followed now.
      int approach_link = -1;
      double approach_dist = 0.0;
      double approach_cap = kNoCap;  // leaders before the link bound the announced arrival speed
      double approach_v_stop = kNoCap;
      auto announce = [&](int link, double dist_to_link) {
        const bool zipper = w.net.links[link].state == LinkState::Zipper;
        if (approach_link >= 0 || dist_to_link > (zipper ? w.cfg.zipper_visibility_m : kApproachRange_m)) return;
        approach_link = link;
        approach_dist = dist_to_link;
        if (zipper)
          v_pass = zipper_junction_leader_speed(w, i, link, dist_to_link, v_pass);
        else
          approach_v_stop =
              cf_stop_speed(p, v, std::max(0.0, dist_to_link - stop_offset(w.net.links[link])), v0, dt, false);
        approach_cap = v_pass;
      };
      // Already on a zipper's internal lane: keep the merge order up to the merge point.
      const int entered_by = w.net.lanes[lane].entered_by_link;
      if (entered_by >= 0 && w.net.links[entered_by].state == LinkState::Zipper)
        v_pass = zipper_inside_speed(w, i, entered_by, v_pass);
      else if (entered_by >= 0 && !w.net.links[entered_by].blocking_lanes.empty())
        v_pass = priority_inside_speed(w, i, entered_by, v_pass, &blocked_inside);
      // Inside, before the point where our lane parts from the other lanes out of the same lane.
      if (entered_by >= 0 && !w.net.links[entered_by].siblings.empty())
        for_each_sibling_leader(w, i, entered_by, -w.pos_m[i],
                                [&](double gap, int j) { v_pass = std::min(v_pass, follow(gap, j)); });

      const std::vector<int>& lv = w.lane_vehicles[lane];
      const int k = w.rank[i];
      const bool has_lane_leader = k + 1 < static_cast<int>(lv.size());
      if (has_lane_leader) {
        const int j = lv[k + 1];
        v_pass = std::min(v_pass, follow_given(w.pos_m[j] - w.length_m[j] - w.pos_m[i], j, w.lane_leader_follow_mps[i]));
        // The leader shields us from lane ends and links, but not from zipper foes that merge between us.
        const RouteStep& st = w.routes.step(w.route[i], lane);
        const double seen = w.net.lanes[lane].length_m - w.pos_m[i];
        if (st.link >= 0 && w.net.links[st.link].needs_decision()) announce(st.link, seen);
        // A signal closes the link for us even when the leader still passes it (yellow).
        if (st.link >= 0 && signal_stops(w, i, st.link, seen)) {
          wait_link = st.link;
          v_stop_at_link = cf_stop_speed(p, v, seen - kStoplineGap_m, v0, dt);
        }
        if (st.next_lane >= 0) {
          const double v_lim_next = w.net.lanes[st.next_lane].speed_mps * w.speed_factor[i];
          if (v_lim_next < v_max) v_pass = std::min(v_pass, slower_lane_speed(p.model, v_lim_next, type.decel_mps2, seen, dt));
        }
      } else {
        // Walk the route ahead: lane ends, links, the first vehicle on a later lane.
        const double look_ahead =
            std::max(v_max * dt + brake_gap_euler(v_max, type.decel_mps2, type.tau_s, dt), w.cfg.zipper_visibility_m);
        double seen = w.net.lanes[lane].length_m - w.pos_m[i];
        // SUMO looks at least through the whole next non-internal lane (for checkRewindLinkLanes), so a
        // dead end there (an acceleration lane's end) is felt from the ramp already.
        double seen_internal = w.net.lanes[lane].internal ? seen : 0.0, seen_non_internal = 0.0;
        bool had_non_internal = false;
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
          // A vehicle that entered another internal lane from this lane end and still hangs over it with
          // its back (a left turn waiting inside the junction) blocks us too (SUMO's partial occupation).
          if (!w.net.lanes[cur].internal)
            for (int other : w.net.lanes[cur].links) {
              if (other == st.link || w.lane_vehicles[w.net.links[other].next_lane].empty()) continue;
              const int j = w.lane_vehicles[w.net.links[other].next_lane].front();
              if (w.pos_m[j] - w.length_m[j] < 0.0)
                v_pass = std::min(v_pass, follow(seen + w.pos_m[j] - w.length_m[j], j));
            }
          // Vehicles that took another link from this lane end are followed until their lane parts from ours.
          if (!w.net.lanes[cur].internal)
            for_each_sibling_leader(w, i, st.link, seen, [&](double gap, int j) { v_pass = std::min(v_pass, follow(gap, j)); });
          if (wait_link < 0 && signal_stops(w, i, st.link, seen)) {
            wait_link = st.link;
            v_stop_at_link = cf_stop_speed(p, v, seen - kStoplineGap_m, v0, dt);
          }
          if (link.needs_decision()) {
            // A minor link beyond the announced one (a left turn's waiting point inside the junction).
            if (approach_link >= 0 && link.state == LinkState::Minor) {
              // It is decided only once it is the next link: until then be able to stop before it.
              v_pass = std::min(v_pass, cf_stop_speed(p, v, std::max(0.0, seen - stop_offset(link)), v0, dt));
              if (seen > kMinorVisibility_m) v_pass = std::min(v_pass, minor_approach_speed(type, seen, dt));
            }
            announce(st.link, seen);
          }
          // A slower lane ahead: arrive there at its limit (braking with decel over the distance seen).
          const double v_lim_next = w.net.lanes[next].speed_mps * w.speed_factor[i];
          // Entering it within this step means entering at its limit (SUMO's freeSpeed towards a limit).
          if (v_lim_next < v_max) v_pass = std::min(v_pass, slower_lane_speed(p.model, v_lim_next, type.decel_mps2, seen, dt));
          // SUMO's end of the look-ahead, checked once this lane's link is processed.
          if (!w.net.lanes[next].internal) had_non_internal = true;
          if (seen > look_ahead && had_non_internal &&
              seen_non_internal > std::max(kRewindLookAheadLengths * w.length_m[i], w.length_m[i] + seen_internal))
            break;
          const std::vector<int>& nv = w.lane_vehicles[next];
          if (!nv.empty()) {
            const int j = nv.front();
            v_pass = std::min(v_pass, follow(seen + w.pos_m[j] - w.length_m[j], j));
            break;
          }
          const double next_len = w.net.lanes[next].length_m;
          if (w.net.lanes[next].internal) {
            seen_internal += next_len;
          } else {
            seen_non_internal += next_len;
          }
          seen += next_len;
          cur = next;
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
      // Lane-change negotiation advised a speed (an urgent changer asked us to open a gap, or we fall
      // in behind a target-lane leader): blend it by our cooperativeness (SUMO's patchSpeed).
      if (w.coop_speed_mps[i] < kNoCap) {
        const double c = type.lc_cooperative;
        v_pass = std::min(v_pass, std::max(comfortable_floor, c * w.coop_speed_mps[i] + (1.0 - c) * v_pass));
      }
      w.coop_speed_mps[i] = kNoCap;

      // SUMO's finalizeSpeed: never brake harder than the emergency deceleration, never below 0.
      const double floor_v = std::max(0.0, v - type.emergency_decel_mps2 * dt);
      w.v_pass_mps[i] = std::max(v_pass, floor_v);
      w.v_wait_mps[i] = std::max(std::min(v_pass, v_stop_at_link), floor_v);
      w.wait_link[i] = wait_link;
      w.blocked_inside[i] = blocked_inside;
      w.approach_link[i] = approach_link;
      w.approach_dist_m[i] = approach_dist;
      w.approach_v_stop_mps[i] = std::max(approach_v_stop, floor_v);
      w.approach_cap_mps[i] = approach_cap;
      if (approach_link >= 0) w.scratch.push_back(i);  // announced below, all at once
      w.route_signal[i] = route_turn_signal(w, i);
    }
  announce_approaches(w, w.scratch);
}

}  // namespace fastsim
