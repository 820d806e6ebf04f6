// SUMO 1.15's MSLCM_LC2013::informLeader / informFollower for the Euler update, dt-general where SUMO
// is (SUMO mixes "per step" and "per second" in places; at dt = 1 s both agree). Gaps below are SUMO's:
// net of the follower's minGap; our neighbour look-ups give bumper gaps.
#include "sim/lane_change/lane_change_help.hpp"

#include <algorithm>
#include <limits>

#include "sim/models/braking.hpp"
#include "sim/models/car_following.hpp"

namespace fastsim {
namespace {

constexpr double kUrgency = 2.0;                    // LC2013's URGENCY: remaining time is halved
constexpr double kMinFallBehind_mps2 = 7.0 / 3.6;   // MIN_FALLBEHIND: least decel to fall behind a leader
constexpr double kHelpDecelFactor = 1.0;            // the follower helps with 1 s of its decel
constexpr double kCutInLeftSpeed_mps = 27.0;        // CUT_IN_LEFT_SPEED_THRESHOLD
constexpr double kMaxOnRampLength_m = 200.0;        // MAX_ONRAMP_LENGTH: longer lanes count as on-ramps
constexpr double kAdviceTolerance_mps = 1e-9;       // rounding slack when comparing with the braking floor
constexpr double kStepsPerSecondConfusion = 0.001;  // STEPS2TIME applied to a value already in seconds

double min_next_speed(const World& w, int j) {
  return std::max(0.0, w.speed_mps[j] - w.type_of(j).decel_mps2 * w.cfg.step_length_s);
}

// SUMO's followSpeed of vehicle j behind a leader at v_lead (decel b_lead), net gap `net`.
double follow_speed(const World& w, int j, double net, double v_lead, double b_lead) {
  return cf_follow_speed(w.cf_of(j), w.speed_mps[j], v_lead, b_lead, net + w.type_of(j).min_gap_m, w.follow_v0(j),
                         w.cfg.step_length_s);
}

// The secure gap follower f needs behind a leader at v_lead with decel b_lead, f driving v_f.
double secure_gap(const World& w, int f, double v_f, double v_lead, double b_lead) {
  return cf_secure_gap(w.cf_of(f), v_f, v_lead, b_lead, w.cfg.step_length_s);
}

// LC2013's overtakeDistance: how far `follower` must gain on `leader` to be ahead of it at a secure gap.
double overtake_distance(const World& w, int follower, int leader, double net_gap, double v_follower, double v_leader) {
  const VehicleType& tl = w.type_of(leader);
  const double d = net_gap + tl.length_m + tl.min_gap_m + w.type_of(follower).length_m +
                   secure_gap(w, leader, v_leader, v_follower, w.type_of(follower).decel_mps2);
  return std::max(d, 0.0);
}

// informLeader: returns the changer's planned speed, or a negative value when it overtakes the leader
// (then the follower is not informed).
double inform_leader(World& w, int i, const UrgentChange& c, double remaining_s) {
  const double dt = w.cfg.step_length_s;
  const VehicleType& t = w.type_of(i);
  const double v = w.speed_mps[i];
  double planned = std::min(v, cf_stop_speed(w.cf_of(i), v, c.left_space_m, w.follow_v0(i), dt));
  if (w.coop_speed_mps[i] < planned) planned = w.coop_speed_mps[i];  // advice received in this pass
  const int nv = c.lead.slot;
  if (nv < 0) return planned;
  const double v_l = w.speed_mps[nv];
  const double b_l = w.type_of(nv).decel_mps2;
  const double gap = c.lead.gap_m - t.min_gap_m;
  const double neigh_next_speed = v_l - std::max(1.0, -w.accel_mps2[nv]) * dt;
  const double neigh_next_gap = gap + (neigh_next_speed - planned) * dt;
  const double target = std::max(min_next_speed(w, i), follow_speed(w, i, neigh_next_gap, neigh_next_speed, b_l));
  if (!c.blocked_by_lead) {
    // Not blocked by it now: stay far enough behind it.
    advise_speed(w, i, target);
    return std::min(target, planned);
  }
  const double overtake_dist = overtake_distance(w, i, nv, gap, v, v_l);
  const double dv = planned - v_l;
  const double overtake_time = dv > 0.0 ? overtake_dist / dv : remaining_s + 1.0;
  const bool overtake_right_forbidden = c.dir > 0 && v >= kCongestedSpeed_mps;  // the leader is on our left
  const bool no_space = c.left_space_m - brake_gap_euler(v, t.decel_mps2, t.tau_s, dt) < overtake_dist;
  if (dv < 0.0 || overtake_right_forbidden || no_space || remaining_s < overtake_time) {
    // Cannot overtake: fall in behind it smoothly.
    if (target < v) {
      const double decel = std::min(t.decel_mps2, std::max(kMinFallBehind_mps2, (v - target) / remaining_s));
      const double next = std::min(planned, std::max(0.0, v - decel * dt));
      advise_speed(w, i, next);
      return next;
    }
    advise_speed(w, i, target);
    return planned;
  }
  // Overtaking it: the leader is asked not to accelerate.
  advise_speed(w, nv, v_l);
  return -1.0;
}

void inform_follower(World& w, int i, const UrgentChange& c, double remaining_s, double planned) {
  const int nv = c.follow.slot;
  if (nv < 0) return;
  const double dt = w.cfg.step_length_s;
  const VehicleType& t = w.type_of(i);
  const double v = w.speed_mps[i], v_f = w.speed_mps[nv];
  const double gap = c.follow.gap_m - w.type_of(nv).min_gap_m;
  if (!c.blocked_by_follow) {
    // Only the leader blocks: keep the follower from closing the gap we will need.
    const double vsafe1 = follow_speed(w, nv, gap + planned * dt, planned, t.decel_mps2);
    advise_speed(w, nv, follow_speed(w, nv, gap + (planned - vsafe1) * dt, planned, t.decel_mps2));
    return;
  }
  w.blocking_follower_dir[nv] = static_cast<int8_t>(c.dir);
  // Fast enough to cut in without help?
  if (planned - v_f >= kHelpOvertake_mps) {
    const double needed = secure_gap(w, nv, v_f, planned, t.decel_mps2);
    if ((needed - gap) / remaining_s < planned - v_f) {
      advise_speed(w, nv, planned - kHelpOvertake_mps);
      return;
    }
  }
  const double help_decel = w.type_of(nv).decel_mps2 * kHelpDecelFactor;
  const double neigh_new_speed = std::max(0.0, v_f - help_decel * dt);
  const double neigh_new_speed_1s = std::max(0.0, v_f - help_decel);
  const double dv = planned - neigh_new_speed_1s;
  const double decel_gap = gap + dv;
  const double secure = secure_gap(w, nv, neigh_new_speed_1s, planned, t.decel_mps2);
  if (decel_gap > 0.0 && decel_gap >= secure) {
    // Braking helps: the speed that is safe behind us next step (computed twice, an upper bound).
    const double vsafe1 = std::max(neigh_new_speed, follow_speed(w, nv, gap + planned * dt, planned, t.decel_mps2));
    advise_speed(w, nv,
                 std::max(neigh_new_speed, follow_speed(w, nv, gap + (planned - vsafe1) * dt, planned, t.decel_mps2)));
  } else if (dv > 0.0 && dv * remaining_s > secure - decel_gap + kPositionEps_m) {
    advise_speed(w, nv, neigh_new_speed);  // braking opens the gap in time
  } else if (c.dir < 0 && v_f >= kCongestedSpeed_mps) {
    advise_speed(w, nv, std::max(neigh_new_speed, kHelpOvertake_mps));  // it may not overtake us on the right
  } else {
    // Let it pass: it may not speed up much, and we slow down to open the gap behind it.
    double v_help = std::max(v_f, v + kHelpOvertake_mps);
    const double lane_length = w.net.lanes[w.lane[i]].length_m;
    if (v_f > v && (c.dir < 0 || (c.dir > 0 && planned > kCutInLeftSpeed_mps) ||
                    (c.dir > 0 && lane_length > kMaxOnRampLength_m))) {
      // Slowing it a little makes later followers slow enough to help.
      v_help = std::max(neigh_new_speed, v + kHelpOvertake_mps);
      if ((v_f - v) / help_decel < remaining_s) {
        advise_speed(w, nv, v_help);
        return;
      }
    }
    advise_speed(w, nv, v_help);
    const double need_dv = overtake_distance(w, nv, i, gap, v_help, planned) / remaining_s;
    advise_speed(w, i, std::max(v_help - need_dv, v - t.decel_mps2 * dt));
  }
}

}  // namespace

void advise_speed(World& w, int j, double v_mps) {
  if (v_mps + kAdviceTolerance_mps < min_next_speed(w, j)) return;
  w.coop_speed_mps[j] = std::min(w.coop_speed_mps[j], v_mps);
}

void ask_for_help(World& w, int i, const UrgentChange& c) {
  const double dt = w.cfg.step_length_s;
  constexpr double kNumericalEps = 1e-6;
  // SUMO floors this at STEPS2TIME(TS), and TS is already in seconds: the floor is dt / 1000, not dt.
  // It matters: near the lane end less than a step remains, and an overtaking manoeuvre is then refused.
  const double remaining_s =
      std::max(dt * kStepsPerSecondConfusion, c.left_space_m / std::max(w.lookahead_speed_mps[i], kNumericalEps) /
                                                  std::max(1, c.lanes_to_cross) / kUrgency);
  const double planned = inform_leader(w, i, c, remaining_s);
  if (planned >= 0.0) inform_follower(w, i, c, remaining_s, planned);
}

}  // namespace fastsim
