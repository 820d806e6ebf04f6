// Phase 4: LC2013-like lane changes on the moved state. Per edge, most downstream vehicle first; right
// before left; at most one change per vehicle and step; changes are instantaneous. This file orders the
// vehicles, picks the motivation (strategic urgent > command > cooperative > speed gain / keep right >
// non-urgent strategic; sim/lane_change/lane_change_wants.hpp), checks safety (both gaps at least the
// secure gap divided by lcAssertive, the default driver's for a commanded change; SUMO's unsafeLinkAhead
// at zippers) and executes; a blocked urgent changer negotiates with its target-lane neighbours
// (sim/lane_change/lane_change_help.hpp).
#include <algorithm>
#include <cmath>

#include "sim/lane_change/lane_change_help.hpp"
#include "sim/lane_change/lane_change_prepass.hpp"
#include "sim/lane_change/lane_change_wants.hpp"
#include "sim/step/neighbours.hpp"
#include "sim/step/phases.hpp"
#include "sim/junctions/zipper.hpp"

namespace fastsim {
namespace {
struct Safety {
  bool safe = false;
  Neighbour lead, follow;
  bool blocked_by_lead = false, blocked_by_follow = false;
};

// `commanded`: the change is the policy's request, judged with the default driver's lcAssertive.
Safety check_change(const World& w, int i, int target, bool commanded) {
  Safety s;
  const VehicleType& t = w.type_of(i);
  const double p = w.pos_m[i], v = w.speed_mps[i];
  s.lead = leader_ahead(w, w.route[i], target, p, kNeighbourLookAround_m, i);
  s.follow = follower_behind(w, target, p, p - w.length_m[i], kNeighbourLookAround_m, i);
  const double safety = 1.0 / std::max(commanded ? kCommandedLcAssertive : t.lc_assertive, 1e-6);
  if (s.lead.slot >= 0) {
    const int l = s.lead.slot;
    const double net = s.lead.gap_m - t.min_gap_m;
    // A leader approaching a zipper may brake at up to its emergency decel in the next step (zipper_speed,
    // as SUMO's getZipperSpeed). SUMO judges every change against the leader's comfortable decel, and a
    // commanded cut-in behind such a leader then collides; SPEC 5 wants a command's gaps secure, so a
    // command is judged against the emergency decel there. The drivers' own changes stay SUMO's.
    const int al = w.approach_link[l];
    const bool zipper_lead = commanded && al >= 0 && w.net.links[al].state == LinkState::Zipper;
    const double b_lead = zipper_lead ? w.type_of(l).emergency_decel_mps2 : w.type_of(l).decel_mps2;
    const double need = cf_secure_gap(w.cf_of(i), v, w.speed_mps[l], b_lead, w.cfg.step_length_s) * safety;
    s.blocked_by_lead = net < 0.0 || net < need;
  }
  if (s.follow.slot >= 0) {
    const int f = s.follow.slot;
    const double net = s.follow.gap_m - w.type_of(f).min_gap_m;
    // The same on the other side: a commanded changer that lands in front of its zipper may itself
    // brake at up to its emergency decel next step, so its new follower's gap must hold for that.
    const double b_self = commanded && zipper_may_brake_on(w, i, target) ? t.emergency_decel_mps2 : t.decel_mps2;
    const double secure = cf_secure_gap(w.cf_of(f), w.speed_mps[f], v, b_self, w.cfg.step_length_s);
    s.blocked_by_follow = net < 0.0 || net < secure * safety;
  }
  // SUMO's unsafeLinkAhead: no change onto a lane whose zipper we would reach alongside a foe.
  if (!s.blocked_by_lead && !s.blocked_by_follow && zipper_unsafe_after_change(w, i, target)) s.blocked_by_lead = true;
  s.safe = !s.blocked_by_lead && !s.blocked_by_follow;
  return s;
}

void execute_change(World& w, int i, int target) {
  std::vector<int>& from = w.lane_vehicles[w.lane[i]];
  from.erase(from.begin() + w.rank[i]);
  for (size_t k = w.rank[i]; k < from.size(); ++k) w.rank[from[k]] = static_cast<int>(k);
  std::vector<int>& to = w.lane_vehicles[target];
  const double p = w.pos_m[i];
  const auto at = std::upper_bound(to.begin(), to.end(), p, [&](double q, int o) { return q < w.pos_m[o]; });
  const size_t k0 = at - to.begin();
  to.insert(at, i);
  for (size_t k = k0; k < to.size(); ++k) w.rank[to[k]] = static_cast<int>(k);
  w.lane_touched[w.lane[i]] = 1;
  w.lane_touched[target] = 1;
  w.lane[i] = target;
  w.back_lane[i] = -1;  // changes are instantaneous: the whole vehicle is on the target lane
  w.changed_lane[i] = 1;
  w.speed_gain_prob[i] = 0.0;
  w.keep_right_prob[i] = 0.0;
}

// LC2013's slowDownForBlocked: a slow vehicle (under one step of braking) that has an urgent changer
// waiting ahead of it on the neighbour lane stays behind it, so that it can merge in.
void slow_down_for_blocked(World& w, int i, int blocked) {
  if (blocked < 0 || blocked == i) return;
  const VehicleType& t = w.type_of(i);
  const double gap = w.pos_m[blocked] - w.length_m[blocked] - w.pos_m[i] - t.min_gap_m;
  if (gap <= kPositionEps_m || w.speed_mps[i] >= t.decel_mps2 * w.cfg.step_length_s) return;
  const double dt = w.cfg.step_length_s;
  advise_speed(w, i,
               cf_follow_speed(w.cf_of(i), w.speed_mps[i], w.speed_mps[blocked], w.type_of(blocked).decel_mps2,
                               gap - kPositionEps_m + t.min_gap_m, w.follow_v0(i), dt));
}

void consider_vehicle(World& w, int i) {
  const double dt = w.cfg.step_length_s;
  const double v = w.speed_mps[i];
  double& la = w.lookahead_speed_mps[i];
  la = v > la ? v : kLookAheadSpeedMemory * la + (1.0 - kLookAheadSpeedMemory) * v;
  if (w.lc_request_dir[i] != 0 && w.time_s + dt > w.lc_request_until_s[i] + 1e-9) w.lc_request_dir[i] = 0;

  const int lane = w.lane[i];
  if (!w.sc.own_lane_changes && !w.policy_controlled[i]) {  // SUMO laneChangeMode 0: only commands
    w.turn_signal[i] = static_cast<int8_t>(w.lc_request_dir[i] != 0 ? w.lc_request_dir[i] : w.route_signal[i]);
    if (w.lc_request_dir[i] == 0) return;
    const int target = lc_neighbour(w, lane, w.lc_request_dir[i]);
    if (target < 0 || !keeps_route(w, i, lane, target) || !check_change(w, i, target, true).safe) return;
    execute_change(w, i, target);
    w.lc_request_dir[i] = 0;
    w.turn_signal[i] = w.route_signal[i];
    return;
  }
  slow_down_for_blocked(w, i, w.last_blocked[lane]);
  if (w.first_blocked[lane] != w.last_blocked[lane]) slow_down_for_blocked(w, i, w.first_blocked[lane]);
  Want want = strategic_want(w, i);
  const int pending_strategic = want.urgent ? 0 : want.dir;  // a non-urgent strategic wish, decided last
  if (!want.urgent) want = {};
  if (want.dir == 0 && w.lc_request_dir[i] != 0) {
    const int target = lc_neighbour(w, lane, w.lc_request_dir[i]);
    if (target >= 0 && keeps_route(w, i, lane, target)) want = {w.lc_request_dir[i], Reason::Command, false};
  }
  // Leaders from the edge's pre-pass while neither lane has changed since (else searched now).
  const LaneChangeView& view = w.lc_view[i];
  const bool own_fresh = !w.lane_touched[lane];
  auto fresh = [&](int n) { return own_fresh && !w.lane_touched[n]; };  // n: a neighbour of `lane`
  auto neighbour_leader = [&](int d, int n) {  // d: 0 right, 1 left
    if (fresh(n)) return Neighbour{view.lead[d], view.lead_gap_m[d]};
    return leader_ahead(w, w.route[i], n, w.pos_m[i], kNeighbourLookAround_m, i);
  };
  // Not urgently on the way left: no overtaking on the right (a rule every driver keeps).
  const int left_lane = lc_neighbour(w, lane, 1);
  OvertakeRight ovr;
  if (!(want.urgent && want.dir > 0) && left_lane >= 0 && v >= kCongestedSpeed_mps)
    ovr = no_overtaking_on_the_right(w, i, neighbour_leader(1, left_lane));
  if (want.dir == 0 && !w.policy_controlled[i]) want = cooperative_want(w, i);
  // A strategic or commanded change shows its direction; otherwise the route's next turn.
  const int signal_dir =
      want.reason == Reason::Command || want.reason == Reason::Strategic ? want.dir : pending_strategic;
  w.turn_signal[i] = static_cast<int8_t>(signal_dir != 0 ? signal_dir : w.route_signal[i]);
  // The change the policy's request in force asks for, whatever motive picks it (a strategic merge the
  // policy requests too is its command); the driver's other changes keep the type's lcAssertive.
  auto commanded = [&](int dir) { return dir != 0 && dir == w.lc_request_dir[i]; };
  auto try_change = [&](const Want& wt, const Safety& s, int target) {
    if (!s.safe) return false;
    execute_change(w, i, target);
    if (wt.reason == Reason::Command || commanded(wt.dir)) w.lc_request_dir[i] = 0;  // the request is met
    w.turn_signal[i] = w.route_signal[i];
    return true;
  };
  if (want.dir != 0) {
    const int target = lc_neighbour(w, lane, want.dir);
    const Safety s = check_change(w, i, target, commanded(want.dir));
    if (try_change(want, s, target) || !want.urgent) return;
    w.last_blocked[target] = i;
    if (w.first_blocked[target] < 0) w.first_blocked[target] = i;
    UrgentChange c;
    c.dir = want.dir;
    c.left_space_m = want.left_space_m;
    c.lanes_to_cross = want.lanes_to_cross;
    c.lead = s.lead;
    c.follow = s.follow;
    c.blocked_by_lead = s.blocked_by_lead;
    c.blocked_by_follow = s.blocked_by_follow;
    ask_for_help(w, i, c);
    return;
  }
  // Tactical wishes, right first then left (MSLaneChanger). Policy-controlled AVs have none of their own,
  // only the pending strategic change when it costs no speed.
  const Neighbour own_lead = own_fresh ? Neighbour{view.own_lead, view.own_gap_m} : own_lane_leader(w, i);
  // Both directions' candidates and leaders first (nothing changes before the right one executes).
  int cand[2] = {-1, -1};
  Neighbour lead[2];
  bool all_fresh = true;
  for (int d = 0; d < 2; ++d) {
    const int dir = d == 0 ? -1 : 1;
    const int n = lc_neighbour(w, lane, dir);
    if (n < 0 || !keeps_route(w, i, lane, n) || strategic_stay(w, i, dir, n)) continue;
    if (w.policy_controlled[i] && pending_strategic != dir) continue;
    cand[d] = n;
    lead[d] = neighbour_leader(d, n);
    all_fresh = all_fresh && fresh(n);
  }
  LaneSpeeds ls[2];
  if (all_fresh) {
    for (int d = 0; d < 2; ++d) ls[d] = view.speeds[d];
  } else {
    lane_speeds(w, i, cand, own_lead, lead, ls);
  }
  for (int d = 0; d < 2; ++d) {
    const int dir = d == 0 ? -1 : 1, n = cand[d];
    if (n < 0) continue;
    Want wt;
    if (w.policy_controlled[i]) {
      if (ls[d].neigh_v >= ls[d].this_v) wt = {dir, Reason::Strategic, false};
    } else {
      wt = tactical_want(w, i, dir, n, ovr, own_lead, lead[d], ls[d], pending_strategic == dir);
    }
    if (wt.dir != 0 && try_change(wt, check_change(w, i, n, commanded(dir)), n)) return;
  }
}

// Vehicles of an edge, most downstream first, ties to the rightmost lane: a merge of the lanes'
// position-sorted lists.
void downstream_order(const World& w, const Edge& edge, std::vector<int>& order) {
  order.clear();
  constexpr int kMaxMergedLanes = 16;
  const int n_lanes = static_cast<int>(edge.lanes.size());
  if (n_lanes > kMaxMergedLanes) {
    for (int l : edge.lanes)
      for (int i : w.lane_vehicles[l])
        if (!w.arrived[i]) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w.pos_m[a] > w.pos_m[b]; });
    return;
  }
  int cursor[kMaxMergedLanes];
  for (int k = 0; k < n_lanes; ++k) cursor[k] = static_cast<int>(w.lane_vehicles[edge.lanes[k]].size()) - 1;
  while (true) {
    int pick = -1;
    double pick_pos = 0.0;
    for (int k = 0; k < n_lanes; ++k) {
      if (cursor[k] < 0) continue;
      const double p = w.pos_m[w.lane_vehicles[edge.lanes[k]][cursor[k]]];
      if (pick < 0 || p > pick_pos) {
        pick = k;
        pick_pos = p;
      }
    }
    if (pick < 0) break;
    const int i = w.lane_vehicles[edge.lanes[pick]][cursor[pick]--];
    if (!w.arrived[i]) order.push_back(i);
  }
}

}  // namespace

