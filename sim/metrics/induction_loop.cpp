// Induction loop readings from the vehicles on the loop's lane.
#include "sim/metrics/induction_loop.hpp"

#include <algorithm>

#include "sim/common/error.hpp"

namespace fastsim {

namespace {
constexpr double kLongestVehicle_m = 7.5;  // above every type of vehicle_type.hpp
}

InductionLoop make_induction_loop(const Network& net, const std::string& lane_id, double pos_m, double dt,
                                  const std::string& where) {
  const auto it = net.lane_by_id.find(lane_id);
  if (it == net.lane_by_id.end()) throw InputError(where + ": detector lane '" + lane_id + "' is not in the network");
  const Lane& lane = net.lanes[it->second];
  const double last = lane.length_m - kLongestVehicle_m - lane.speed_mps * dt;
  if (!(pos_m >= 0.0 && pos_m <= last))
    throw InputError(where + ": detector position " + std::to_string(pos_m) + " m on lane '" + lane_id +
                     "' must lie within [0, " + std::to_string(last) + "] m");
  return {it->second, pos_m};
}

LoopReading read_induction_loop(const World& w, const InductionLoop& loop) {
  const double dt = w.cfg.step_length_s, x = loop.pos_m;
  double covered_s = 0.0;
  LoopReading r;
  for (const int i : w.lane_vehicles[loop.lane]) {
    const double f1 = w.pos_m[i], len = w.length_m[i];
    // Where the front was at the start of the step (a lane change moves a vehicle sideways, at once).
    const double f0 = w.changed_lane[i] ? f1 : f1 - w.speed_mps[i] * dt;
    const bool entered = f0 < x && f1 >= x;
    if (entered) ++r.entered;
    // Within the step the vehicle moves at its new speed (SUMO's Euler passingTime): times from its start.
    const double entry_s = entered ? (x - f0) / (f1 - f0) * dt : 0.0;
    if (f1 >= x && f1 - len <= x) {
      covered_s += dt - entry_s;  // still on the point at the end of the step
    } else if (entered && f1 - len > x) {
      covered_s += std::min(dt, (x + len - f0) / (f1 - f0) * dt) - entry_s;  // crossed it within the step
    }
    // A vehicle that entered in an earlier step and left during this one adds nothing: SUMO 1.15's
    // getLastStepOccupancy counts a vehicle that has left only if it also entered during the step
    // (MSInductLoop::getOccupancy collects left vehicles by entry time). At 20 m/s a 5 m vehicle covers
    // the point for 0.25 s, and this drops about an eighth of the free-flow occupancy, in SUMO as here.
  }
  r.occupancy_pct = 100.0 * std::min(covered_s, dt) / dt;
  return r;
}

}  // namespace fastsim
