// Approach announcements at junction links (SUMO's setApproaching, getMinimalArrivalTime); the time-window
// conflict test (MSLink::blockedByFoe) is inline in sim/junctions/approach.hpp.
#include "sim/junctions/approach.hpp"

#include <algorithm>
#include <cmath>

#include "sim/models/braking.hpp"

namespace fastsim {
namespace {

constexpr double kHaltingSpeed_mps = 0.1;  // SUMO_const_haltingSpeed: the slowest assumed cruise

// SUMO keeps times in milliseconds (TIME2STEPS rounds): ties between announced times matter.
double to_ms(double t_s) { return std::floor(t_s * 1000.0 + 0.5) / 1000.0; }

}  // namespace

double minimal_arrival_time_s(double dist, double v, double arrival_speed, double accel, double decel) {
  if (dist <= 0.0) return 0.0;
  const double a = arrival_speed >= v ? accel : -decel;
  const double accel_time = a == 0.0 ? 0.0 : (arrival_speed - v) / a;
  const double accel_way = accel_time * (arrival_speed + v) * 0.5;
  if (dist >= accel_way) return accel_time + (dist - accel_way) / std::max({v, arrival_speed, kHaltingSpeed_mps});
  return -(v - std::sqrt(std::max(0.0, v * v + 2.0 * a * dist))) / a;
}

double foe_arrival_braking_s(double arrival_s, double foe_decel, double foe_arrival_s, double impatience,
                             double foe_dist_m, double dt, double* speed_braking) {
  constexpr double kBrakingArrivalDelay_s = 30.0;  // SUMO: a foe that can stop arrives 30 s later
  // Both enter the junction in the same step: no braking helps.
  if (std::floor(arrival_s / dt + 1e-9) == std::floor(foe_arrival_s / dt + 1e-9)) return foe_arrival_s;
  const double arrival = std::ceil(arrival_s / dt - 1e-9) * dt;  // the ego's actual arrival is on a step
  const double m = foe_decel * impatience;                        // the braking the ego counts on
  const double span = foe_arrival_s - arrival;
  const double d = span * m, a = span * d / 2.0;
  // Times here count from the step's start, SUMO's from its end (SIMSTEP; arrivals are announced as
  // SIMSTEP - DELTA_T + t): the foe's mean speed to the link, and where it is when the ego arrives.
  const double v = foe_dist_m / foe_arrival_s;
  const double dist2 = foe_dist_m - v * (arrival - dt);
  const double disc = 4.0 * (v - d) * (v - d) - 8.0 * m * a;
  if (0.5 * v * v / m <= dist2 || disc < 0.0) {  // (disc < 0: SUMO's NaN; it can stop then)
    *speed_braking = 0.0;
    return foe_arrival_s + kBrakingArrivalDelay_s;
  }
  const double x = (std::sqrt(disc) * -0.5 - d + v) / m;  // how much later it arrives braking
  *speed_braking = v - (span + x) * m;
  return to_ms(foe_arrival_s + x);
}

void announce_approach(World& w, int self, double v_link, double link_cap, double leave_cap) {
  const VehicleType& t = w.type_of(self);
  const Link& lk = w.net.links[w.approach_link[self]];
  const double dist = w.approach_dist_m[self];
  const double lane_max = w.net.lanes[lk.from_lane].speed_mps * w.speed_factor[self];
  double arrival_speed = std::min({speed_after_distance(dist, v_link, t.accel_mps2), lane_max, link_cap});
  double window_dist = dist;
  int window_link = w.approach_link[self];  // the link whose internal lanes the window is announced for
  // A split left turn (SUMO's cont link, always open) is a foe of the minor links at its internal
  // junction, where it crosses them: SUMO's foe link there is the one out of the first internal lane,
  // approached at the speed it leaves that lane with (the minor vehicle yields to that window).
  const int inner = w.net.internal_junction_link(window_link);
  if (inner >= 0) {
    const Lane& first = w.net.lanes[lk.next_lane];
    arrival_speed = std::min(first.speed_mps * w.speed_factor[self],
                             speed_after_distance(first.length_m, arrival_speed, t.accel_mps2));
    window_dist = dist + first.length_m;
    window_link = inner;
  }
  // The window lasts until the vehicle has left the junction from there.
  const int lane = w.net.links[window_link].next_lane;
  const double via_len = w.net.internal_length(window_link);
  const double arrival =
      to_ms(minimal_arrival_time_s(window_dist, v_link, arrival_speed, t.accel_mps2, t.decel_mps2));
  const double leave_speed = std::min({w.net.lanes[lane].speed_mps * w.speed_factor[self],
                                       speed_after_distance(via_len, arrival_speed, t.accel_mps2), leave_cap});
  w.approach_arrival_s[self] = arrival;
  w.approach_window_dist_m[self] = window_dist;
  w.approach_can_stop[self] = window_dist >= brake_gap_euler(v_link, t.decel_mps2, t.tau_s, w.cfg.step_length_s);
  w.approach_arrival_speed_mps[self] = arrival_speed;
  w.approach_leave_speed_mps[self] = leave_speed;
  w.approach_leave_s[self] =
      to_ms(arrival + (via_len + w.length_m[self]) / std::max(kIdmNumericalEps, 0.5 * (arrival_speed + leave_speed)));
}

}  // namespace fastsim