void change_lanes(World& w) {
  std::fill(w.blocking_follower_dir.begin(), w.blocking_follower_dir.end(), int8_t{0});
  std::fill(w.last_blocked.begin(), w.last_blocked.end(), -1);
  std::fill(w.first_blocked.begin(), w.first_blocked.end(), -1);
  for (size_t l = 0; l < w.lane_vehicles.size(); ++l) {
    double brutto = 0.0;
    for (int i : w.lane_vehicles[l]) brutto += w.length_m[i] + w.type_of(i).min_gap_m;
    w.lane_brutto_m[l] = brutto;
  }
  for (size_t e = 0; e < w.net.edges.size(); ++e) {
    const Edge& edge = w.net.edges[e];
    if (edge.internal || edge.lanes.size() < 2) {
      // No lane changer here: SUMO forgets the lane-change memories (LC2013's changed()).
      for (int l : edge.lanes)
        for (int i : w.lane_vehicles[l]) {
          w.turn_signal[i] = w.route_signal[i];
          w.speed_gain_prob[i] = 0.0;
          w.keep_right_prob[i] = 0.0;
        }
      continue;
    }
    prepare_lane_changes(w, edge);
    downstream_order(w, edge, w.scratch);
    const std::vector<int>& order = w.scratch;
    for (int l : edge.lanes) w.lane_dens_m[l] = 0.0;
    for (int i : order) {
      if (!w.changed_lane[i]) consider_vehicle(w, i);
      w.lane_dens_m[w.lane[i]] += w.length_m[i] + w.type_of(i).min_gap_m;
    }
  }
}

}  // namespace fastsim
