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

// One vehicle's plan for this step: the speed bounds every term sets (the model's follow speeds, stops,
// slower lanes, the junction rules), gathered in the order SUMO's planMove applies them, then written to
// the world's planning columns.
class VehiclePlan {
 public:
  VehiclePlan(World& w, int i)
      : w_(w),
        i_(i),
        type_(w.type_of(i)),
        p_(w.cf_of(i)),
        lane_(w.lane[i]),
        dt_(w.cfg.step_length_s),
        v_(w.speed_mps[i]),
        v_max_(w.max_speed(i)),
        cap_(w.speed_cap_mps[i]),
        v0_(w.follow_v0(i)),
        comfortable_floor_(std::max(0.0, v_ - type_.decel_mps2 * dt_)) {}

  // Already on a junction's internal lane: the merge order at a zipper, the vehicles ahead inside a
  // priority junction, and before the point where our lane parts from the others out of the same lane.
  void inside_junction() {
    const int entered_by = w_.net.lanes[lane_].entered_by_link;
    if (entered_by < 0) return;
    const Link& link = w_.net.links[entered_by];
    if (link.state == LinkState::Zipper)
      v_pass_ = zipper_inside_speed(w_, i_, entered_by, v_pass_);
    else if (!link.blocking_lanes.empty())
      v_pass_ = priority_inside_speed(w_, i_, entered_by, v_pass_, &blocked_inside_);
    if (!link.siblings.empty())
      for_each_sibling_leader(w_, i_, entered_by, -w_.pos_m[i_],
                              [&](double gap, int j) { v_pass_ = std::min(v_pass_, follow(gap, j)); });
  }

  // With a leader on the own lane: follow it (its follow speed integrated in the batch before); it
  // shields us from lane ends and links, but not from zipper foes that merge between us nor from a
  // signal that closes for us while it still passes (yellow).
  void behind_lane_leader(int j) {
    v_pass_ = std::min(v_pass_, follow_given(w_.pos_m[j] - w_.length_m[j] - w_.pos_m[i_], j, w_.lane_leader_follow_mps[i_]));
    const RouteStep& st = w_.routes.step(w_.route[i_], lane_);
    const double seen = w_.net.lanes[lane_].length_m - w_.pos_m[i_];
    if (st.link >= 0 && w_.net.links[st.link].needs_decision()) announce(st.link, seen);
    if (st.link >= 0 && signal_stops(w_, i_, st.link, seen)) {
      wait_link_ = st.link;
      v_stop_at_link_ = cf_stop_speed(p_, v_, seen - kStoplineGap_m, v0_, dt_);
    }
    if (st.next_lane >= 0) {
      const double v_lim_next = w_.net.lanes[st.next_lane].speed_mps * w_.speed_factor[i_];
      if (v_lim_next < v_max_) v_pass_ = std::min(v_pass_, slower_lane_speed(p_.model, v_lim_next, type_.decel_mps2, seen, dt_));
    }
  }

  // Without a leader on the own lane: walk the route ahead through lane ends, links and later lanes
  // up to SUMO's look-ahead or the first vehicle on a later lane.
  void walk_route_ahead() {
    const double look_ahead =
        std::max(v_max_ * dt_ + brake_gap_euler(v_max_, type_.decel_mps2, type_.tau_s, dt_), w_.cfg.zipper_visibility_m);
    double seen = w_.net.lanes[lane_].length_m - w_.pos_m[i_];
    // SUMO looks at least through the whole next non-internal lane (for checkRewindLinkLanes), so a
    // dead end there (an acceleration lane's end) is felt from the ramp already.
    double seen_internal = w_.net.lanes[lane_].internal ? seen : 0.0, seen_non_internal = 0.0;
    bool had_non_internal = false;
    int cur = lane_;
    while (true) {
      const RouteStep& st = w_.routes.step(w_.route[i_], cur);
      if (st.next_lane == kRouteExit) break;
      if (st.next_lane < 0) {  // dead end for this route: stop at the lane end and wait to change lanes
        followed_ = true;
        v_pass_ = std::min(v_pass_, cf_stop_speed(p_, v_, seen, v0_, dt_));
        break;
      }
      at_lane_end(cur, st, seen);
      const int next = st.next_lane;
      // A slower lane ahead: arrive there at its limit (braking with decel over the distance seen).
      const double v_lim_next = w_.net.lanes[next].speed_mps * w_.speed_factor[i_];
      // Entering it within this step means entering at its limit (SUMO's freeSpeed towards a limit).
      if (v_lim_next < v_max_) v_pass_ = std::min(v_pass_, slower_lane_speed(p_.model, v_lim_next, type_.decel_mps2, seen, dt_));
      // SUMO's end of the look-ahead, checked once this lane's link is processed.
      if (!w_.net.lanes[next].internal) had_non_internal = true;
      if (seen > look_ahead && had_non_internal &&
          seen_non_internal > std::max(kRewindLookAheadLengths * w_.length_m[i_], w_.length_m[i_] + seen_internal))
        break;
      const std::vector<int>& nv = w_.lane_vehicles[next];
      if (!nv.empty()) {
        const int j = nv.front();
        v_pass_ = std::min(v_pass_, follow(seen + w_.pos_m[j] - w_.length_m[j], j));
        break;
      }
      const double next_len = w_.net.lanes[next].length_m;
      if (w_.net.lanes[next].internal) {
        seen_internal += next_len;
      } else {
        seen_non_internal += next_len;
      }
      seen += next_len;
      cur = next;
    }
  }

