// Phase 4: LC2013-like lane changes on the moved state. Per edge, most downstream vehicle first; right
// before left; at most one change per vehicle and step; changes are instantaneous.
// Motivations, strongest first: strategic (reach a lane that continues the route; urgent near the
// lane end), a lane-change command, speed gain (thresholds 0.2 / lcSpeedGain and 2 / lcSpeedGain),
// keep right. Safety: both gaps at least the secure gap divided by lcAssertive. An urgent changer
// that is blocked asks the target-lane follower to slow (weighted by its lcCooperative) and falls in
// behind the target-lane leader.
#include <algorithm>
#include <cmath>

#include "sim/neighbours.hpp"
#include "sim/phases.hpp"
#include "sim/zipper.hpp"

namespace fastsim {
namespace {

constexpr double kNeighbourLookAround_m = 200.0;  // how far leaders / followers are searched on a target lane
constexpr double kSameContinuation_m = 0.5;       // lanes continuing within this count as equally good
constexpr double kLookAheadSpeedMemory = 0.9;     // LC2013's LOOK_AHEAD_SPEED_MEMORY
constexpr double kStrategicLookAhead_s = 10.0;    // LC2013: laDist = lookAheadSpeed * 10 s * lcStrategic ...
constexpr double kLookAheadLeft = 2.0;            // lcLookaheadLeft
constexpr double kSpeedGainThreshold = 0.2;       // change left when the gain probability exceeds 0.2 / lcSpeedGain
constexpr double kSpeedGainRight = 0.1;           // lcSpeedGainRight: right threshold is (0.2 / 0.1) / lcSpeedGain
constexpr double kKeepRightTime_s = 5.0;          // LC2013's KEEP_RIGHT_TIME
constexpr double kOvertakeRightSpeed_mps = 60.0 / 3.6;  // no overtaking on the right above this speed
constexpr double kSpeedGainMinAhead_s = 20.0;
constexpr double kStandstill_mps =
    0.1;  // SUMO's halting threshold      // the target lane must continue this long at current speed

enum class Reason { None, Strategic, Command, SpeedGain, KeepRight };

struct Want {
  int dir = 0;  // -1 right, +1 left
  Reason reason = Reason::None;
  bool urgent = false;
};

int neighbour(const World& w, int lane, int dir) { return dir < 0 ? w.net.lanes[lane].right : w.net.lanes[lane].left; }

// The speed the vehicle could drive next step on `lane` (its leader there, or a free road).
double anticipated_speed(const World& w, int i, int lane, const Neighbour& lead) {
  const CarFollowParams& p = w.cf_of(i);
  const double v0 = std::min(w.net.lanes[lane].speed_mps * w.speed_factor[i], w.speed_cap_mps[i]);
  const double dt = w.cfg.step_length_s;
  if (lead.slot < 0) return cf_free_speed(p, w.speed_mps[i], v0, dt);
  return cf_follow_speed(p, w.speed_mps[i], w.speed_mps[lead.slot], w.type_of(lead.slot).decel_mps2, lead.gap_m, v0,
                         dt);
}

double anticipated_speed(const World& w, int i, int lane) {
  return anticipated_speed(w, i, lane, leader_ahead(w, w.route[i], lane, w.pos_m[i], kNeighbourLookAround_m, i));
}

// On the own lane the leader is the next vehicle in the lane order (or found beyond the lane end).
Neighbour own_lane_leader(const World& w, int i) {
  const std::vector<int>& lv = w.lane_vehicles[w.lane[i]];
  const int k = w.rank[i];
  if (k + 1 < static_cast<int>(lv.size())) {
    const int j = lv[k + 1];
    return {j, w.pos_m[j] - w.length_m[j] - w.pos_m[i]};
  }
  return leader_ahead(w, w.route[i], w.lane[i], w.pos_m[i], kNeighbourLookAround_m, i);
}

// Whether `target` keeps the route at least as well as `from` (no lane that ends or leads elsewhere).
bool keeps_route(const World& w, int i, int from, int target) {
  return w.routes.continuation(w.route[i], target) >= w.routes.continuation(w.route[i], from) - kSameContinuation_m;
}

Want strategic_want(const World& w, int i) {
  const int lane = w.lane[i], route = w.route[i];
  const VehicleType& t = w.type_of(i);
  if (t.lc_strategic < 0.0) return {};
  const int best = w.routes.best_lane(route, lane);
  if (best == lane || w.routes.continuation(route, best) <= w.routes.continuation(route, lane) + kSameContinuation_m)
    return {};
  const int dir = w.net.lanes[best].index > w.net.lanes[lane].index ? 1 : -1;
  const int lanes_to_cross = std::abs(w.net.lanes[best].index - w.net.lanes[lane].index);
  const double left_space = w.routes.continuation(route, lane) - w.pos_m[i];
  const double la_dist =
      w.lookahead_speed_mps[i] * kStrategicLookAhead_s * t.lc_strategic * (dir < 0 ? 1.0 : kLookAheadLeft) +
      2.0 * (t.length_m + t.min_gap_m);
  Want want{dir, Reason::Strategic, left_space / lanes_to_cross < la_dist};
  // A strategic change far from the lane end is only made when it costs no speed.
  if (!want.urgent && anticipated_speed(w, i, neighbour(w, lane, dir)) < anticipated_speed(w, i, lane)) return {};
  return want;
}

Want tactical_want(World& w, int i) {
  const int lane = w.lane[i];
  const VehicleType& t = w.type_of(i);
  const double dt = w.cfg.step_length_s;
  const int right = neighbour(w, lane, -1), left = neighbour(w, lane, 1);
  const bool right_ok = right >= 0 && keeps_route(w, i, lane, right);
  const bool left_ok = left >= 0 && keeps_route(w, i, lane, left);
  if (!right_ok && !left_ok) {
    w.speed_gain_prob[i] = 0.0;
    w.keep_right_prob[i] = 0.0;
    return {};
  }
  const double v = w.speed_mps[i];
  const Neighbour own_lead = own_lane_leader(w, i);
  const double v_this = anticipated_speed(w, i, lane, own_lead);
  // With no leader ahead on the own lane no neighbour lane of the same speed limit can be faster.
  const bool own_free = own_lead.slot < 0;
  Neighbour right_lead;
  bool right_lead_known = false;
  auto leader_on = [&](int n) {
    if (n != right) return leader_ahead(w, w.route[i], n, w.pos_m[i], kNeighbourLookAround_m, i);
    if (!right_lead_known) right_lead = leader_ahead(w, w.route[i], n, w.pos_m[i], kNeighbourLookAround_m, i);
    right_lead_known = true;
    return right_lead;
  };
  // The IDM speed grows with the gap and with the leader's speed, so a neighbour lane of the same limit
  // whose leader is closer and slower than ours cannot be faster: skip the evaluation (same result).
  auto neighbour_speed = [&](int n) {
    const bool same_limit = w.net.lanes[n].speed_mps <= w.net.lanes[lane].speed_mps;
    if (own_free && same_limit) return v_this;
    const Neighbour lead = leader_on(n);
    if (same_limit && lead.slot >= 0 && lead.gap_m <= own_lead.gap_m &&
        w.speed_mps[lead.slot] <= w.speed_mps[own_lead.slot])
      return v_this;
    return anticipated_speed(w, i, n, lead);
  };
  // Speed gain needs the neighbours' anticipated speeds only when it can trigger (lcSpeedGain > 0), and
  // the right lane's only below the no-overtaking-on-the-right speed (above it v_right <= v_this).
  const bool gain_possible = t.lc_speed_gain > 0.0;
  const double v_left = left_ok && gain_possible ? neighbour_speed(left) : 0.0;
  double v_right = right_ok && gain_possible && v < kOvertakeRightSpeed_mps ? neighbour_speed(right) : 0.0;
  if (v >= kOvertakeRightSpeed_mps) v_right = std::min(v_right, v_this);  // no overtaking on the right
  double& sg = w.speed_gain_prob[i];
  bool gain = false;
  if (left_ok && v_left > v_this) {
    sg += dt * (v_left - v_this) / std::max(v_left, 10.0);
    gain = true;
  }
  if (right_ok && v_right > v_this) {
    sg -= dt * (v_right - v_this) / std::max(v_right, 10.0);
    gain = true;
  }
  if (!gain) sg *= dt == 1.0 ? 0.5 : std::pow(0.5, dt);
  if (t.lc_speed_gain > 0.0) {
    const double thr_left = kSpeedGainThreshold / t.lc_speed_gain;
    const double thr_right = (kSpeedGainThreshold / kSpeedGainRight) / t.lc_speed_gain;
    const bool left_long =
        w.routes.continuation(w.route[i], left >= 0 ? left : lane) - w.pos_m[i] > kSpeedGainMinAhead_s * v;
    if (right_ok && sg < -thr_right) return {-1, Reason::SpeedGain, false};
    if (left_ok && sg > thr_left && left_long) return {1, Reason::SpeedGain, false};
  }
  // Keep right (LC2013's legacy acceptance time): the urge grows with the time one could drive at
  // full speed on the right lane.
  if (right_ok && t.lc_keep_right > 0.0) {
    const double v_max = std::max(1.0, w.max_speed(i));
    const double acceptance = 7.0 * (v_max / w.net.lanes[lane].speed_mps) * std::max(1.0, v);
    const double neigh_dist = w.routes.continuation(w.route[i], right) - w.pos_m[i];
    double full_gap = std::max(0.0, neigh_dist - brake_gap_euler(v_max, t.decel_mps2, t.tau_s, dt));
    double full_seconds = std::min(acceptance, full_gap / v_max);
    const Neighbour lead = leader_on(right);
    if (lead.slot >= 0 && w.speed_mps[lead.slot] < v_max) {
      const double secure =
          cf_secure_gap(w.cf_of(i), v_max, w.speed_mps[lead.slot], w.type_of(lead.slot).decel_mps2, dt);
      full_gap = std::max(0.0, std::min(full_gap, lead.gap_m - t.min_gap_m - secure));
      full_seconds = std::min(full_seconds, full_gap / (v_max - w.speed_mps[lead.slot]));
    }
    w.keep_right_prob[i] += dt * (full_seconds / acceptance) / kKeepRightTime_s;
    if (w.keep_right_prob[i] * t.lc_keep_right > 1.0) return {-1, Reason::KeepRight, false};
  } else {
    w.keep_right_prob[i] = 0.0;
  }
  return {};
}

struct Safety {
  bool safe = false;
  Neighbour lead, follow;
  bool blocked_by_lead = false, blocked_by_follow = false;
  double follow_deficit_m = 0.0;  // how much the follower's gap lacks
};

Safety check_change(const World& w, int i, int target) {
  Safety s;
  const VehicleType& t = w.type_of(i);
  const double p = w.pos_m[i], v = w.speed_mps[i];
  s.lead = leader_ahead(w, w.route[i], target, p, kNeighbourLookAround_m, i);
  s.follow = follower_behind(w, target, p, p - w.length_m[i], kNeighbourLookAround_m, i);
  const double safety = 1.0 / std::max(t.lc_assertive, 1e-6);
  if (s.lead.slot >= 0) {
    const double net = s.lead.gap_m - t.min_gap_m;
    const double need =
        cf_secure_gap(w.cf_of(i), v, w.speed_mps[s.lead.slot], w.type_of(s.lead.slot).decel_mps2, w.cfg.step_length_s) *
        safety;
    s.blocked_by_lead = net < 0.0 || net < need;
  }
  if (s.follow.slot >= 0) {
    const int f = s.follow.slot;
    const double net = s.follow.gap_m - w.type_of(f).min_gap_m;
    const double secure = cf_secure_gap(w.cf_of(f), w.speed_mps[f], v, t.decel_mps2, w.cfg.step_length_s);
    s.blocked_by_follow = net < 0.0 || net < secure * safety;
    // A helping follower opens its own secure gap; a changer asking for more (lcAssertive < 1) waits.
    s.follow_deficit_m = std::max(0.0, secure - net);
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
  w.lane[i] = target;
  w.changed_lane[i] = 1;
  w.speed_gain_prob[i] = 0.0;
  w.keep_right_prob[i] = 0.0;
}

void consider_vehicle(World& w, int i) {
  const double dt = w.cfg.step_length_s;
  const double v = w.speed_mps[i];
  double& la = w.lookahead_speed_mps[i];
  la = v > la ? v : kLookAheadSpeedMemory * la + (1.0 - kLookAheadSpeedMemory) * v;
  if (w.lc_request_dir[i] != 0 && w.time_s + dt > w.lc_request_until_s[i] + 1e-9) w.lc_request_dir[i] = 0;

  const int lane = w.lane[i];
  Want want = strategic_want(w, i);
  if (want.dir == 0 && w.lc_request_dir[i] != 0) {
    const int target = neighbour(w, lane, w.lc_request_dir[i]);
    if (target >= 0 && keeps_route(w, i, lane, target)) want = {w.lc_request_dir[i], Reason::Command, false};
  }
  if (want.dir == 0 && !w.policy_controlled[i]) want = tactical_want(w, i);
  // A pending strategic or commanded change shows its direction; otherwise the route's next turn.
  w.turn_signal[i] = static_cast<int8_t>(
      want.reason == Reason::Strategic || want.reason == Reason::Command ? want.dir : w.route_signal[i]);
  if (want.dir == 0) return;

  const int target = neighbour(w, lane, want.dir);
  const Safety s = check_change(w, i, target);
  if (s.safe) {
    execute_change(w, i, target);
    if (want.reason == Reason::Command) w.lc_request_dir[i] = 0;
    w.turn_signal[i] = w.route_signal[i];
    return;
  }
  if (!want.urgent) return;
  // Urgent and blocked: ask the follower to open the gap, fall in behind the leader.
  // A follower that cannot open the gap by braking (it is alongside, or we stand still so no braking
  // of its can make room) is let past: we fall in behind it. Otherwise it is asked to slow down.
  bool follower_passes = false;
  if (s.blocked_by_follow && s.follow_deficit_m > 0.0) {
    const int f = s.follow.slot;
    const double vf = w.speed_mps[f];
    const double vf_braked = std::max(0.0, vf - w.type_of(f).decel_mps2 * dt);
    follower_passes = s.follow.gap_m < 0.0 || v < kStandstill_mps;
    if (follower_passes) {
      if (vf > v) w.merge_leader[i] = f;  // it is overtaking: fall in behind it
    } else {
      const double help = std::max(vf_braked, v - s.follow_deficit_m / dt);
      w.coop_speed_mps[f] = std::min(w.coop_speed_mps[f], std::min(vf, help));
    }
  }
  // Fall in behind a blocking leader only where the gap behind it could take us.
  if (s.blocked_by_lead && !follower_passes) {
    const VehicleType& t = w.type_of(i);
    const double room = s.follow.slot < 0
                            ? kNeighbourLookAround_m
                            : s.lead.gap_m + s.follow.gap_m + w.length_m[i];  // leader back to follower front
    if (room >= w.length_m[i] + t.min_gap_m + (s.follow.slot < 0 ? 0.0 : w.type_of(s.follow.slot).min_gap_m))
      w.merge_leader[i] = s.lead.slot;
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
  for (size_t e = 0; e < w.net.edges.size(); ++e) {
    const Edge& edge = w.net.edges[e];
    if (edge.internal || edge.lanes.size() < 2) {
      for (int l : edge.lanes)
        for (int i : w.lane_vehicles[l]) w.turn_signal[i] = w.route_signal[i];
      continue;
    }
    downstream_order(w, edge, w.scratch);
    const std::vector<int>& order = w.scratch;
    for (int i : order)
      if (!w.changed_lane[i]) consider_vehicle(w, i);
  }
}

}  // namespace fastsim
