// The car-following models behind one interface, chosen by the vehicle type's enum (no virtual calls in
// the hot loop). Gaps here are bumper gaps (leader back - own front); each model converts to its own
// convention. IDM: sim/models/idm.hpp; Krauss: sim/models/krauss.hpp.
#pragma once
#include <array>
#include <limits>

#include "sim/models/idm.hpp"
#include "sim/models/krauss.hpp"
#include "sim/models/vehicle_type.hpp"

namespace fastsim {

struct CarFollowParams {
  CarFollowModel model = CarFollowModel::Idm;
  IdmParams idm;
  IdmStepConstants idm_step;  // for the world's step length
  KraussParams krauss;
  double min_gap_m = 2.5;
};

inline CarFollowParams car_follow_params(const VehicleType& t, double dt) {
  CarFollowParams c;
  c.model = t.car_follow;
  c.idm = idm_params(t);
  c.idm_step = idm_step_constants(c.idm, dt);
  c.krauss = {t.accel_mps2, t.decel_mps2, t.emergency_decel_mps2, t.tau_s, t.sigma};
  c.min_gap_m = t.min_gap_m;
  return c;
}

// The IDM constants for dt: the precomputed ones unless called with another step length.
inline IdmStepConstants idm_step_for(const CarFollowParams& c, double dt) {
  return c.idm_step.dt == dt ? c.idm_step : idm_step_constants(c.idm, dt);
}

// The speed after one step behind a leader (speed v_lead, decel b_lead) at `bumper_gap`, towards v0.
inline double cf_follow_speed(const CarFollowParams& c, double v, double v_lead, double b_lead, double bumper_gap,
                              double v0, double dt) {
  if (c.model == CarFollowModel::Krauss)
    return krauss_follow_speed(c.krauss, v, v_lead, b_lead, bumper_gap - c.min_gap_m, v0, dt);
  return idm_next_speed(c.idm, idm_step_for(c, dt), v, v_lead, bumper_gap, v0, true);
}

// Follow speeds of one vehicle type for up to kFollowBatch cases, computed together: IDM's sub-step
// integrations run interleaved (idm_next_speeds), bit-identical to cf_follow_speed one by one.
constexpr int kFollowBatch = kIdmBatch;
struct FollowBatch {
  double v[kFollowBatch], v_lead[kFollowBatch], b_lead[kFollowBatch], gap[kFollowBatch], v0[kFollowBatch];
  int n = 0;
  // Queues a case (arguments as cf_follow_speed); returns its index in the results.
  int add(double speed, double lead_speed, double lead_decel, double bumper_gap, double desired) {
    v[n] = speed;
    v_lead[n] = lead_speed;
    b_lead[n] = lead_decel;
    gap[n] = bumper_gap;
    v0[n] = desired;
    return n++;
  }
  // Writes the n results to out (room for kFollowBatch).
  void run(const CarFollowParams& c, double dt, double* out) {
    if (n == 0) return;
    // A wide vector division has a longer latency than a scalar one: one or two cases go one by one.
    constexpr int kScalarUpTo = 2;
    if (c.model == CarFollowModel::Idm && n > kScalarUpTo) {
      for (int k = n; k < kFollowBatch; ++k) {  // padding: copies of the first case
        v[k] = v[0];
        v_lead[k] = v_lead[0];
        gap[k] = gap[0];
        v0[k] = v0[0];
      }
      idm_next_speeds(c.idm, idm_step_for(c, dt), v, v_lead, gap, v0, out);
      return;
    }
    for (int k = 0; k < n; ++k) out[k] = cf_follow_speed(c, v[k], v_lead[k], b_lead[k], gap[k], v0[k], dt);
  }
};

// Follow speeds for any number of vehicles, queued per vehicle type and integrated kFollowBatch at a
// time (the CPU overlaps the batches, too); each result min(cap, speed) is written through its pointer,
// all of them once flush() has returned. Bit-identical to cf_follow_speed one by one.
class FollowQueue {
 public:
  FollowQueue(const CarFollowParams* params_by_kind, double dt) : params_(params_by_kind), dt_(dt) {}
  void add(int kind, double v, double v_lead, double b_lead, double bumper_gap, double v0, double* out,
           double cap = std::numeric_limits<double>::infinity()) {
    Pending& p = pending_[kind];
    const int k = p.batch.add(v, v_lead, b_lead, bumper_gap, v0);
    p.out[k] = out;
    p.cap[k] = cap;
    if (p.batch.n == kFollowBatch) run(kind);
  }
  void flush() {
    for (int kind = 0; kind < kNumVehicleKinds; ++kind)
      if (pending_[kind].batch.n > 0) run(kind);
  }