  // Free road towards min(desired, cap), the cap, the lane-change advice and SUMO's finalizeSpeed, then
  // the planning columns. Returns whether the vehicle announces an approach.
  bool finish() {
    // A cap below the current speed brakes comfortably. With a leader the follow speed (same v0, an
    // extra braking term) is never above the free speed.
    if (!followed_ || cap_ < v_max_) {
      double v_free = cf_free_speed(p_, v_, std::min(v_max_, cap_), dt_);
      if (cap_ < v_) v_free = std::max(v_free, comfortable_floor_);
      v_pass_ = std::min(v_pass_, v_free);
    }
    // The cap is a hard target: never above it, except while braking down to it comfortably.
    v_pass_ = std::min(v_pass_, std::max(cap_, comfortable_floor_));
    // Lane-change negotiation advised a speed (an urgent changer asked us to open a gap, or we fall
    // in behind a target-lane leader): blend it by our cooperativeness (SUMO's patchSpeed).
    if (w_.coop_speed_mps[i_] < kNoCap) {
      const double c = type_.lc_cooperative;
      v_pass_ = std::min(v_pass_, std::max(comfortable_floor_, c * w_.coop_speed_mps[i_] + (1.0 - c) * v_pass_));
    }
    w_.coop_speed_mps[i_] = kNoCap;

    // SUMO's finalizeSpeed: never brake harder than the emergency deceleration, never below 0.
    const double floor_v = std::max(0.0, v_ - type_.emergency_decel_mps2 * dt_);
    w_.v_pass_mps[i_] = std::max(v_pass_, floor_v);
    w_.v_wait_mps[i_] = std::max(std::min(v_pass_, v_stop_at_link_), floor_v);
    // A vehicle that stops for a signal at the link it would announce does not request that link
    // (SUMO's DriveProcessItem with setRequest false, which blockedByFoe skips): its foes do not wait for
    // it. On today's maps only a virtual signal (set_av_stop) at a priority junction does this.
    if (wait_link_ >= 0 && wait_link_ == approach_link_) approach_link_ = -1;
    w_.wait_link[i_] = wait_link_;
    w_.blocked_inside[i_] = blocked_inside_;
    w_.approach_link[i_] = approach_link_;
    w_.approach_dist_m[i_] = approach_dist_;
    w_.approach_v_stop_mps[i_] = std::max(approach_v_stop_, floor_v);
    w_.approach_cap_mps[i_] = approach_cap_;
    w_.route_signal[i_] = route_turn_signal(w_, i_);
    return approach_link_ >= 0;
  }

 private:
  // The speed behind `leader` at `gap`, given the model's follow speed behind it.
  double follow_given(double gap, int leader, double follow_speed) {
    followed_ = true;  // an interaction term bounds the speed: the free road term cannot bind
    // IDM only, our one addition to the model: end the step at least minGap / 2 behind the leader even
    // if it stops as hard as it can (emergencyDecel) during the step. It binds only below a ~1 s time
    // gap, where SUMO's IDM can collide after a chain of emergency stops. Krauss follows as SUMO's (its
    // safe speed already holds a leader braking at decel; the soak and the invariant tests find no
    // overlap without the margin, and with it a vehicle just inserted at SUMO's speed lagged SUMO's by
    // a step).
    if (p_.model == CarFollowModel::Krauss) return follow_speed;
    const double v_lead = w_.speed_mps[leader];
    const double v_survive = (gap - kLeaderStopMarginFactor * type_.min_gap_m) / dt_ +
                             std::max(0.0, v_lead - w_.type_of(leader).emergency_decel_mps2 * dt_);
    return std::min(follow_speed, std::max(0.0, v_survive));
  }
  double follow(double gap, int leader) {
    return follow_given(gap, leader,
                        cf_follow_speed(p_, v_, w_.speed_mps[leader], w_.type_of(leader).decel_mps2, gap, v0_, dt_));
  }

