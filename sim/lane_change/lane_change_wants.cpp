// LC2013's lane-change motivations (see sim/lane_change/lane_change_wants.hpp), after SUMO 1.15's MSLCM_LC2013.
#include "sim/lane_change/lane_change_wants.hpp"

#include <algorithm>
#include <cmath>

#include "sim/models/braking.hpp"
#include "sim/models/car_following.hpp"
#include "sim/lane_change/lane_change_help.hpp"

namespace fastsim {
namespace {

constexpr double kStrategicLookAhead_s = 10.0;  // LC2013: laDist = lookAheadSpeed * 10 s * lcStrategic ...
constexpr double kLookAheadLeft = 2.0;          // lcLookaheadLeft
constexpr double kSpeedGainThreshold = 0.2;     // change left when the gain probability exceeds 0.2 / lcSpeedGain
constexpr double kSpeedGainRight = 0.1;         // lcSpeedGainRight: right threshold is (0.2 / 0.1) / lcSpeedGain
constexpr double kKeepRightTime_s = 5.0;        // LC2013's KEEP_RIGHT_TIME
constexpr double kSpeedGainMinAhead_s = 20.0;   // the target lane must continue this long at current speed
constexpr double kMinSpeedForTime_mps = 0.1;    // SUMO's floor when dividing a distance by the speed
constexpr double kRelGainMinSpeed_mps = 10.0;   // RELGAIN_NORMALIZATION_MIN_SPEED
constexpr double kNumericalEps = 1e-6;
constexpr double kRightSlowerTolerance_mps = 5.0 / 3.6;  // LC2013: the right lane counts as slower beyond this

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

// LC2013's speed-gain thresholds: left 0.2 / lcSpeedGain, right (0.2 / lcSpeedGainRight) / lcSpeedGain.
struct GainThresholds {
  double left, right;
};

GainThresholds gain_thresholds(const VehicleType& t) {
  const double gain = std::max(kNumericalEps, t.lc_speed_gain);
  return {kSpeedGainThreshold / gain, (kSpeedGainThreshold / kSpeedGainRight) / gain};
}

// Whether lane l serves the route as far as the best lane does (SUMO: bestLaneOffset 0).
bool is_best_lane(const World& w, int route, int best, int l) {
  return l == best || !w.routes.serves_further(route, best, l);
}

}  // namespace

void AnticipationQueue::begin(int i) {
  type_ = &w_.type_of(i);
  kind_ = w_.kind[i];
  v_max_ = w_.max_speed(i);
  max_speed_1s_ = w_.speed_mps[i] + type_->accel_mps2 - type_->accel_mps2 * dt_;  // SUMO's maxSpeed1s
}

void AnticipationQueue::add(const Neighbour& lead, double dist, bool accelerating, double* out) {
  const VehicleType& t = *type_;
  if (accelerating) {
    if (lead.slot < 0) {
      follow_.add(kind_, max_speed_1s_, 0.0, 0.0, dist + t.min_gap_m, v_max_, out, v_max_);
    } else {
      follow_.add(kind_, max_speed_1s_, w_.speed_mps[lead.slot], w_.type_of(lead.slot).decel_mps2, lead.gap_m, v_max_,
                  out, v_max_);
    }
    return;
  }
  double future;
  if (lead.slot < 0) {
    future = safe_stop_speed_euler(dist, t.decel_mps2, t.tau_s, dt_);
  } else {
    const double b = std::max(t.decel_mps2, w_.type_of(lead.slot).decel_mps2);
    future = safe_stop_speed_euler(lead.gap_m - t.min_gap_m + brake_gap_euler(w_.speed_mps[lead.slot], b, 0.0, dt_),
                                   t.decel_mps2, t.tau_s, dt_);
  }
  *out = std::min(v_max_, future);
}

bool queue_lane_speeds(AnticipationQueue& q, const World& w, int i, const int n[2], const Neighbour& own_lead,
                       const Neighbour neigh_lead[2], LaneSpeeds out[2]) {
  const int route = w.route[i];
  const bool own_accelerating = own_lead.slot >= 0 && w.accel_mps2[own_lead.slot] > 0.0;
  bool own_queued[2] = {false, false}, acc_of[2] = {false, false};  // own lane: per accelerating flag
  q.begin(i);
  for (int d = 0; d < 2; ++d) {
    if (n[d] < 0) continue;
    const Neighbour& nl = neigh_lead[d];
    const bool accelerating = (nl.slot >= 0 && w.accel_mps2[nl.slot] > 0.0) || own_accelerating;
    acc_of[d] = accelerating;
    q.add(nl, w.routes.best_lanes_length(route, n[d]), accelerating, &out[d].neigh_v);
    if (!own_queued[accelerating]) {
      q.add(own_lead, w.routes.best_lanes_length(route, w.lane[i]), accelerating, &out[d].this_v);
      own_queued[accelerating] = true;
    }
  }
  return n[0] >= 0 && n[1] >= 0 && acc_of[0] == acc_of[1];
}

void lane_speeds(const World& w, int i, const int n[2], const Neighbour& own_lead, const Neighbour neigh_lead[2],
                 LaneSpeeds out[2]) {
  AnticipationQueue q(w);
  const bool left_shares_own_v = queue_lane_speeds(q, w, i, n, own_lead, neigh_lead, out);
  q.flush();
  if (left_shares_own_v) out[1].this_v = out[0].this_v;
}

Want strategic_want(const World& w, int i) {
  const int lane = w.lane[i], route = w.route[i];
  const VehicleType& t = w.type_of(i);
  if (t.lc_strategic < 0.0) return {};
  const int best = w.routes.best_lane(route, lane);
  if (is_best_lane(w, route, best, lane)) return {};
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
  auto is_best = [&](int l) { return is_best_lane(w, route, best, l); };
  // SUMO: between two best lanes the change counts as one towards the best lane.
  const int best_offset = !is_best(lane)    ? w.net.lanes[best].index - w.net.lanes[lane].index
                          : is_best(target) ? dir
                                            : 0;
  const bool to_best = (dir < 0 && best_offset < 0) || (dir > 0 && best_offset > 0);
  if (to_best) return false;  // both rules below need a change that is not towards the best lane
  const double max_jam = std::max(occupation(w, route, target), occupation(w, route, lane));
  const double neigh_left_place = std::max(0.0, w.routes.best_lanes_length(route, target) - w.pos_m[i] - max_jam);
  const double la_dist = strategic_lookahead(w, i, dir);
  if (neigh_left_place / (std::abs(best_offset) + 2) < la_dist) return true;
  return best_offset == 0 && neigh_left_place * 2.0 < la_dist;
}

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
  if (w.speed_gain_prob[i] < gain_thresholds(t).left) v_safe = std::max(v_safe, v_l);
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
                   const Neighbour& neigh_lead, LaneSpeeds s, bool strategic_this_way) {
  const VehicleType& t = w.type_of(i);
  const double dt = w.cfg.step_length_s;
  const double v = w.speed_mps[i];
  const int route = w.route[i], lane = w.lane[i];
  if (dir > 0) s.this_v = std::min(s.this_v, ovr.v_safe);
  const double rel_gain = (s.neigh_v - s.this_v) / std::max(s.neigh_v, kRelGainMinSpeed_mps);
  const GainThresholds thr = gain_thresholds(t);
  const double neigh_dist = w.routes.best_lanes_length(route, n);
  // Evaluated only where a speed-gain change is otherwise due (a division on every call otherwise).
  auto long_enough = [&] { return neigh_dist / std::max(kMinSpeedForTime_mps, v) > kSpeedGainMinAhead_s; };
  double& sg = w.speed_gain_prob[i];
  if (dir < 0) {
    if (s.this_v - kRightSlowerTolerance_mps > s.neigh_v) {
      if (sg < 0.0) sg *= w.sg_decay;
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
      if (v >= kCongestedSpeed_mps && own_lead.slot >= 0 && w.max_speed(own_lead.slot) < v_max) {
        full_gap = std::min(full_gap, own_lead.gap_m - t.min_gap_m);
        full_seconds = std::min(full_seconds, full_gap / (v_max - w.speed_mps[own_lead.slot]));
        sg += dt * (v_max - w.max_speed(own_lead.slot)) / std::max(v_max, kRelGainMinSpeed_mps);
      }
      w.keep_right_prob[i] += dt * (full_seconds / acceptance) / kKeepRightTime_s;
      if (t.lc_keep_right > 0.0 && w.keep_right_prob[i] * t.lc_keep_right > 1.0) return {-1, Reason::KeepRight, false};
    }
    if (sg < -thr.right && long_enough()) return {-1, Reason::SpeedGain, false};
  } else {
    if (s.this_v > s.neigh_v) {
      if (sg > 0.0) sg *= w.sg_decay;
    } else if (s.this_v == s.neigh_v) {
      if (sg > 0.0) sg *= w.sg_decay_equal;
    } else {
      sg += dt * rel_gain;
    }
    if (sg > thr.left && (rel_gain > kNumericalEps || ovr.push_left) && long_enough())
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
  const int target = lc_neighbour(w, lane, dir);
  if (target < 0 || !keeps_route(w, i, lane, target) || strategic_stay(w, i, dir, target)) return {};
  const VehicleType& t = w.type_of(i);
  const GainThresholds thr = gain_thresholds(t);
  const double sg = w.speed_gain_prob[i];
  const double inconvenience = std::min(1.0, dir < 0 ? sg / thr.right : -sg / thr.left);
  if (inconvenience > t.lc_cooperative) return {};
  return {dir, Reason::Cooperative, false};
}

}  // namespace fastsim
