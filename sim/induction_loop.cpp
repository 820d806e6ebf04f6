// Induction loop readings from the vehicles on the loop's lane.
#include "sim/induction_loop.hpp"

#include <algorithm>

#include "sim/error.hpp"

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
    if (f0 < x && f1 >= x) ++r.entered;
    // The point is covered while the front is within [x, x + len).
    if (f1 <= f0) {
      if (f1 >= x && f1 < x + len) covered_s += dt;
    } else {
      const double inside = std::min(f1, x + len) - std::max(f0, x);
      if (inside > 0.0) covered_s += inside / (f1 - f0) * dt;
    }
  }
  r.occupancy_pct = 100.0 * std::min(covered_s, dt) / dt;
  return r;
}

}  // namespace fastsim