  // The first link ahead that needs a decision (zipper, yield, occupied conflict lanes) is announced
  // (SUMO's setApproaching) and decided in decide_junctions. At a zipper, vehicles already on the
  // foe's internal lane are followed now.
  void announce(int link, double dist_to_link) {
    const bool zipper = w_.net.links[link].state == LinkState::Zipper;
    if (approach_link_ >= 0 || dist_to_link > (zipper ? w_.cfg.zipper_visibility_m : kApproachRange_m)) return;
    approach_link_ = link;
    approach_dist_ = dist_to_link;
    if (zipper)
      v_pass_ = zipper_junction_leader_speed(w_, i_, link, dist_to_link, v_pass_);
    else
      approach_v_stop_ = cf_stop_speed(p_, v_, std::max(0.0, dist_to_link - stop_offset(w_.net.links[link])), v0_, dt_, false);
    approach_cap_ = v_pass_;
  }

  // At the end of lane `cur` (`seen` ahead), taking route step `st`: what hangs over the lane end from
  // other links, the signal, and the junction decision of its link.
  void at_lane_end(int cur, const RouteStep& st, double seen) {
    const Link& link = w_.net.links[st.link];
    if (!w_.net.lanes[cur].internal) {
      // A vehicle that entered another internal lane from this lane end and still hangs over it with
      // its back (a left turn waiting inside the junction) blocks us too (SUMO's partial occupation).
      for (int other : w_.net.lanes[cur].links) {
        if (other == st.link || w_.lane_vehicles[w_.net.links[other].next_lane].empty()) continue;
        const int j = w_.lane_vehicles[w_.net.links[other].next_lane].front();
        if (w_.pos_m[j] - w_.length_m[j] < 0.0) v_pass_ = std::min(v_pass_, follow(seen + w_.pos_m[j] - w_.length_m[j], j));
      }
      // Vehicles that took another link from this lane end are followed until their lane parts from ours.
      for_each_sibling_leader(w_, i_, st.link, seen, [&](double gap, int j) { v_pass_ = std::min(v_pass_, follow(gap, j)); });
    }
    if (wait_link_ < 0 && signal_stops(w_, i_, st.link, seen)) {
      wait_link_ = st.link;
      v_stop_at_link_ = cf_stop_speed(p_, v_, seen - kStoplineGap_m, v0_, dt_);
    }
    if (link.needs_decision()) {
      // A minor link beyond the announced one (a left turn's waiting point inside the junction).
      if (approach_link_ >= 0 && link.state == LinkState::Minor) {
        // It is decided only once it is the next link: until then be able to stop before it.
        v_pass_ = std::min(v_pass_, cf_stop_speed(p_, v_, std::max(0.0, seen - stop_offset(link)), v0_, dt_));
        if (seen > kMinorVisibility_m) v_pass_ = std::min(v_pass_, minor_approach_speed(type_, seen, dt_));
      }
      announce(st.link, seen);
    }
  }

  World& w_;
  const int i_;
  const VehicleType& type_;
  const CarFollowParams& p_;
  const int lane_;
  const double dt_, v_, v_max_, cap_, v0_, comfortable_floor_;
  double v_pass_ = kNoCap;
  double v_stop_at_link_ = kNoCap;
  int wait_link_ = -1;
  bool followed_ = false;
  bool blocked_inside_ = false;  // a long-waiting junction leader stops us inside (priority_inside_speed)
  int approach_link_ = -1;
  double approach_dist_ = 0.0;
  double approach_cap_ = kNoCap;  // leaders before the link bound the announced arrival speed
  double approach_v_stop_ = kNoCap;
};

}  // namespace

void plan_speeds(World& w) {
  follow_lane_leaders(w);
  w.scratch.clear();  // the vehicles that announce an approach
  for (const std::vector<int>& on_lane : w.lane_vehicles)
    for (const int i : on_lane) {
      VehiclePlan plan(w, i);
      plan.inside_junction();
      const std::vector<int>& lv = w.lane_vehicles[w.lane[i]];
      const int k = w.rank[i];
      if (k + 1 < static_cast<int>(lv.size()))
        plan.behind_lane_leader(lv[k + 1]);
      else
        plan.walk_route_ahead();
      if (plan.finish()) w.scratch.push_back(i);  // announced below, all at once
    }
  announce_approaches(w, w.scratch);
}

}  // namespace fastsim
