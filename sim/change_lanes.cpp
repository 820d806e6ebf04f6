// Phase 4: LC2013-like lane changes on the moved state. Per edge, most downstream vehicle first; right
// before left; at most one change per vehicle and step; changes are instantaneous.
// Motivations, strongest first: strategic (reach a lane that continues the route; urgent near the
// lane end), a lane-change command, speed gain (thresholds 0.2 / lcSpeedGain and 2 / lcSpeedGain),
// keep right; a cooperative change (a vehicle that blocks an urgent changer moves out of its way, if
// that costs no more than lcCooperative of its speed-gain wish) comes before speed gain. Safety: both
// gaps at least the secure gap divided by lcAssertive. An urgent changer that is blocked negotiates
// with the target-lane leader and follower (sim/lane_change_help.cpp).
#include <algorithm>
#include <cmath>

#include "sim/lane_change_help.hpp"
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
constexpr double kSpeedGainMinAhead_s = 20.0;           // the target lane must continue this long at current speed
constexpr double kMinSpeedForTime_mps = 0.1;            // SUMO's floor when dividing a distance by the speed
constexpr double kRelGainMinSpeed_mps = 10.0;           // RELGAIN_NORMALIZATION_MIN_SPEED
constexpr double kHelpOvertake_mps = 10.0 / 3.6;        // HELP_OVERTAKE
constexpr double kNumericalEps = 1e-6;

enum class Reason { None, Strategic, Command, Cooperative, SpeedGain, KeepRight };

