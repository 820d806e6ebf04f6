// The Intelligent Driver Model as SUMO 1.15 implements it (MSCFModel_IDM): pure scalar functions.
// Gaps are bumper gaps (leader back - own front); s* adds minGap when respect_min_gap is set.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "sim/models/braking.hpp"
#include "sim/models/vehicle_type.hpp"

namespace fastsim {

struct IdmParams {
  double accel_mps2 = 2.6;
  double decel_mps2 = 4.5;
  double tau_s = 1.0;
  double min_gap_m = 2.5;
  double delta = 4.0;
  double stepping_s = 0.25;  // SUMO integrates IDM in sub-steps of 0.25 s within a step
};

inline IdmParams idm_params(const VehicleType& t) {
  IdmParams p;
  p.accel_mps2 = t.accel_mps2;
  p.decel_mps2 = t.decel_mps2;
  p.tau_s = t.tau_s;
  p.min_gap_m = t.min_gap_m;
  return p;
}

constexpr double kIdmNumericalEps = 0.001;  // SUMO's NUMERICAL_EPS guarding the singularities
constexpr double kFreeRoadGap = std::numeric_limits<double>::infinity();

inline double pow_delta(double x, double delta) { return delta == 4.0 ? (x * x) * (x * x) : std::pow(x, delta); }

inline double two_sqrt_ab(const IdmParams& p) { return 2.0 * std::sqrt(p.accel_mps2 * p.decel_mps2); }

// Desired gap s*(v, dv) = [s0] + max(0, v*T + v*dv / (2 sqrt(a b))); `tsab` is 2 sqrt(a b).
inline double idm_desired_gap(const IdmParams& p, double v, double v_lead, double tsab, bool respect_min_gap) {
  const double s = std::max(0.0, v * p.tau_s + v * (v - v_lead) / tsab);
  return respect_min_gap ? s + p.min_gap_m : s;
}

// One evaluation of the IDM acceleration a(1 - (v/v0)^delta - (s*/s)^2); an infinite gap is a free road.
inline double idm_accel(const IdmParams& p, double v, double v_lead, double gap_m, double v0,
                        bool respect_min_gap = true) {
  const double free_term = pow_delta(v / std::max(kIdmNumericalEps, v0), p.delta);
  if (std::isinf(gap_m)) return p.accel_mps2 * (1.0 - free_term);
  const double s_star = idm_desired_gap(p, v, v_lead, two_sqrt_ab(p), respect_min_gap);
  const double gap = std::max(kIdmNumericalEps, gap_m);
  return p.accel_mps2 * (1.0 - free_term - (s_star * s_star) / (gap * gap));
}

// What one step of the integration needs besides the vehicle: the sub-step count and length for a step
// length, and 1 / (2 sqrt(a b)). Computed once per vehicle type and world (car_follow_params).
struct IdmStepConstants {
  double dt = 0.0;  // the step length these were computed for
  int iterations = 1;
  double h = 0.0;
  double two_sqrt_ab = 0.0;
  double inv_two_sqrt_ab = 0.0;
};

inline IdmStepConstants idm_step_constants(const IdmParams& p, double dt) {
  IdmStepConstants k;
  k.dt = dt;
  k.iterations = std::max(1, static_cast<int>(dt / p.stepping_s + 0.5));
  k.h = dt / k.iterations;
  k.two_sqrt_ab = two_sqrt_ab(p);
  k.inv_two_sqrt_ab = 1.0 / k.two_sqrt_ab;
  return k;
}

// SUMO's IDM _v: the speed after dt, integrated in sub-steps with the leader's speed held constant.
inline double idm_next_speed(const IdmParams& p, const IdmStepConstants& k, double v, double v_lead, double gap_m,
                             double v0, bool respect_min_gap = true) {
  const double inv_v0 = 1.0 / std::max(kIdmNumericalEps, v0);
  const double s0 = respect_min_gap ? p.min_gap_m : 0.0;
  const bool free_road = std::isinf(gap_m);
  const double h = k.h;
  double speed = v, gap = gap_m;
  for (int i = 0; i < k.iterations; ++i) {
    double acc = 1.0 - pow_delta(speed * inv_v0, p.delta);
    if (!free_road) {
      const double s_star = std::max(0.0, speed * p.tau_s + speed * (speed - v_lead) * k.inv_two_sqrt_ab) + s0;
      const double ratio = s_star / std::max(kIdmNumericalEps, gap);
      acc -= ratio * ratio;
    }
    speed = std::max(0.0, speed + p.accel_mps2 * acc * h);
    gap -= std::max(0.0, (speed - v_lead) * h);
  }
  return speed;
}

// idm_next_speed (minGap respected) for kIdmBatch independent cases of one vehicle type at once, as one
// vector computation (GCC vector extensions: AVX-512/AVX with -march=native, SSE2 pairs otherwise): a
// single integration is a chain of divisions, several chains side by side cost about as much as one.
// Every array holds kIdmBatch cases (callers pad unused ones with a copy of a real case). Every result
// equals the scalar call's bit for bit (same operations in the same order; v > 0 ? v : 0 is
// std::max(0.0, v)).
constexpr int kIdmVecWidth = 8;  // one AVX-512 register of doubles (GCC splits it for narrower targets)
constexpr int kIdmChains = 2;    // independent vectors in flight: their division latencies overlap
constexpr int kIdmBatch = kIdmVecWidth * kIdmChains;
inline void idm_next_speeds(const IdmParams& p, const IdmStepConstants& k, const double* v, const double* v_lead,
                            const double* gap_m, const double* v0, double* out) {
  if (p.delta != 4.0) {  // pow() has no vector form: one by one
    for (int j = 0; j < kIdmBatch; ++j) out[j] = idm_next_speed(p, k, v[j], v_lead[j], gap_m[j], v0[j], true);
    return;
  }
  typedef double Vec __attribute__((vector_size(kIdmVecWidth * sizeof(double))));
  const Vec zero = {}, one = zero + 1.0, eps = zero + kIdmNumericalEps;
  const Vec tau = zero + p.tau_s, inv_tsab = zero + k.inv_two_sqrt_ab, s0 = zero + p.min_gap_m;
  const Vec accel = zero + p.accel_mps2, h = zero + k.h;
  Vec speed[kIdmChains], lead[kIdmChains], gap[kIdmChains], inv_v0[kIdmChains];
  for (int c = 0; c < kIdmChains; ++c) {
    const int at = c * kIdmVecWidth;
    Vec desired;
    std::memcpy(&speed[c], v + at, sizeof(Vec));
    std::memcpy(&lead[c], v_lead + at, sizeof(Vec));
    std::memcpy(&gap[c], gap_m + at, sizeof(Vec));
    std::memcpy(&desired, v0 + at, sizeof(Vec));
    inv_v0[c] = one / (desired > eps ? desired : eps);
  }
  for (int i = 0; i < k.iterations; ++i) {
    for (int c = 0; c < kIdmChains; ++c) {
      Vec s_star = speed[c] * tau + speed[c] * (speed[c] - lead[c]) * inv_tsab;
      s_star = (s_star > zero ? s_star : zero) + s0;
      // An infinite gap (free road) makes the interaction term exactly 0, as the scalar call skips it.
      const Vec ratio = s_star / (gap[c] > eps ? gap[c] : eps);
      const Vec x = speed[c] * inv_v0[c];
      const Vec acc = (one - (x * x) * (x * x)) - ratio * ratio;
      Vec next = speed[c] + accel * acc * h;
      next = next > zero ? next : zero;
      const Vec advance = (next - lead[c]) * h;
      gap[c] = gap[c] - (advance > zero ? advance : zero);
      speed[c] = next;
    }
  }
  for (int c = 0; c < kIdmChains; ++c) std::memcpy(out + c * kIdmVecWidth, &speed[c], sizeof(Vec));
}

inline double idm_next_speed(const IdmParams& p, double v, double v_lead, double gap_m, double v0, double dt,
                             bool respect_min_gap = true) {
  return idm_next_speed(p, idm_step_constants(p, dt), v, v_lead, gap_m, v0, respect_min_gap);
}

// Free road: accelerate towards v0 (or decelerate towards it when faster).
inline double idm_free_speed(const IdmParams& p, const IdmStepConstants& k, double v, double v0) {
  return idm_next_speed(p, k, v, v0, kFreeRoadGap, v0, false);
}
inline double idm_free_speed(const IdmParams& p, double v, double v0, double dt) {
  return idm_free_speed(p, idm_step_constants(p, dt), v, v0);
}

// Stop at an obstacle `gap_m` ahead (lane end, stop line): leader speed 0 and no minGap. SUMO falls back
// to the Euler safe stop speed when IDM would stay at rest short of the stop point.
inline double idm_stop_speed(const IdmParams& p, const IdmStepConstants& k, double v, double gap_m, double v0,
                             bool exact = true) {
  const double dt = k.dt;
  constexpr double kStopReachedGap = 0.01;  // SUMO: a gap below 1 cm counts as arrived
  if (gap_m < kStopReachedGap) return 0.0;
  const double vs = idm_next_speed(p, k, v, 0.0, gap_m, v0, false);
  constexpr double kAtRest = 0.01;
  const double v_stop =
      (v < kAtRest && vs < kAtRest) ? std::min(v0, safe_stop_speed_euler(gap_m, p.decel_mps2, dt, dt)) : vs;
  // IDM's sub-steps chatter near rest (the speed reaches 0, then s* = 0 lets it accelerate again), which
  // can carry the Euler update past the stop point. At a dead end SUMO then stops at the lane end (we
  // bound the step's travel by the gap: `exact`); at a link it rolls over the stop line into the
  // junction, as SUMO's IDM vehicles do at minor links.
  return exact ? std::min(v_stop, gap_m / dt) : v_stop;
}
inline double idm_stop_speed(const IdmParams& p, double v, double gap_m, double v0, double dt, bool exact = true) {
  return idm_stop_speed(p, idm_step_constants(p, dt), v, gap_m, v0, exact);
}

// Net gap (beyond minGap) a follower at v needs behind a leader at v_lead (lane changes, insertion).
inline double idm_secure_gap(const IdmParams& p, const IdmStepConstants& k, double v, double v_lead) {
  return idm_desired_gap(p, v, v_lead, k.two_sqrt_ab, false);
}
inline double idm_secure_gap(const IdmParams& p, double v, double v_lead) {
  return idm_desired_gap(p, v, v_lead, two_sqrt_ab(p), false);
}

// Largest speed whose secure gap fits in net_gap behind a leader at v_lead: v*T + v(v - vL)/(2 sqrt(ab)) = g.
inline double idm_insertion_speed(const IdmParams& p, double net_gap, double v_lead) {
  if (net_gap <= 0.0) return 0.0;
  const double k = 1.0 / two_sqrt_ab(p);
  const double bq = p.tau_s - k * v_lead;
  return (-bq + std::sqrt(bq * bq + 4.0 * k * net_gap)) / (2.0 * k);
}

// SUMO's MSCFModel_IDM::insertionFollowSpeed: the desired speed if its secure gap fits; otherwise one
// IDM step from it, repeated from the result while a further step would still lose 1 m/s or more (a
// speed that is nearly stationary behind this leader at this gap).
inline double idm_insertion_follow_speed(const IdmParams& p, double v_desired, double net_gap, double v_lead, double v0,
                                         double dt) {
  constexpr int kMaxRefinements = 100;     // SUMO recurses without a bound; it converges in a few steps
  constexpr double kStationary_mps = 1.0;  // SUMO: stop refining when a step loses less than 1 m/s
  const IdmStepConstants k = idm_step_constants(p, dt);
  double speed = v_desired;
  for (int r = 0; r < kMaxRefinements; ++r) {
    if (net_gap >= idm_secure_gap(p, speed, v_lead)) return speed;
    const double speed2 = idm_next_speed(p, k, speed, v_lead, net_gap + p.min_gap_m, v0, true);
    const double speed3 = idm_next_speed(p, k, speed2, v_lead, net_gap + p.min_gap_m, v0, true);
    if (speed2 - speed3 < kStationary_mps) return speed2;
    speed = speed2;
  }
  return speed;
}

}  // namespace fastsim
