// Euler-discretised braking (SUMO's MSCFModel::brakeGapEuler / maximumSafeStopSpeedEuler).
// Shared by the car-following models for stops that must be reached exactly.
#pragma once
#include <algorithm>
#include <cmath>

namespace fastsim {

// SUMO's estimateSpeedAfterDistance: the speed after covering `dist` from v at constant accel.
inline double speed_after_distance(double dist, double v, double accel) {
  return std::sqrt(std::max(0.0, v * v + 2.0 * accel * dist));
}

// Distance covered while braking from v with decel b in steps of dt, plus the reaction distance v*tau.
inline double brake_gap_euler(double v, double b, double tau, double dt) {
  const double n = std::floor(v / (b * dt));
  return dt * (n * v - b * dt * n * (n + 1.0) / 2.0) + v * tau;
}

// Largest speed v such that driving at v for one step, then braking by b*dt per step (reaction t),
// stops within gap g.
inline double safe_stop_speed_euler(double gap, double b, double t, double dt) {
  constexpr double kNumericalEps = 0.001;  // SUMO reduces the gap by NUMERICAL_EPS
  const double g = gap - kNumericalEps;
  if (g <= 0.0) return 0.0;
  const double B = b * dt, s = dt;
  const double n = std::floor(0.5 - (t - 0.5 * std::sqrt(s * s + 4.0 * (s * (2.0 * g / B - t) + t * t))) / s);
  const double h = 0.5 * n * (n - 1.0) * B * s + n * B * t;
  return std::max(0.0, n * B + (g - h) / (n * s + t));
}

// SUMO's MSCFModel::freeSpeed towards a lower limit `v_lim` at `seen` under the Euler update: braking
// with b for y whole steps and driving v_lim in the last one covers (y^2 + y) b dt^2 / 2 + y v_lim dt;
// what is left of `seen` is spread over the y + 1 steps.
inline double free_speed_towards_limit_euler(double v_lim, double b, double seen, double dt) {
  const double v = v_lim * dt;  // the distance of one step at the limit
  if (seen < v) return v_lim;
  const double bb = b * dt * dt;
  const double y = std::max(0.0, ((std::sqrt((bb + 2.0 * v) * (bb + 2.0 * v) + 8.0 * bb * seen) - bb) * 0.5 - v) / bb);
  const double y_full = std::floor(y);
  const double exact_gap = (y_full * y_full + y_full) * 0.5 * bb + y_full * v + (y > y_full ? v : 0.0);
  return std::max(0.0, seen - exact_gap) / (y_full + 1.0) / dt + y_full * b * dt + v_lim;
}

}  // namespace fastsim