struct Want {
  int dir = 0;  // -1 right, +1 left
  Reason reason = Reason::None;
  bool urgent = false;
  double left_space_m = 0.0;  // strategic: room left on the current lane's continuation
  int lanes_to_cross = 1;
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

// LC2013's look-ahead distance for strategic decisions in direction dir.
double strategic_lookahead(const World& w, int i, int dir) {
  const VehicleType& t = w.type_of(i);
  return w.lookahead_speed_mps[i] * kStrategicLookAhead_s * t.lc_strategic * (dir < 0 ? 1.0 : kLookAheadLeft) +
         2.0 * (t.length_m + t.min_gap_m);
}

// SUMO's bestLanes occupation of `lane` seen by the candidate: the vehicles ahead of it on this edge's
// lane (already processed in this pass) plus all vehicles on the lanes that continue it along the route.
double occupation(const World& w, int route, int lane) {
  constexpr int kMaxLanesAhead = 16;  // bestLanes look-ahead; our maps end well before
  double occ = w.lane_dens_m[lane];
  int cur = lane;
  for (int k = 0; k < kMaxLanesAhead; ++k) {
    const int next = w.routes.step(route, cur).next_lane;
    if (next < 0) break;
    if (!w.net.lanes[next].internal) occ += w.lane_brutto_m[next];
    cur = next;
  }
  return occ;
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
  // Urgency counts the queue on the best lane as used up (SUMO's usableDist, JAM_FACTOR 1).
  const double usable = left_space - occupation(w, route, best);
  const double la_dist = strategic_lookahead(w, i, dir);
  Want want{dir, Reason::Strategic, usable / lanes_to_cross < la_dist, left_space, lanes_to_cross};
  // A strategic change far from the lane end is only made when it costs no speed.
  if (!want.urgent && anticipated_speed(w, i, neighbour(w, lane, dir)) < anticipated_speed(w, i, lane)) return {};
  return want;
}

// LC2013's strategic "stay" rules for a non-urgent change towards `target`: not away from the best lane
// unless there is room to come back, and not off the best lane close to where the neighbour ends (the
// route's end included), distances as SUMO's bestLanes lengths from the lane start.
bool strategic_stay(const World& w, int i, int dir, int target) {
  const VehicleType& t = w.type_of(i);
  if (t.lc_strategic < 0.0) return false;
  const int lane = w.lane[i], route = w.route[i];
  const int best = w.routes.best_lane(route, lane);
  auto is_best = [&](int l) {
    return l == best || w.routes.continuation(route, best) <= w.routes.continuation(route, l) + kSameContinuation_m;
  };
  // SUMO: between two best lanes the change counts as one towards the best lane.
  const int best_offset = !is_best(lane)    ? w.net.lanes[best].index - w.net.lanes[lane].index
                          : is_best(target) ? dir
                                            : 0;
  const bool to_best = (dir < 0 && best_offset < 0) || (dir > 0 && best_offset > 0);
  const double max_jam = std::max(occupation(w, route, target), occupation(w, route, lane));
  const double neigh_left_place = std::max(0.0, w.routes.best_lanes_length(route, target) - w.pos_m[i] - max_jam);
  const double la_dist = strategic_lookahead(w, i, dir);
  if (!to_best && neigh_left_place / (std::abs(best_offset) + 2) < la_dist) return true;
  return best_offset == 0 && neigh_left_place * 2.0 < la_dist;
}

// LC2013's ban on overtaking on the right while not congested: behind-and-right of a slower vehicle on
// the left lane, stay behind it (speed advice, braking at most b) and build up the wish to move left.
struct OvertakeRight {
  double v_safe = kNoCap;  // the speed that stays behind the left leader
  bool push_left = false;  // it would have to brake for it soon: change left instead
};

OvertakeRight no_overtaking_on_the_right(World& w, int i, int left) {
  OvertakeRight r;
  const double v = w.speed_mps[i];
  if (left < 0 || v < kOvertakeRightSpeed_mps) return r;
  const Neighbour lead = leader_ahead(w, w.route[i], left, w.pos_m[i], kNeighbourLookAround_m, i);
  if (lead.slot < 0) return r;
  const int nv = lead.slot;
  const double v_l = w.speed_mps[nv];
  const double v_max = w.max_speed(i);
  const double delta_v = std::max(v_max - w.max_speed(nv), v - v_l);
  if (delta_v <= 0.0) return r;
  const VehicleType& t = w.type_of(i);
  const double dt = w.cfg.step_length_s;
  const double b_l = w.type_of(nv).decel_mps2;
  const double v_max_decel = std::max(0.0, v - t.decel_mps2 * dt);
  auto follow = [&](double bumper_gap) {
    return cf_follow_speed(w.cf_of(i), v, v_l, b_l, bumper_gap, w.follow_v0(i), dt);
  };
  const double v_follow = follow(lead.gap_m);
  double v_safe = v_follow >= v_max_decel ? v_follow : std::max(v_max_decel, v_l - kHelpOvertake_mps);
  const double thr_left = kSpeedGainThreshold / std::max(kNumericalEps, t.lc_speed_gain);
  if (w.speed_gain_prob[i] < thr_left) v_safe = std::max(v_safe, v_l);
  advise_speed(w, i, v_safe);
  r.v_safe = v_safe;
  constexpr double kFutureGap_s = 8.0;  // LC2013: the gap lost over the next 8 s at the speed difference
  if (follow(lead.gap_m - delta_v * kFutureGap_s) < v_safe) {
    w.speed_gain_prob[i] += dt * delta_v / std::max(v_max, kRelGainMinSpeed_mps);
    r.push_left = true;
  }
  return r;
}

Want tactical_want(World& w, int i, const OvertakeRight& ovr) {
  const int lane = w.lane[i];
  const VehicleType& t = w.type_of(i);
  const double dt = w.cfg.step_length_s;
  const int right = neighbour(w, lane, -1), left = neighbour(w, lane, 1);
  const bool right_ok = right >= 0 && keeps_route(w, i, lane, right) && !strategic_stay(w, i, -1, right);
  const bool left_ok = left >= 0 && keeps_route(w, i, lane, left) && !strategic_stay(w, i, 1, left);
  if (!right_ok && !left_ok) return {};  // SUMO keeps the gain and keep-right memories here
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
  const double v_this_left = std::min(v_this, ovr.v_safe);  // held behind a slower left leader
  double v_right = right_ok && gain_possible && v < kOvertakeRightSpeed_mps ? neighbour_speed(right) : 0.0;
  if (v >= kOvertakeRightSpeed_mps) v_right = std::min(v_right, v_this);  // no overtaking on the right
  double& sg = w.speed_gain_prob[i];
  bool gain = false;
  if (left_ok && v_left > v_this_left) {
    sg += dt * (v_left - v_this_left) / std::max(v_left, kRelGainMinSpeed_mps);
    gain = true;
  }
  if (right_ok && v_right > v_this) {
    sg -= dt * (v_right - v_this) / std::max(v_right, kRelGainMinSpeed_mps);
    gain = true;
  }
  if (!gain) sg *= dt == 1.0 ? 0.5 : std::pow(0.5, dt);
  if (t.lc_speed_gain > 0.0) {
    const double thr_left = kSpeedGainThreshold / t.lc_speed_gain;
    const double thr_right = (kSpeedGainThreshold / kSpeedGainRight) / t.lc_speed_gain;
    // SUMO measures the neighbour's length from the lane start here (neighDist / v > 20 s).
    auto long_enough = [&](int n) {
      return w.routes.best_lanes_length(w.route[i], n) / std::max(kMinSpeedForTime_mps, v) > kSpeedGainMinAhead_s;
    };
    if (right_ok && sg < -thr_right && long_enough(right)) return {-1, Reason::SpeedGain, false};
    if (left_ok && sg > thr_left && (v_left > v_this_left || ovr.push_left) && long_enough(left))
      return {1, Reason::SpeedGain, false};
  }
  // Keep right (LC2013's legacy acceptance time): the urge grows with the time one could drive at
  // full speed on the right lane.
  if (right_ok && t.lc_keep_right > 0.0) {
    const double v_max = std::max(1.0, w.max_speed(i));
    const double acceptance = 7.0 * (v_max / w.net.lanes[lane].speed_mps) * std::max(1.0, v);
    const double neigh_dist = w.routes.best_lanes_length(w.route[i], right);  // from the lane start, as SUMO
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

// LC2013's change to help: we block an urgent changer (marked in this pass by its negotiation) and
// moving the same way costs at most lcCooperative of our wish to gain speed the other way.
Want cooperative_want(const World& w, int i) {
  const int dir = w.blocking_follower_dir[i];
  if (dir == 0) return {};
  const int lane = w.lane[i];
  const int target = neighbour(w, lane, dir);
  if (target < 0 || !keeps_route(w, i, lane, target) || strategic_stay(w, i, dir, target)) return {};
  const VehicleType& t = w.type_of(i);
  const double gain = std::max(kNumericalEps, t.lc_speed_gain);
  const double thr_left = kSpeedGainThreshold / gain, thr_right = (kSpeedGainThreshold / kSpeedGainRight) / gain;
  const double sg = w.speed_gain_prob[i];
  const double inconvenience = std::min(1.0, dir < 0 ? sg / thr_right : -sg / thr_left);
  if (inconvenience > t.lc_cooperative) return {};
  return {dir, Reason::Cooperative, false};
}

struct Safety {
  bool safe = false;
  Neighbour lead, follow;
  bool blocked_by_lead = false, blocked_by_follow = false;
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

// LC2013's slowDownForBlocked: a slow vehicle (under one step of braking) that has an urgent changer
// waiting ahead of it on the neighbour lane stays behind it, so that it can merge in.
void slow_down_for_blocked(World& w, int i, int blocked) {
  if (blocked < 0 || blocked == i) return;
  constexpr double kPositionEps_m = 0.1;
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
  slow_down_for_blocked(w, i, w.last_blocked[lane]);
  if (w.first_blocked[lane] != w.last_blocked[lane]) slow_down_for_blocked(w, i, w.first_blocked[lane]);
  Want want = strategic_want(w, i);
  if (want.dir == 0 && w.lc_request_dir[i] != 0) {
    const int target = neighbour(w, lane, w.lc_request_dir[i]);
    if (target >= 0 && keeps_route(w, i, lane, target)) want = {w.lc_request_dir[i], Reason::Command, false};
  }
  // Not urgently on the way left: no overtaking on the right (a rule every driver keeps).
  OvertakeRight ovr;
  if (!(want.urgent && want.dir > 0)) ovr = no_overtaking_on_the_right(w, i, neighbour(w, lane, 1));
  if (want.dir == 0 && !w.policy_controlled[i]) want = cooperative_want(w, i);
  if (want.dir == 0 && !w.policy_controlled[i]) want = tactical_want(w, i, ovr);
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
