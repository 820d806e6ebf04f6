// Approach announcements at junction links and their time windows (SUMO's ApproachingVehicleInformation):
// every vehicle announces, for the next link ahead that needs a decision, when it arrives and leaves and
// at which speeds; junction decisions compare these windows.
#pragma once
#include "sim/step/world.hpp"

namespace fastsim {

// SUMO's MSCFModel::getMinimalArrivalTime: time to cover `dist` from speed v reaching `arrival_speed`
// (accelerating or braking as late as possible, then cruising; cruising at least at 0.1 m/s).
double minimal_arrival_time_s(double dist, double v, double arrival_speed, double accel, double decel);

// Planning: announces the vehicle's approach to its next decision link, zipper or priority (SUMO's
// setApproaching): arrival speed from the speed planned so far `v_link` accelerating over the distance, bounded by the
// lane's limit and by `link_cap` (the follow speeds of leaders before the link: a queued vehicle arrives at its current
// pace), the minimal arrival time, and leave time and speed over the internal lane (bounded by `leave_cap`).
void announce_approach(World& w, int self, double v_link, double link_cap, double leave_cap = kNoCap);

// SUMO's unsafeMergeSpeeds: the follower could not stop behind a leader braking from its speed.
inline bool unsafe_merge(double leader_speed, double follower_speed, double leader_decel, double follower_decel) {
  return leader_speed * leader_speed / leader_decel <= follower_speed * follower_speed / follower_decel;
}

// SUMO's MSLink::computeFoeArrivalTimeBraking, in times relative to now (s): when an impatient ego
// (impatience > 0) arrives at `arrival_s`, before foe f's announced arrival, it counts on the foe braking
// with decel x impatience only. Returns the foe's arrival then; *speed_braking becomes its arrival speed
// (0, and 30 s later, if that gentle braking stops it before the link). With a small impatience the foe
// barely slows: a waiting minor vehicle then sees it arrive at nearly full speed.
double foe_arrival_braking_s(double arrival_s, double foe_decel, double foe_arrival_s, double impatience,
                             double foe_dist_m, double dt, double* speed_braking);

// SUMO's blockedByFoe: whether foe f's announced window conflicts with self's, given the junction's
// look-ahead (1 s at priority links, 4 s at zipper links); following or leading a foe only conflicts
// when both enter the same lane (then within the look-ahead or at speeds that could not be braked for).
// `impatience` in [0, 1] (SUMO: waiting time / 180 s) makes the foe's arrival later if it could stop.
// Inline: the zipper and priority decisions call it for every foe in sight.
inline bool approach_windows_conflict(const World& w, int self, int f, double lookahead_s, bool same_target,
                                      double impatience = 0.0) {
  const VehicleType &t = w.type_of(self), &ft = w.type_of(f);
  const double t_ego = w.approach_arrival_s[self], ego_leave = w.approach_leave_s[self];
  const double foe_leave = w.approach_leave_s[f];
  double t_foe = w.approach_arrival_s[f];
  // The foe's arrival speed if it brakes (SUMO's arrivalSpeedBraking: 0 when it can stop before the link).
  double foe_speed_braking = w.approach_can_stop[f] ? 0.0 : w.approach_arrival_speed_mps[f];
  // An impatient driver counts on the foe braking gently for it.
  if (impatience > 0.0 && t_ego < t_foe)
    t_foe = (1.0 - impatience) * t_foe +
            impatience * foe_arrival_braking_s(t_ego, ft.decel_mps2, t_foe, impatience, w.approach_window_dist_m[f],
                                               w.cfg.step_length_s, &foe_speed_braking);
  if (foe_leave < t_ego)  // we would follow it
    return same_target && (t_ego - foe_leave < lookahead_s ||
                           unsafe_merge(w.approach_leave_speed_mps[f], w.approach_arrival_speed_mps[self],
                                        ft.decel_mps2, t.decel_mps2));
  if (t_foe > ego_leave + lookahead_s)  // we would lead: unsafe only if it could not stop behind us
    return same_target &&
           unsafe_merge(w.approach_leave_speed_mps[self], foe_speed_braking, t.decel_mps2, ft.decel_mps2);
  return true;  // the windows overlap
}

}  // namespace fastsim
