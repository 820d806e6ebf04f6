// The Krauss model as SUMO 1.15 implements it (MSCFModel_Krauss, MSCFModel): safe speeds from
// Euler-discretised braking distances with the leader braking at max(own, leader) decel, the
// emergency correction, and dawdling (sigma) applied after the safety bound. Pure scalar functions;
// gaps are net gaps (leader back - own front - own minGap).
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/models/braking.hpp"

namespace fastsim {

struct KraussParams {
  double accel_mps2 = 2.6;
  double decel_mps2 = 4.5;
  double emergency_decel_mps2 = 9.0;
  double tau_s = 1.0;
  double sigma = 0.5;
};

// SUMO's calculateEmergencyDeceleration: the least constant deceleration that stops behind a leader
// braking at b_lead (if that is at most b_lead), else the one that stops behind a leader braking as
// hard as we do; a gap of 0 or less: the emergency deceleration.
inline double krauss_emergency_decel(const KraussParams& p, double v, double v_lead, double b_lead, double net_gap) {
  if (net_gap <= 0.0) return p.emergency_decel_mps2;
  const double b1 = 0.5 * v * v / (net_gap + 0.5 * v_lead * v_lead / b_lead);
  if (b1 <= b_lead) return b1;
  return 0.5 * (v * v - v_lead * v_lead) / net_gap;
}

// SUMO's maximumSafeFollowSpeed: stop within the gap plus the leader's braking distance (with the
// gap already negative: brake at the emergency deceleration), then the emergency correction that
// spreads a too-hard deceleration (1.2 x the one that just avoids a crash, at least decel, at most
// the one first planned).
inline double krauss_safe_follow_speed(const KraussParams& p, double v, double v_lead, double b_lead, double net_gap,
                                       double dt) {
  constexpr double kEmergencyAmplifier = 1.2;  // SUMO's EMERGENCY_DECEL_AMPLIFIER
  constexpr double kNumericalEps = 1e-3;       // SUMO's NUMERICAL_EPS in the comparison with decel
  const double b = p.decel_mps2;
  double vsafe = net_gap >= 0.0 ? safe_stop_speed_euler(net_gap + brake_gap_euler(v_lead, std::max(b, b_lead), 0.0, dt),
                                                        b, p.tau_s, dt)
                                : std::max(0.0, v - p.emergency_decel_mps2 * dt);
  if (b != p.emergency_decel_mps2) {
    const double planned = (v - vsafe) / dt;
    if (planned > b + kNumericalEps) {
      const double decel =
          std::min(std::max(kEmergencyAmplifier * krauss_emergency_decel(p, v, v_lead, b_lead, net_gap), b), planned);
      vsafe = std::max(0.0, v - decel * dt);
    }
  }
  return vsafe;
}

// Krauss followSpeed: min(safe speed, v + a dt, v0).
inline double krauss_follow_speed(const KraussParams& p, double v, double v_lead, double b_lead, double net_gap,
                                  double v0, double dt) {
  return std::min({krauss_safe_follow_speed(p, v, v_lead, b_lead, net_gap, dt), v + p.accel_mps2 * dt, v0});
}

// Krauss stopSpeed: stop within `gap` with reaction time dt (not tau).
inline double krauss_stop_speed(const KraussParams& p, double v, double gap, double v0, double dt) {
  return std::min({safe_stop_speed_euler(gap, p.decel_mps2, dt, dt), v + p.accel_mps2 * dt, v0});
}

// Free road: accelerate by a dt up to v0; above v0 (a slower lane) decelerate by at most b dt.
inline double krauss_free_speed(const KraussParams& p, double v, double v0, double dt) {
  return v <= v0 ? std::min(v + p.accel_mps2 * dt, v0) : std::max(v0, v - p.decel_mps2 * dt);
}

// secureGap = max(0, brakeGap(v, b, tau) - brakeGap(vL, max(b, bL), 0)).
inline double krauss_secure_gap(const KraussParams& p, double v, double v_lead, double b_lead, double dt) {
  return std::max(0.0, brake_gap_euler(v, p.decel_mps2, p.tau_s, dt) -
                           brake_gap_euler(v_lead, std::max(p.decel_mps2, b_lead), 0.0, dt));
}

// SUMO's finalizeSpeed + dawdle2: v_pos is the safe speed of all constraints; r ~ U[0, 1).
inline double krauss_dawdle(const KraussParams& p, double v, double v_pos, double r, double dt) {
  const double v_min = std::min(std::max(0.0, v - p.decel_mps2 * dt), std::max(v_pos, v - p.emergency_decel_mps2 * dt));
  const double v_max = std::max(v_min, std::min(v + p.accel_mps2 * dt, v_pos));
  // SUMO compares the speed with the acceleration here (m/s against m/s^2), as written.
  const double v_dawdled =
      v_max < p.accel_mps2 ? v_max - p.sigma * v_max * r * dt : v_max - p.sigma * p.accel_mps2 * r * dt;
  return std::max(v_min, std::max(0.0, v_dawdled));
}

}  // namespace fastsim
