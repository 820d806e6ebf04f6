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
constexpr double kRightSlowerTolerance_mps = 5.0 / 3.6;  // LC2013: the right lane counts as slower beyond this

enum class Reason { None, Strategic, Command, Cooperative, SpeedGain, KeepRight };

struct Want {
  int dir = 0;  // -1 right, +1 left
  Reason reason = Reason::None;
  bool urgent = false;
  double left_space_m = 0.0;  // strategic: room left on the current lane's continuation
  int lanes_to_cross = 1;
};

int neighbour(const World& w, int lane, int dir) { return dir < 0 ? w.net.lanes[lane].right : w.net.lanes[lane].left; }

// LC2013's anticipateFollowSpeed: the speed next second behind `lead` (or on a free lane whose end is
// `dist` away). The Euler safe speed (brake gaps, as Krauss) unless a leader accelerates; then the
// model's own follow speed from SUMO's maxSpeed1s. Capped by the own lane's desired speed v_max.
double anticipate_follow_speed(const World& w, int i, const Neighbour& lead, double dist, double v_max,
                               bool accelerating) {
  const CarFollowParams& p = w.cf_of(i);
  const VehicleType& t = w.type_of(i);
  const double dt = w.cfg.step_length_s;
  double future;
  if (accelerating) {
    const double v1 = w.speed_mps[i] + t.accel_mps2 - t.accel_mps2 * dt;
    future = lead.slot < 0 ? cf_follow_speed(p, v1, 0.0, 0.0, dist + t.min_gap_m, v_max, dt)
                           : cf_follow_speed(p, v1, w.speed_mps[lead.slot], w.type_of(lead.slot).decel_mps2, lead.gap_m,
                                             v_max, dt);
  } else if (lead.slot < 0) {
    future = safe_stop_speed_euler(dist, t.decel_mps2, t.tau_s, dt);
  } else {
    const double b = std::max(t.decel_mps2, w.type_of(lead.slot).decel_mps2);
    future = safe_stop_speed_euler(lead.gap_m - t.min_gap_m + brake_gap_euler(w.speed_mps[lead.slot], b, 0.0, dt),
                                   t.decel_mps2, t.tau_s, dt);
  }
  return std::min(v_max, future);
}

// Anticipated speeds on the own lane and on neighbour lane n (LC2013: "acceleratingLeader" when either
// leader accelerates). Lengths are SUMO's bestLanes lengths from the lane start.
struct LaneSpeeds {
  double this_v = 0.0, neigh_v = 0.0;
};

// The own lane's anticipated speed depends on the neighbour only through the accelerating flag: kept
// per flag for the two directions of one vehicle.
struct OwnLaneSpeed {
  double v[2] = {0.0, 0.0};
  bool known[2] = {false, false};
};