 private:
  struct Pending {
    FollowBatch batch;
    double* out[kFollowBatch];
    double cap[kFollowBatch];
  };
  void run(int kind) {
    Pending& p = pending_[kind];
    double follow[kFollowBatch];
    p.batch.run(params_[kind], dt_, follow);
    for (int k = 0; k < p.batch.n; ++k) *p.out[k] = std::min(p.cap[k], follow[k]);
    p.batch.n = 0;
  }
  const CarFollowParams* params_;
  double dt_;
  std::array<Pending, kNumVehicleKinds> pending_{};
};

// The speed after one step that stops at an obstacle `gap` ahead (lane end, stop line).
// `exact`: never beyond the obstacle within the step (dead ends); at a stop line IDM may roll over it.
inline double cf_stop_speed(const CarFollowParams& c, double v, double gap, double v0, double dt, bool exact = true) {
  if (c.model == CarFollowModel::Krauss) return std::min(krauss_stop_speed(c.krauss, v, gap, v0, dt), gap / dt);
  return idm_stop_speed(c.idm, idm_step_for(c, dt), v, gap, v0, exact);
}

inline double cf_free_speed(const CarFollowParams& c, double v, double v0, double dt) {
  if (c.model == CarFollowModel::Krauss) return krauss_free_speed(c.krauss, v, v0, dt);
  return idm_free_speed(c.idm, idm_step_for(c, dt), v, v0);
}

// Net gap (beyond minGap) a follower at v needs behind a leader at v_lead (lane changes, zipper).
inline double cf_secure_gap(const CarFollowParams& c, double v, double v_lead, double b_lead, double dt) {
  if (c.model == CarFollowModel::Krauss) return krauss_secure_gap(c.krauss, v, v_lead, b_lead, dt);
  return idm_secure_gap(c.idm, idm_step_for(c, dt), v, v_lead);
}

// The highest speed at which a vehicle may be inserted `net_gap` behind a leader.
inline double cf_insertion_speed(const CarFollowParams& c, double net_gap, double v_lead, double b_lead, double dt) {
  if (c.model == CarFollowModel::Krauss)
    return safe_stop_speed_euler(net_gap + brake_gap_euler(v_lead, std::max(c.krauss.decel_mps2, b_lead), 0.0, dt),
                                 c.krauss.decel_mps2, c.krauss.tau_s, dt);
  return idm_insertion_speed(c.idm, net_gap, v_lead);
}

// The insertion speed behind a leader (SUMO's insertionFollowSpeed), starting from the desired v: IDM
// steps down from it; Krauss takes the Euler safe speed (maximumSafeFollowSpeed on insertion).
inline double cf_insertion_follow_speed(const CarFollowParams& c, double v, double net_gap, double v_lead,
                                        double b_lead, double v0, double dt) {
  if (c.model == CarFollowModel::Krauss) return std::min(v, cf_insertion_speed(c, net_gap, v_lead, b_lead, dt));
  return idm_insertion_follow_speed(c.idm, v, net_gap, v_lead, v0, dt);
}

}  // namespace fastsim
