// The car-following models behind one interface, chosen by the vehicle type's enum (no virtual calls in
// the hot loop). Gaps here are bumper gaps (leader back - own front); each model converts to its own
// convention. IDM: sim/idm.hpp; Krauss: sim/krauss.hpp.
#pragma once
#include "sim/idm.hpp"
#include "sim/krauss.hpp"
#include "sim/vehicle_type.hpp"

namespace fastsim {

struct CarFollowParams {
  CarFollowModel model = CarFollowModel::Idm;
  IdmParams idm;
  KraussParams krauss;
  double min_gap_m = 2.5;
};

inline CarFollowParams car_follow_params(const VehicleType& t) {
  CarFollowParams c;
  c.model = t.car_follow;
  c.idm = idm_params(t);
  c.krauss = {t.accel_mps2, t.decel_mps2, t.emergency_decel_mps2, t.tau_s, t.sigma};
  c.min_gap_m = t.min_gap_m;
  return c;
}

// The speed after one step behind a leader (speed v_lead, decel b_lead) at `bumper_gap`, towards v0.
inline double cf_follow_speed(const CarFollowParams& c, double v, double v_lead, double b_lead, double bumper_gap,
                              double v0, double dt) {
  if (c.model == CarFollowModel::Krauss)
    return krauss_follow_speed(c.krauss, v, v_lead, b_lead, bumper_gap - c.min_gap_m, v0, dt);
  return idm_next_speed(c.idm, v, v_lead, bumper_gap, v0, dt, true);
}

// The speed after one step that stops at an obstacle `gap` ahead (lane end, stop line).
// `exact`: never beyond the obstacle within the step (dead ends); at a stop line IDM may roll over it.
inline double cf_stop_speed(const CarFollowParams& c, double v, double gap, double v0, double dt, bool exact = true) {
  if (c.model == CarFollowModel::Krauss) return std::min(krauss_stop_speed(c.krauss, v, gap, v0, dt), gap / dt);
  return idm_stop_speed(c.idm, v, gap, v0, dt, exact);
}

inline double cf_free_speed(const CarFollowParams& c, double v, double v0, double dt) {
  if (c.model == CarFollowModel::Krauss) return krauss_free_speed(c.krauss, v, v0, dt);
  return idm_free_speed(c.idm, v, v0, dt);
}

// Net gap (beyond minGap) a follower at v needs behind a leader at v_lead (lane changes, zipper).
inline double cf_secure_gap(const CarFollowParams& c, double v, double v_lead, double b_lead, double dt) {
  if (c.model == CarFollowModel::Krauss) return krauss_secure_gap(c.krauss, v, v_lead, b_lead, dt);
  return idm_secure_gap(c.idm, v, v_lead);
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