LaneSpeeds lane_speeds(const World& w, int i, int n, const Neighbour& own_lead, const Neighbour& neigh_lead,
                       OwnLaneSpeed& own) {
  const bool accelerating = (neigh_lead.slot >= 0 && w.accel_mps2[neigh_lead.slot] > 0.0) ||
                            (own_lead.slot >= 0 && w.accel_mps2[own_lead.slot] > 0.0);
  const double v_max = w.max_speed(i);
  const int route = w.route[i];
  LaneSpeeds s;
  s.neigh_v = anticipate_follow_speed(w, i, neigh_lead, w.routes.best_lanes_length(route, n), v_max, accelerating);
  const int k = accelerating ? 1 : 0;
  if (!own.known[k]) {
    own.v[k] =
        anticipate_follow_speed(w, i, own_lead, w.routes.best_lanes_length(route, w.lane[i]), v_max, accelerating);
    own.known[k] = true;
  }
  s.this_v = own.v[k];
  return s;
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
  // Not urgent: made only when it costs no speed, decided after speed gain and keep right.
  return {dir, Reason::Strategic, usable / lanes_to_cross < la_dist, left_space, lanes_to_cross};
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

OvertakeRight no_overtaking_on_the_right(World& w, int i, const Neighbour& lead) {
  OvertakeRight r;
  const double v = w.speed_mps[i];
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

// LC2013's speed gain and keep right towards neighbour lane n in direction dir (right is looked at
// first), and a pending non-urgent strategic change in that direction when it costs no speed.
Want tactical_want(World& w, int i, int dir, int n, const OvertakeRight& ovr, const Neighbour& own_lead,
                   const Neighbour& neigh_lead, OwnLaneSpeed& own, bool strategic_this_way) {
  const VehicleType& t = w.type_of(i);
  const double dt = w.cfg.step_length_s;
  const double v = w.speed_mps[i];
  const int route = w.route[i], lane = w.lane[i];
  LaneSpeeds s = lane_speeds(w, i, n, own_lead, neigh_lead, own);
  if (dir > 0) s.this_v = std::min(s.this_v, ovr.v_safe);
  const double rel_gain = (s.neigh_v - s.this_v) / std::max(s.neigh_v, kRelGainMinSpeed_mps);
  const double gain_param = std::max(kNumericalEps, t.lc_speed_gain);
  const double thr_left = kSpeedGainThreshold / gain_param;
  const double thr_right = (kSpeedGainThreshold / kSpeedGainRight) / gain_param;
  const double neigh_dist = w.routes.best_lanes_length(route, n);
  const bool long_enough = neigh_dist / std::max(kMinSpeedForTime_mps, v) > kSpeedGainMinAhead_s;
  double& sg = w.speed_gain_prob[i];
  if (dir < 0) {
    if (s.this_v - kRightSlowerTolerance_mps > s.neigh_v) {
      if (sg < 0.0) sg *= std::pow(0.5, dt);
    } else {
      // SUMO also lets a small loss on the right push the wish left here (sg -= a negative gain).
      if (sg < 0.0 || rel_gain > 0.0) sg -= dt * rel_gain;
      // Keep right (the legacy acceptance time): the urge grows with the time one could drive at full
      // speed on the right lane.
      const double v_max = std::max(1.0, w.max_speed(i));
      const double acceptance = 7.0 * (v_max / w.net.lanes[lane].speed_mps) * std::max(1.0, v);
      double full_gap = std::max(0.0, neigh_dist - brake_gap_euler(v_max, t.decel_mps2, t.tau_s, dt));
      double full_seconds = std::min(acceptance, full_gap / v_max);
      if (neigh_lead.slot >= 0 && w.speed_mps[neigh_lead.slot] < v_max) {
        const double v_l = w.speed_mps[neigh_lead.slot];
        const double secure = cf_secure_gap(w.cf_of(i), v_max, v_l, w.type_of(neigh_lead.slot).decel_mps2, dt);
        full_gap = std::max(0.0, std::min(full_gap, neigh_lead.gap_m - t.min_gap_m - secure));
        full_seconds = std::min(full_seconds, full_gap / (v_max - v_l));
      }
      // Not congested and a slower lane leader: overtaking it on the right is not allowed, stay.
      if (v >= kOvertakeRightSpeed_mps && own_lead.slot >= 0 && w.max_speed(own_lead.slot) < v_max) {
        full_gap = std::min(full_gap, own_lead.gap_m - t.min_gap_m);
        full_seconds = std::min(full_seconds, full_gap / (v_max - w.speed_mps[own_lead.slot]));
        sg += dt * (v_max - w.max_speed(own_lead.slot)) / std::max(v_max, kRelGainMinSpeed_mps);
      }
      w.keep_right_prob[i] += dt * (full_seconds / acceptance) / kKeepRightTime_s;
      if (t.lc_keep_right > 0.0 && w.keep_right_prob[i] * t.lc_keep_right > 1.0) return {-1, Reason::KeepRight, false};
    }
    if (sg < -thr_right && long_enough) return {-1, Reason::SpeedGain, false};
  } else {
    if (s.this_v > s.neigh_v) {
      if (sg > 0.0) sg *= std::pow(0.5, dt);
    } else if (s.this_v == s.neigh_v) {
      if (sg > 0.0) sg *= std::pow(0.8, dt);
    } else {
      sg += dt * rel_gain;
    }
    if (sg > thr_left && (rel_gain > kNumericalEps || ovr.push_left) && long_enough)
      return {1, Reason::SpeedGain, false};
  }
  if (strategic_this_way && rel_gain >= 0.0 && (dir < 0 ? sg < 0.0 : sg > 0.0)) return {dir, Reason::Strategic, false};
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
  const int pending_strategic = want.urgent ? 0 : want.dir;  // a non-urgent strategic wish, decided last
  if (!want.urgent) want = {};
  if (want.dir == 0 && w.lc_request_dir[i] != 0) {
    const int target = neighbour(w, lane, w.lc_request_dir[i]);
    if (target >= 0 && keeps_route(w, i, lane, target)) want = {w.lc_request_dir[i], Reason::Command, false};
  }
  // Not urgently on the way left: no overtaking on the right (a rule every driver keeps).
  // The left lane's leader serves the no-overtaking rule and the left wish (no lane changes between).
  const int left_lane = neighbour(w, lane, 1);
  Neighbour left_lead;
  bool left_lead_known = false;
  auto neighbour_leader = [&](int n) {
    if (n != left_lane) return leader_ahead(w, w.route[i], n, w.pos_m[i], kNeighbourLookAround_m, i);
    if (!left_lead_known) left_lead = leader_ahead(w, w.route[i], n, w.pos_m[i], kNeighbourLookAround_m, i);
    left_lead_known = true;
    return left_lead;
  };
  OvertakeRight ovr;
  if (!(want.urgent && want.dir > 0) && left_lane >= 0 && v >= kOvertakeRightSpeed_mps)
    ovr = no_overtaking_on_the_right(w, i, neighbour_leader(left_lane));
  if (want.dir == 0 && !w.policy_controlled[i]) want = cooperative_want(w, i);
  // A strategic or commanded change shows its direction; otherwise the route's next turn.
  const int signal_dir =
      want.reason == Reason::Command || want.reason == Reason::Strategic ? want.dir : pending_strategic;
  w.turn_signal[i] = static_cast<int8_t>(signal_dir != 0 ? signal_dir : w.route_signal[i]);
  auto try_change = [&](const Want& wt, const Safety& s, int target) {
    if (!s.safe) return false;
    execute_change(w, i, target);
    if (wt.reason == Reason::Command) w.lc_request_dir[i] = 0;
    w.turn_signal[i] = w.route_signal[i];
    return true;
  };
  if (want.dir != 0) {
    const int target = neighbour(w, lane, want.dir);
    const Safety s = check_change(w, i, target);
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
  const Neighbour own_lead = own_lane_leader(w, i);
  OwnLaneSpeed own;
  for (int dir : {-1, 1}) {
    const int n = neighbour(w, lane, dir);
    if (n < 0 || !keeps_route(w, i, lane, n) || strategic_stay(w, i, dir, n)) continue;
    Want wt;
    if (w.policy_controlled[i]) {
      if (pending_strategic != dir) continue;
      const LaneSpeeds ls = lane_speeds(w, i, n, own_lead, neighbour_leader(n), own);
      if (ls.neigh_v >= ls.this_v) wt = {dir, Reason::Strategic, false};
    } else {
      wt = tactical_want(w, i, dir, n, ovr, own_lead, neighbour_leader(n), own, pending_strategic == dir);
    }
    if (wt.dir != 0 && try_change(wt, check_change(w, i, n), n)) return;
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
